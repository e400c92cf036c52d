"""Hostile level and replay files: each is refused with one line, and nothing is written."""

import json
import subprocess
import sys

import numpy as np
import pytest

from game.sim.input import Stroke, TickInput
from game.sim.level import MAX_ARCS, RANGES, LevelError, level_from_dict, load_level, save_level
from game.sim.replay import (
    MAX_IDLE_TICKS, Recorder, ReplayError, is_level_file_name, load_replay, replay_from_dict, save_replay,
)
from game.sim.world import World

from .helpers import level_dict, make_level

HUGE = "9" * 400


def _refused_in_one_line(load, path, match):
    before = path.read_bytes()
    with pytest.raises((LevelError, ReplayError)) as error:
        load(path)
    message = str(error.value)
    assert match in message and "\n" not in message and len(message) < 300, message
    assert path.read_bytes() == before


@pytest.mark.parametrize(
    "text, match",
    [
        (json.dumps(level_dict()).replace("-900.0", HUGE), "too large for a number"),
        (json.dumps(level_dict()).replace("-900.0", "-1e400"), "too large for a number"),
        ('{"format": "springline-level", "name": ' + "[" * 100_000 + "]" * 100_000 + "}", "nested deeper"),
        ('{"format": "springline-level", "version": "1.0", "x": ' + "[" * 65 + "]" * 65 + "}", "nested deeper"),
        (json.dumps(level_dict(version="\u00b9.0")), 'version must be text like "1.0"'),
        (json.dumps(level_dict(version="1." + "0" * 5000)), 'version must be text like "1.0"'),
        (json.dumps(level_dict()).replace('"version": "1.0"', '"version": "1.0", "seed": ' + "1" * 5000),
         "too many digits"),
    ],
)
def test_unparseable_level_files_are_one_line(tmp_path, text, match):
    path = tmp_path / "bad.json"
    path.write_text(text)
    _refused_in_one_line(load_level, path, match)


@pytest.mark.parametrize(
    "change, match",
    [
        ({"gravity": [0.0, 1e308]}, "gravity[1] must be from -10000 to 10000"),
        ({"gravity": [0.0, -(10**400)]}, "gravity[1] must be from"),
        ({"anchors": [{"position": [800, 500], "motion": {"amplitude": [1e308, 0], "period": 2}}]},
         "anchors[0].motion.amplitude[0] must be from -2000 to 2000"),
        ({"anchors": [{"position": [800, 500], "motion": {"amplitude": [10, 0], "period": 1e-300}}]},
         "anchors[0].motion.period must be from"),
        ({"rope": {"rho_s": 1e-300}}, "rope.rho_s must be from 1e-06 to 10"),
        ({"rope": {"rho_s": 1e300}}, "rope.rho_s must be from 1e-06 to 10"),
        ({"rope": {"damping": 1e300}}, "rope.damping must be from"),
        ({"blocks": [{"shape": "box", "center": [0, 0], "size": [1e308, 10]}]}, "blocks[0].size[0] must be from"),
        ({"blocks": [{"shape": "polygon", "points": [[0, 0], [1e300, 0], [0, 1e300]]}]}, "points[1][0] must be from"),
        ({"character": {"start": [0, 0], "mass": 1e-300}}, "character.mass must be from"),
        ({"character": {"start": [1e300, 0]}}, "character.start[0] must be from"),
        ({"bounds": [0, 0, 1e308, 720]}, "bounds[2] must be from"),
        ({"par_time": 1e300}, "par_time must be from"),
        ({"arcs": {"min": 1, "max": MAX_ARCS + 1}}, f"max <= {MAX_ARCS}"),
        ({"anchors": [{"position": [800, 500]}] * 101}, "anchors must list at most 100 items"),
        ({"blocks": [{"shape": "box", "center": [0, 0], "size": [9, 9]}] * 1001}, "blocks must list at most 1000"),
        ({"blocks": [{"shape": "polygon", "points": [[0, 0], [1, 0], [0, 1]] * 30}]}, "at most 64 points"),
    ],
)
def test_levels_of_absurd_magnitudes_are_refused(change, match):
    with pytest.raises(LevelError) as error:
        level_from_dict(level_dict(**change))
    assert match in str(error.value) and "\n" not in str(error.value)


