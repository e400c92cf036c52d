"""Fuzz (hypothesis) over the loaders and the command lines: hostile content never gives a traceback.

Level files, replays, strokes and the command lines of the solver and of
``python -m game replay`` get valid documents with a few items replaced by
hostile values (huge, tiny, negative, wrong types, deep lists), cut text and
random argument lists. Each answer is a value or the loader's own one-line
error, and every command ends with status 0, 1 or 2 and at most one line on
standard error.
"""

import json

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from game.sim import replay_cli
from game.sim.input import Stroke, TickInput
from game.sim.level import LevelError, level_from_json, load_level, save_level
from game.sim.replay import Recorder, ReplayError, load_replay, play, replay_from_dict
from game.sim.world import World
from game.solver import cli
from game.solver.cli_fit import read_points
from game.solver.errors import SolverInputError
from game.solver.fitting.fit import fit_stroke
from game.solver.fitting.stroke import prepare_stroke
from tests.sim.helpers import corrupted, item_paths, level_dict, make_level

FUZZ = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                       HealthCheck.function_scoped_fixture])

extremes = st.sampled_from(
    [-1, 0, 1, 2**63, -(2**63) - 1, 10**400, -(10**400), 1e308, -1e308, 1e-308, 5e-324, 1e300, 0.5, -0.0, 64, 65,
     10**9, "\u00b9.0", "../x.json", "/dev/zero", None, True, [], {}]
)
hostile_numbers = extremes | st.integers() | st.floats(allow_nan=False, allow_infinity=False)
# half the values are the extremes themselves, half any small JSON value
hostile_values = extremes | st.recursive(
    hostile_numbers | st.none() | st.booleans() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=2),
    max_leaves=6,
)

LEVEL = level_dict(anchors=[{"position": [800.0, 500.0], "angle": None,
                             "motion": {"amplitude": [20.0, 0.0], "period": 2.0, "phase": 0.0}}])
LEVEL_PATHS = list(item_paths(LEVEL))


def _mutated(draw, document, paths, count):
    for _ in range(count):
        path = draw(st.sampled_from(paths))
        if not path:
            continue
        try:
            document = corrupted(document, path, draw(hostile_values))
        except (KeyError, IndexError, TypeError):
            continue  # an earlier change removed what this path pointed into
    return document


@st.composite
def hostile_levels(draw):
    return _mutated(draw, LEVEL, LEVEL_PATHS, draw(st.integers(1, 3)))


@given(hostile_levels())
@example(corrupted(LEVEL, ("gravity", 1), 1e308))
@example(corrupted(LEVEL, ("anchors", 0, "motion", "amplitude", 0), 1e308))
@example(corrupted(LEVEL, ("rope", "rho_s"), 1e-300))
@example(corrupted(LEVEL, ("rope", "rho_s"), 1e300))
@example(corrupted(LEVEL, ("version",), "\u00b9.0"))
@example(corrupted(LEVEL, ("character", "mass"), 10**400))
@FUZZ
def test_a_hostile_level_is_a_level_or_one_line(document):
    text = json.dumps(document)
    try:
        level = level_from_json(text)
    except LevelError as error:
        assert "\n" not in str(error)
        return
    # what validates also writes back and hashes
    assert level_from_json(level.to_json()).content_hash == level.content_hash


@given(st.integers(0, len(json.dumps(LEVEL))), st.binary(max_size=8))
@FUZZ
def test_a_cut_or_damaged_level_file_is_one_line(tmp_path, cut, junk):
    path = tmp_path / "cut.json"
    path.write_bytes(json.dumps(LEVEL).encode()[:cut] + junk)
    try:
        load_level(path)
    except LevelError as error:
        assert "\n" not in str(error) and str(error).startswith("cut.json: ")


def _replay():
    level = make_level()
    recorder = Recorder(World(level), "test.json", every=10)
    for tick in range(30):
        stroke = (Stroke(((800.0, 500.0), (900.0, 350.0), (1000.0, 201.0)), 3),) if tick == 0 else ()
        recorder.step(TickInput(frozenset({"right"}) if 3 <= tick < 20 else frozenset(), strokes=stroke))
    return level, recorder.finish().to_dict()


REPLAY_LEVEL, REPLAY = _replay()
# the first item of each list, and no deeper into checkpoint states than the state itself
REPLAY_PATHS = [p for p in item_paths(REPLAY, list_items=1) if not (p[:1] == ("checkpoints",) and len(p) > 3)]


@st.composite
def hostile_replays(draw):
    return _mutated(draw, REPLAY, REPLAY_PATHS, draw(st.integers(1, 3)))


