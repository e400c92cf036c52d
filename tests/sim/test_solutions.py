"""Every level has a solution replay that wins it headless, bit for bit in two processes.

A replay verifies here within the stated tolerance (exactly, unless the
simulation code changed since it was recorded: then
``python tests/replays/find_solutions.py --rerecord`` refreshes them), and two
processes running the same replays end in bit-identical states.

The loop levels also refuse straight ropes: the scripted search that found
their solutions finds no win with a straight rope.
"""

import dataclasses
import json
import pathlib
import subprocess
import sys

import pytest

from game.sim.level import TICK, goal_platform_problems, list_levels, load_level
from game.sim.replay import find_level, load_replay, play
from tests.replays.find_solutions import MAX_TIP_GAP, search

ROOT = pathlib.Path(__file__).resolve().parents[2]
REPLAYS = sorted((ROOT / "tests" / "replays").glob("*.json"))
#: levels that need loops in the rope (paper section 7: a straight rope fails)
LOOP_LEVELS = ("06_long_drop.json", "07_over_the_wall.json")
#: the shipped levels (90_editor_made belongs to the editor's own tests)
LEVELS = [path for path in list_levels() if path.name[0] in "0123"]

_HERE: dict = {}

_SUBPROCESS_CODE = """
import json, sys
from game.sim.replay import find_level, load_replay, play
for path in sys.argv[1:]:
    replay = load_replay(path)
    result = play(replay, find_level(replay))
    print(json.dumps({"file": path, "hash": result.state_hash, "ok": result.ok, "outcome": result.outcome}))
"""


@pytest.fixture(scope="module")
def other_process():
    """The same replays played in another interpreter, started at once so both run side by side."""
    process = subprocess.Popen(
        [sys.executable, "-c", _SUBPROCESS_CODE, *map(str, REPLAYS)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT,
    )
    yield process
    if process.poll() is None:
        process.kill()


def test_every_level_has_a_solution_replay():
    levels = [path.name for path in list_levels()]
    assert len(levels) >= 24
    solved = {load_replay(path).level_file for path in REPLAYS}
    assert set(levels) <= solved, f"levels without a solution: {sorted(set(levels) - solved)}"


def _play_here(path):
    """This process's result, and the largest tip-to-hand distance (px) while a rope was held."""
    if path.name not in _HERE:
        replay = load_replay(path)
        gaps = [0.0]

        def watch(world):
            gaps.extend(link.error() for link in world.links.values())

        _HERE[path.name] = (play(replay, find_level(replay), on_tick=watch), max(gaps))
    return _HERE[path.name]


@pytest.mark.parametrize("path", REPLAYS, ids=[p.name for p in REPLAYS])
def test_solution_wins_and_verifies(path, other_process):
    assert load_replay(path).outcome == "won"
    result, gap = _play_here(path)
    assert result.ok and result.outcome == "won", result.reason
    assert gap < MAX_TIP_GAP, f"the rope's tip left the hand by {gap:.2f} px"


def test_another_process_ends_in_the_same_states(other_process):
    out, err = other_process.communicate(timeout=600)
    assert other_process.returncode == 0, err
    lines = [json.loads(line) for line in out.splitlines()]
    assert [pathlib.Path(line["file"]).name for line in lines] == [p.name for p in REPLAYS]
    for path, line in zip(REPLAYS, lines):
        assert line["ok"] and line["outcome"] == "won"
        assert line["hash"] == _play_here(path)[0].state_hash


@pytest.mark.slow
@pytest.mark.parametrize("name", LOOP_LEVELS)
def test_a_straight_rope_cannot_win_a_loop_level(name):
    # every walk and direction of the search, letting go every 6 ticks for 1.5 s
    assert search(ROOT / "levels" / name, straight=True, let_go_after=range(4, 94, 6)) is None


def test_a_replay_travels_rounding_differences_stay_within_tolerance():
    # Another processor rounds differently: stand in for it by nudging the
    # state by a few ulps early on. Hashes then differ, the states do not.
    path = ROOT / "tests" / "replays" / "01_first_swing.replay.json"
    replay = load_replay(path)

    def nudge(world):
        if world.tick == 3:
            for rope in world.ropes.values():
                rope.reset(rope.curvatures * (1.0 + 1e-13), rope.rates)
            x, y = world.character.position
            world.character.position = (x + 1e-9, y)

    result = play(replay, find_level(replay), on_tick=nudge)
    assert not result.exact and result.first_hash_mismatch is not None
    assert result.ok and result.outcome == "won", result.reason


@pytest.mark.parametrize("path", LEVELS, ids=[p.name for p in LEVELS])
def test_the_goal_covers_the_top_of_its_platform(path):
    level = load_level(path)
    assert goal_platform_problems(level) == []
    # and the check does look: a goal shrunk off the platform's right end is reported
    goal = level.goal
    narrowed = dataclasses.replace(goal, max=(goal.max[0] - 40.0, goal.max[1]))
    assert goal_platform_problems(dataclasses.replace(level, goal=narrowed))


@pytest.mark.parametrize("path", LEVELS, ids=[p.name for p in LEVELS])
def test_every_level_has_a_world_a_par_time_and_an_arc_budget_its_solution_meets(path):
    level = load_level(path)
    assert level.teaching.world in (1, 2, 3) and level.par_time is not None and level.teaching.arc_budget
    replay = load_replay(ROOT / "tests" / "replays" / (path.stem + ".replay.json"))
    assert replay.ticks * TICK <= level.par_time
    arcs = [s.n_arcs or level.default_arcs for _, value in replay.inputs for s in value.strokes]
    assert arcs and max(arcs) <= level.teaching.arc_budget


def test_24_levels_or_more_in_three_worlds():
    worlds = [load_level(path).teaching.world for path in LEVELS]
    assert len(worlds) >= 24 and all(worlds.count(world) >= 6 for world in (1, 2, 3))
