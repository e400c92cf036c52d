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


    from game.sim.coupling import BATCH_FROM
    from game.sim.input import TickInput

    from .helpers import hang_wavy_ropes, shaken_level

    level = shaken_level(BATCH_FROM + 2)
    world = World(level)
    hang_wavy_ropes(world)
    for _ in range(5):
        world.step(TickInput())
    branch = copy.deepcopy(world, {id(level): level})
    for _ in range(10):
        world.step(TickInput())
        branch.step(TickInput())
    assert branch.state_hash() == world.state_hash()
