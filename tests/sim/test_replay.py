"""Replay format, recorder and player: exact on one machine, toleranced across machines, refusals in one line."""

import json
import subprocess
import sys

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.sim import fit_memory
from game.sim.input import ArcFit, Stroke, TickInput
from game.sim.level import save_level
from game.sim.replay import (
    ReplayError,
    Recorder,
    check_level,
    load_replay,
    play,
    replay_from_dict,
    save_replay,
    state_departure,
)
from game.sim.rope_maker import rope_points
from game.sim.world import World
from game.solver import fit_arcs

from .helpers import corrupted, item_paths, json_values, make_level


def _walk_and_jump(level, ticks=150, substeps=4):
    recorder = Recorder(World(level, substeps=substeps), "test.json", every=20)
    for tick in range(ticks):
        held = frozenset({"left"}) if 10 <= tick < 40 else frozenset()
        pressed = frozenset({"action"}) if tick in (50, 51) else frozenset()
        recorder.step(TickInput(held, pressed))
    return recorder.finish()


def test_recorded_input_is_sparse_and_round_trips(tmp_path):
    level = make_level()
    replay = _walk_and_jump(level)
    assert [tick for tick, _ in replay.inputs] == [10, 40, 50, 51]
    assert replay.ticks == 150 and replay.checkpoints[-1].tick == 150
    path = tmp_path / "r.json"
    save_replay(replay, path)
    again = load_replay(path)
    assert again.to_dict() == replay.to_dict()


def test_playing_reproduces_every_hash():
    level = make_level()
    replay = _walk_and_jump(level)
    result = play(replay, level, exact=True)
    assert result.ok and result.exact and result.first_hash_mismatch is None
    assert result.state_hash == replay.checkpoints[-1].hash
    assert result.outcome == replay.outcome


def test_a_changed_level_is_refused_in_one_line():
    replay = _walk_and_jump(make_level(), ticks=5)
    with pytest.raises(ReplayError, match="has changed since this replay was recorded") as error:
        check_level(replay, make_level(gravity=[0.0, -800.0]))
    assert "\n" not in str(error.value)


def test_tampered_checkpoint_gives_the_first_mismatching_tick():
    level = make_level()
    data = _walk_and_jump(level).to_dict()
    data["checkpoints"][3]["hash"] = "0" * 64
    result = play(replay_from_dict(data), level, exact=True)
    assert not result.ok and result.first_failure == data["checkpoints"][3]["tick"]
    # Without --exact the recorded state still vouches for that checkpoint.
    assert play(replay_from_dict(data), level).ok


def test_state_beyond_tolerance_fails_and_says_which():
    level = make_level()
    data = _walk_and_jump(level).to_dict()
    checkpoint = data["checkpoints"][2]
    checkpoint["hash"] = "0" * 64
    checkpoint["state"]["bodies"][0][0] += 5.0
    result = play(replay_from_dict(data), level)
    assert not result.ok and result.first_failure == checkpoint["tick"]
    assert "body 0 position departs by 5" in result.reason


def test_small_departure_is_within_tolerance():
    state = {"phase": "standing", "bodies": [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]], "ropes": {"0": [0.01, 0.02]}}
    near = {"phase": "standing", "bodies": [[0.5, -0.5, 0.0, 3.0, 0.0, 0.0]], "ropes": {"0": [0.0101, 0.02]}}
    assert state_departure(state, near) == ""
    far = {**near, "ropes": {"0": [0.011, 0.02]}}
    assert "rope 0 curvature departs" in state_departure(state, far)
    assert "phase is flying" in state_departure(state, {**near, "phase": "flying"})


def test_changed_outcome_fails():
    level = make_level()
    data = _walk_and_jump(level).to_dict()
    data["outcome"] = "won"
    result = play(replay_from_dict(data), level)
    assert not result.ok and "outcome" in result.reason


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda d: d.update(format="x"), "not a replay file"),
        (lambda d: d.update(version="9.0"), "replay format 9.0 is not supported"),
        (lambda d: d.pop("inputs"), "replay is missing inputs"),
        (lambda d: d["inputs"][0].update(held=["jump"]), "unknown key 'jump'"),
        (lambda d: d["inputs"][1].update(tick=0), "tick must increase"),
        (lambda d: d["checkpoints"][0].pop("state"), "replay is missing checkpoints[0].state"),
        (lambda d: d["checkpoints"][0]["state"]["bodies"][0].pop(), "bodies must list [x, y, angle, vx, vy, w]"),
        (lambda d: d["checkpoints"][0]["state"].update(ropes={"0": ["x"]}), "ropes must map anchors to lists"),
        (lambda d: d.update(outcome="draw"), "outcome must be won, lost or unfinished"),
        (lambda d: d.update(ticks=100), "checkpoints must increase and end at its last tick"),
        (lambda d: d.update(ticks=10**6), "ticks must be at most 3600 past its last input"),
        (lambda d: d["inputs"][0].update(strokes=[{"points": [[0, "a"]]}]), "stroke points must be numbers"),
    ],
)
def test_bad_replays_get_one_line_errors(mutate, message):
    data = _walk_and_jump(make_level(), ticks=60).to_dict()
    mutate(data)
    with pytest.raises(ReplayError) as error:
        replay_from_dict(data)
    assert message in str(error.value) and "\n" not in str(error.value)


