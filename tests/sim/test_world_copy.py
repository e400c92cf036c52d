"""A World deep-copies: the solution search (``tests/replays/find_solutions.py``) and the editor's
solution check (:mod:`game.app.editor.make_level`) branch attempts on copies of a running world.

A copy made in the middle of a solution replay, its level shared as those callers share it, steps on
to the same state hash as the world it was copied from, on a level with a still anchor, a moving one
(whose motion laws the world keeps) and two anchors, each copied while a hand holds the rope.
"""

import copy
import pathlib

import pytest

from game.sim.replay import find_level, load_replay
from game.sim.world import World

REPLAYS = pathlib.Path(__file__).resolve().parents[1] / "replays"


@pytest.mark.parametrize("name", ["01_first_swing", "05_moving_anchor", "24_one_still_one_moving"])
def test_a_copied_world_steps_on_as_the_original(name):
    replay = load_replay(REPLAYS / f"{name}.replay.json")
    level = find_level(replay)
    world = World(level, seed=replay.seed)
    inputs = replay.tick_inputs()
    middle = min(90, replay.ticks // 2)
    for tick in range(middle):
        world.step(inputs(tick))
    branch = copy.deepcopy(world, {id(level): level})
    for tick in range(middle, min(middle + 60, replay.ticks)):
        world.step(inputs(tick))
        branch.step(inputs(tick))
    assert branch.state_hash() == world.state_hash()
    assert branch.level is world.level


def test_a_copied_world_with_many_moving_anchors_steps_on_as_the_original():
    """From BATCH_FROM moving anchors on, the bodies are read at once and found by their ids, which a copied
    body does not keep (a copy used to raise KeyError: the copied readers asked for the original's ids)."""
    import math

    import numpy as np

    from game.sim.coupling import BATCH_FROM
    from game.sim.input import Stroke, TickInput

    from .helpers import make_level

    anchors = [{"position": [100.0 + 60.0 * i, 600.0], "angle": -math.pi / 2,
                "motion": {"amplitude": [12.0, 6.0], "period": 0.8 + 0.05 * i, "phase": 0.3 * i}}
               for i in range(BATCH_FROM + 2)]
    level = make_level(anchors=anchors, blocks=[], rope={"damping": 0.2, "drag": 1.0})
    world = World(level)
    for i in range(len(anchors)):
        x, y = world.anchor_point(i)
        points = [(x + 15.0 * math.sin(3.0 * math.pi * t), y - 180.0 * t) for t in np.linspace(0.0, 1.0, 40)]
        assert world.add_stroke(Stroke(tuple(points), 6)).kind == "rope_made"
    for _ in range(5):
        world.step(TickInput())
    branch = copy.deepcopy(world, {id(level): level})
    for _ in range(10):
        world.step(TickInput())
        branch.step(TickInput())
    assert branch.state_hash() == world.state_hash()