@given(hostile_replays())
@example(corrupted(REPLAY, ("seed",), -1))
@example(corrupted(REPLAY, ("inputs", 0, "strokes", 0, "points", 1), [1e308, 1e308]))
@example(corrupted(REPLAY, ("level", "file"), "../../etc/passwd"))
@example(corrupted(REPLAY, ("inputs", 0, "strokes", 0, "n_arcs"), 10**6))
@example(corrupted(REPLAY, ("fixed_step",), 10**400))  # found by this test: an OverflowError once
@example(corrupted(REPLAY, ("inputs", 0, "strokes", 0, "fit", "lengths", 0), 1e308))
@example(corrupted(REPLAY, ("inputs", 0, "strokes", 0, "fit", "curvatures", 0), -1e308))
@example(corrupted(REPLAY, ("inputs", 0, "strokes", 0, "fit", "lengths"), [50.0]))
@example(corrupted(REPLAY, ("inputs", 0, "strokes", 0, "fit", "theta0"), "north"))
@settings(FUZZ, max_examples=150)
def test_a_hostile_replay_is_refused_in_one_line_or_plays(document):
    try:
        replay = replay_from_dict(json.loads(json.dumps(document)))
        result = play(replay, REPLAY_LEVEL)
    except ReplayError as error:
        assert "\n" not in str(error)
        return
    assert result.outcome in ("won", "lost", "unfinished") and "\n" not in result.reason


@given(st.integers(0, len(json.dumps(REPLAY)) - 1))
@FUZZ
def test_a_cut_replay_file_is_one_line(tmp_path, cut):
    path = tmp_path / "cut.replay.json"
    path.write_text(json.dumps(REPLAY)[:cut])
    with pytest.raises(ReplayError) as error:
        load_replay(path)
    assert "\n" not in str(error.value)


points = st.lists(
    st.lists(hostile_numbers | st.floats(-1e4, 1e4), min_size=2, max_size=2) | hostile_values, max_size=30
)


@given(st.dictionaries(st.sampled_from(["points", "other"]), points | hostile_values, max_size=2),
       st.integers(1, 8))
@FUZZ
def test_a_hostile_stroke_fits_or_is_one_line(document, n_arcs):
    try:
        fit_stroke(prepare_stroke(read_points(document)), n_arcs)
    except SolverInputError as error:
        assert "\n" not in str(error)


TOKENS = st.sampled_from([
    "fit", "rod", "simulate", "--arcs", "--rho-s", "--gravity", "--ei", "--margin", "--bound", "exact", "paper",
    "--tip-force", "--dt", "--duration", "--every", "--integrator", "midpoint", "--start-curvatures", "-", "--help",
    "0", "1", "3", "64", "65", "-1", "-9e2", "0.01", "1e300", "-1e300", "1e-300", "nan", "-inf", "9" * 400, "x",
    "STROKE", "CURVE", "ROD", "MISSING",
])


def _capture_status(run, capsys):
    status = run()
    _, err = capsys.readouterr()
    assert status in (0, 1, 2) and err.count("\n") <= 1 and "Traceback" not in err, err
    return status


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    files = {
        "STROKE": {"points": [[x, 0.1 * x * x / 30.0] for x in range(0, 120, 4)]},
        "CURVE": {"origin": [0.0, 0.0], "theta0": -0.3, "curvatures": [0.01, -0.02], "lengths": [100.0, 100.0]},
    }
    for name, document in files.items():
        (folder / f"{name}.json").write_text(json.dumps(document))
    assert cli.main(["rod", str(folder / "CURVE.json"), "--rho-s", "0.01", "--gravity", "0", "-900"]) == 0
    return folder


@given(st.lists(TOKENS, max_size=9))
@FUZZ
def test_the_solver_command_line_never_gives_a_traceback(inputs, capsys, tokens):
    argv = [str(inputs / f"{t}.json") if t in ("STROKE", "CURVE", "ROD", "MISSING") else t for t in tokens]
    capsys.readouterr()
    if "--help" in argv:
        return  # help is many lines by design
    _capture_status(lambda: cli.main(argv), capsys)


@given(hostile_replays(), st.lists(st.sampled_from(["--headless", "--exact", "--levels", "-x", "LEVELS"]), max_size=4))
@FUZZ
def test_the_replay_command_never_gives_a_traceback(tmp_path, capsys, document, options):
    save_level(REPLAY_LEVEL, tmp_path / "test.json")
    path = tmp_path / "r.json"
    path.write_text(json.dumps(document))
    argv = [str(path), *(str(tmp_path) if o == "LEVELS" else o for o in options)]

    def run():
        try:
            return replay_cli.main(argv)
        except SystemExit as stop:
            return stop.code

    _capture_status(run, capsys)