@pytest.mark.parametrize("substeps", [4, 8])
def test_a_replay_plays_back_at_its_own_substep_count(substeps):
    level = make_level()
    replay = _walk_and_jump(level, substeps=substeps)
    assert replay.substeps == substeps == replay_from_dict(replay.to_dict()).substeps
    result = play(replay, level, exact=True)
    assert result.ok and result.exact and result.state_hash == replay.checkpoints[-1].hash
    # Played at the other count it would end elsewhere: the count really is used.
    other = _walk_and_jump(level, substeps=12 - substeps)
    assert other.checkpoints[-1].hash != replay.checkpoints[-1].hash


@pytest.mark.parametrize("substeps", [0, 65])
def test_a_replay_of_too_few_or_too_many_substeps_loads_but_is_refused_when_played(substeps):
    level = make_level()
    data = _walk_and_jump(level, ticks=30).to_dict()
    data["substeps"] = substeps
    replay = replay_from_dict(data)
    with pytest.raises(ReplayError, match=rf"replay uses a step of 0.0166667 s x {substeps}; this game steps") as error:
        play(replay, level)
    assert "\n" not in str(error.value)


def test_truncated_replay_file(tmp_path):
    path = tmp_path / "cut.json"
    save_replay(_walk_and_jump(make_level(), ticks=30), path)
    text = path.read_text()
    path.write_text(text[: len(text) // 3])
    with pytest.raises(ReplayError, match="cut.json: not valid JSON .*truncated"):
        load_replay(path)


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "game", "replay", *args], capture_output=True, text=True, timeout=120
    )


def test_command_line_verifies_and_refuses(tmp_path):
    level = make_level()
    save_level(level, tmp_path / "test.json")
    good = tmp_path / "good.json"
    save_replay(_walk_and_jump(level), good)
    run = _cli(str(good), "--headless", "--exact", "--levels", str(tmp_path))
    assert run.returncode == 0, run.stderr
    line = json.loads(run.stdout)
    assert set(line) == {"outcome", "ticks", "state_hash", "exact"} and line["ticks"] == 150 and line["exact"]

    data = json.loads(good.read_text())
    data["checkpoints"][1]["hash"] = "f" * 64
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    run = _cli(str(bad), "--headless", "--exact", "--levels", str(tmp_path))
    line = json.loads(run.stdout)
    assert run.returncode == 1 and line["first_mismatch"] == line["failed_at"] == data["checkpoints"][1]["tick"]

    save_level(make_level(name="Changed"), tmp_path / "test.json")
    run = _cli(str(good), "--headless", "--levels", str(tmp_path))
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.count("\n") == 1 and "has changed" in run.stderr


_REPLAY = _walk_and_jump(make_level(), ticks=45).to_dict()


@settings(max_examples=150, deadline=None)
@given(st.sampled_from([p for p in item_paths(_REPLAY, list_items=3) if p]), json_values)
@example(("inputs", 0, "held"), "left")
@example(("inputs", 1, "strokes"), None)
@example(("checkpoints", 0, "state", "bodies"), [[1, 2]])
def test_any_corrupted_value_gives_a_replay_error_or_a_replay(path, value):
    data = corrupted(_REPLAY, path, value)
    try:
        replay = replay_from_dict(data)
    except ReplayError as error:
        assert "\n" not in str(error) and str(error)
        return
    # what parses also plays: a ReplayError (another step) or a verdict, never a crash
    try:
        play(replay, make_level())
    except ReplayError as error:
        assert "\n" not in str(error)


def _drawn(level, ticks=40):
    recorder = Recorder(World(level), "test.json", every=20)
    stroke = Stroke(((800.0, 500.0), (880.0, 420.0), (900.0, 330.0), (1000.0, 201.0)), 3)
    for tick in range(ticks):
        recorder.step(TickInput(strokes=(stroke,) if tick == 2 else ()))
    return recorder.finish()


def test_a_made_rope_is_recorded_with_its_fit_and_played_back_without_fitting(monkeypatch):
    level = make_level()
    replay = _drawn(level)
    (stroke,) = dict(replay.inputs)[2].strokes
    fresh = fit_arcs(rope_points(stroke, level, [(a.position, a.angle) for a in level.anchors]).points, 3)
    assert stroke.fit == ArcFit(tuple(fresh.origin), fresh.theta0, tuple(fresh.curvatures), tuple(fresh.lengths))
    again = replay_from_dict(json.loads(json.dumps(replay.to_dict())))
    assert dict(again.inputs)[2].strokes == (stroke,)

    def no_fit(*_):
        raise AssertionError("a recorded stroke was fitted again")

    fit_memory.forget()
    monkeypatch.setattr("game.solver.fit_arcs", no_fit)
    result = play(again, level, exact=True)
    assert result.ok and result.exact


def test_a_recorded_fit_is_the_rope_made_not_the_points():
    level = make_level()
    data = _drawn(level).to_dict()
    fit = data["inputs"][0]["strokes"][0]["fit"]
    fit["lengths"] = [0.8 * s for s in fit["lengths"]]
    world = World(level)
    (event,) = world.step(TickInput(strokes=dict(replay_from_dict(data).inputs)[2].strokes))
    assert event.kind == "rope_made", event.detail
    assert world.ropes[0].rod.curve.total_length == pytest.approx(sum(fit["lengths"]), rel=1e-12)


def test_a_fit_of_another_count_than_its_stroke_is_refused_in_one_line():
    data = _drawn(make_level()).to_dict()
    stroke = data["inputs"][0]["strokes"][0]
    stroke["fit"]["lengths"] = stroke["fit"]["lengths"][:2]
    stroke["fit"]["curvatures"] = stroke["fit"]["curvatures"][:2]
    with pytest.raises(ReplayError, match="cannot carry a fit of 2") as error:
        replay_from_dict(data)
    assert "\n" not in str(error.value)
