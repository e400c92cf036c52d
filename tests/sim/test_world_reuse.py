"""The world's ropes step the same, bit for bit, without anything reused from the last substep.

The rope stepper hands the engine the evaluation it made at the end of the
last substep (the energy guard's, for held ropes); the engine takes it only
where state, clamp and tip forces are equal by value. Reusing is only a
saving: played with nothing reused, level 1's solution (a held pull, the
flight, the landing) ends in the same state bit for bit, and so does a level
whose rope lies over a peg (the engine also hands on which ropes touched, so
that their contacts are looked for without the screen).
"""

import hashlib
import pathlib

import numpy as np
import pytest

from game.sim import rope_step
from game.sim.replay import find_level, load_replay
from game.sim.world import World

REPLAYS = pathlib.Path(__file__).resolve().parents[1] / "replays"


def _played(monkeypatch, name: str, reuse: bool) -> str:
    if not reuse:
        step = rope_step.engine.step
        monkeypatch.setattr(rope_step.engine, "step", lambda *a, **k: step(*a, **{**k, "reuse": rope_step.engine.NO_REUSE}))
    replay = load_replay(REPLAYS / f"{name}.replay.json")
    world = World(find_level(replay), seed=replay.seed)
    inputs = replay.tick_inputs()
    digest = hashlib.sha256()
    for tick in range(replay.ticks):
        world.step(inputs(tick))
        for rope in world.ropes.values():
            digest.update(rope.state.curvatures.tobytes() + rope.state.rates.tobytes())
        body = world.character
        digest.update(np.array([*body.position, *body.velocity]).tobytes())
    monkeypatch.undo()
    return f"{world.outcome} {digest.hexdigest()}"


@pytest.mark.parametrize("name", ["01_first_swing", "31_over_the_peg"])
def test_a_level_plays_the_same_bits_with_nothing_reused(monkeypatch, name):
    assert _played(monkeypatch, name, reuse=True) == _played(monkeypatch, name, reuse=False)
