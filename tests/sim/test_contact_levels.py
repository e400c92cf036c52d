"""The levels made for rope contact (world 3) need it: their solutions lose when the ropes pass through blocks.

Each has its rope drawn over a block (a peg, two pegs, a shelf, a wedge) that the
climber then swings from; without contact the rope passes through it, the
climber swings from the far anchor instead and falls off the bottom.
"""

import pathlib

import pytest

from game.sim.level import load_level
from game.sim.replay import find_level, load_replay
from game.sim.world import World

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONTACT_LEVELS = ("26_two_pegs", "29_over_the_shelf", "31_over_the_peg", "36_over_the_wedge")
#: ticks a run may go on after the replay's end before it counts as undecided
AFTER = 300


@pytest.mark.parametrize("name", CONTACT_LEVELS)
def test_a_contact_levels_solution_loses_without_contact(name):
    replay = load_replay(ROOT / "tests" / "replays" / f"{name}.replay.json")
    level = find_level(replay)
    assert load_level(ROOT / "levels" / f"{name}.json").teaching.world == 3
    outcomes = {}
    for contact in (True, False):
        world = World(level, seed=replay.seed, substeps=replay.substeps, contact=contact)
        input_at = replay.tick_inputs()
        for tick in range(replay.ticks + AFTER):
            world.step(input_at(tick))
            if world.outcome != "unfinished":
                break
        outcomes[contact] = world.outcome
    assert outcomes == {True: "won", False: "lost"}