def test_a_level_at_the_edges_of_the_ranges_plays_finite():
    # the strongest gravity, lightest and heaviest rope, widest and fastest anchor motion
    anchor = {"position": [800.0, 500.0], "angle": None,
              "motion": {"amplitude": [RANGES["amplitude"][1], 0.0], "period": RANGES["period"][0], "phase": 0.0}}
    stroke = Stroke(tuple((800.0 + 10.0 * k, 500.0 - 25.0 * k) for k in range(13)), 4)
    for rho_s in RANGES["rho_s"]:
        level = make_level(gravity=[0.0, RANGES["gravity"][0]], anchors=[anchor],
                           rope={"rho_s": rho_s, "margin": 1.5, "bound": "exact", "damping": 0.02, "max_length": None})
        world = World(level)
        events = world.step(TickInput(strokes=(stroke,)))
        assert [event.kind for event in events] == ["rope_made"], events
        for _ in range(60):
            world.step()
        snapshot = world.snapshot()
        assert all(np.all(np.isfinite(body)) for body in snapshot["bodies"])
        assert all(np.all(np.isfinite(k)) for k in snapshot["ropes"].values())


def _replay_dict():
    recorder = Recorder(World(make_level()), "test.json", every=20)
    for tick in range(40):
        stroke = (Stroke(((800.0, 500.0), (900.0, 350.0), (1000.0, 201.0))),) if tick == 0 else ()
        recorder.step(TickInput(frozenset({"left"}) if tick >= 5 else frozenset(), strokes=stroke))
    return recorder.finish().to_dict()


def _with(**changes):
    data = _replay_dict()
    for key, value in changes.items():
        if key == "file":
            data["level"]["file"] = value
        elif key == "point":
            data["inputs"][0]["strokes"][0]["points"][1] = value
        else:
            data[key] = value
    return data


@pytest.mark.parametrize(
    "data, match",
    [
        (_with(seed=-1), "seed must be from 0 to 2**63 - 1"),
        (_with(seed=2**64), "seed must be from 0 to 2**63 - 1"),
        (_with(point=[1e308, 0.0]), "stroke points must lie from -100000 to 100000 px"),
        (_with(ticks=1_000_000_000), f"ticks must be at most {MAX_IDLE_TICKS} past its last input"),
        (_with(checkpoint_every=0), "checkpoint_every must be at least 1"),
        (_with(file="../../etc/passwd"), "level.file must be the file name of a level"),
        (_with(file="/dev/zero"), "level.file must be the file name of a level"),
        (_with(file="levels/01_first_swing.json"), "level.file must be the file name of a level"),
        (_with(file="..json"), "level.file must be the file name of a level"),
        (_with(file="01_first_swing"), "level.file must be the file name of a level"),
    ],
)
def test_hostile_replays_are_refused_in_one_line(tmp_path, data, match):
    path = tmp_path / "hostile.replay.json"
    path.write_text(json.dumps(data))
    _refused_in_one_line(load_replay, path, match)


def test_replay_numbers_too_large_for_a_float_are_one_line(tmp_path):
    path = tmp_path / "huge.replay.json"
    text = json.dumps(_replay_dict())
    path.write_text(text.replace('"seed": 0', f'"seed": {HUGE}'))
    _refused_in_one_line(load_replay, path, "too large for a number")
    path.write_text(text.replace('"ticks": 40', f'"ticks": {"9" * 300}'))
    _refused_in_one_line(load_replay, path, "ticks must be at most")


def test_the_replay_command_answers_hostile_files_in_one_line(tmp_path):
    save_level(make_level(), tmp_path / "test.json")
    for name, data in {"seed": _with(seed=-1), "path": _with(file="../test.json"),
                       "points": _with(point=[1e308, 1e308])}.items():
        path = tmp_path / f"{name}.replay.json"
        path.write_text(json.dumps(data))
        done = subprocess.run(
            [sys.executable, "-m", "game", "replay", str(path), "--headless", "--levels", str(tmp_path)],
            capture_output=True, text=True, timeout=120,
        )
        assert done.returncode == 2 and done.stdout == "", name
        assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1, done.stderr


def test_a_recorded_replay_is_within_every_cap(tmp_path):
    path = tmp_path / "ok.replay.json"
    save_replay(replay_from_dict(_replay_dict()), path)
    assert load_replay(path).ticks == 40


def test_level_file_names_are_plain_names_of_the_levels_folder():
    assert all(map(is_level_file_name, ["01_first_swing.json", "My level \u00e9.json", "a..json"]))
    bad = ["../x.json", "/dev/zero", "sub/x.json", "sub\\x.json", ".hidden.json", "x.txt", "", "x\0.json"]
    assert not any(map(is_level_file_name, bad))


def test_an_endless_file_named_on_the_command_line_is_one_line():
    done = subprocess.run([sys.executable, "-m", "game", "replay", "/dev/zero", "--headless"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "larger than 32 MB" in done.stderr, done.stderr
