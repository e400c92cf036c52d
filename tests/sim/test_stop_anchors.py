"""World.stop_anchors: the moving anchors stay where they are for the rest of the attempt; a retry moves them again."""

import pathlib

import numpy as np

from game.sim.level import load_level
from game.sim.world import World

LEVELS = pathlib.Path(__file__).resolve().parents[2] / "levels"


def test_stopped_anchors_stay_put_until_a_retry():
    world = World(load_level(LEVELS / "24_one_still_one_moving.json"))
    for _ in range(30):
        world.step()
    moving = world.anchor_point(1)
    world.stop_anchors()
    for _ in range(60):
        world.step()
    assert np.array_equal(world.anchor_point(1), moving)
    assert world.anchor_bodies[1].velocity == (0.0, 0.0)
    world.retry()
    start = world.anchor_point(1)
    for _ in range(30):
        world.step()
    assert not np.array_equal(world.anchor_point(1), start), "a retry's anchors move on their laws again"
