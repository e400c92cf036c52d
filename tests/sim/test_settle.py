"""Ropes settle: after letting go, every free rope of every level is back within 2 px of its rest shape in 5 s.

Each level is played by its solution replay up to the let-go, then stepped
on: internal friction cannot calm the slow, gravity-held swing of a long rope,
the levels' air drag does. A moving anchor drives its rope for ever by design,
so on those levels the anchors are stopped (the same level without motion,
the same input) to look at the rope alone. The ropes also stay inside the
level's bounds (the camera shows the bounds): they never flail off screen.
"""

import dataclasses
import pathlib

import pytest

from game.sim.level import TICK, list_levels
from game.sim.replay import find_level, load_replay
from game.sim.world import World

from .settle import SETTLE_TIME, SETTLED, after_letting_go

ROOT = pathlib.Path(__file__).resolve().parents[2]
LEVELS = [path for path in list_levels() if path.name[0] in "0123"]


def released_world(level, replay) -> World:
    world = World(level)
    inputs = replay.tick_inputs()
    for tick in range(replay.ticks):
        if any(event.kind == "let_go" for event in world.step(inputs(tick))):
            return world
    raise AssertionError("the solution never lets go")


@pytest.mark.parametrize("path", LEVELS, ids=[p.name for p in LEVELS])
def test_a_released_rope_settles_within_5_s_and_stays_in_bounds(path):
    replay = load_replay(ROOT / "tests" / "replays" / (path.stem + ".replay.json"))
    level = find_level(replay)
    if any(anchor.motion is not None for anchor in level.anchors):
        level = dataclasses.replace(level, anchors=tuple(dataclasses.replace(a, motion=None) for a in level.anchors))
    world = released_world(level, replay)
    ticks = round(SETTLE_TIME / TICK)
    departures, heights = after_letting_go(world, ticks)
    assert departures[0] > 5 * SETTLED, "the rope was hardly loaded: this test would prove nothing"
    assert departures[-1] < SETTLED, f"{departures[-1]:.1f} px from rest {SETTLE_TIME} s after letting go"
    assert heights.max() < level.bounds[3], f"the rope reached y {heights.max():.0f}, above the level"
