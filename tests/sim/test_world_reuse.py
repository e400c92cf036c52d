"""The world's ropes step the same, bit for bit, without anything reused from the last substep.

The rope stepper hands the engine the evaluation it made at the end of the
last substep (the energy guard's, for held ropes); the engine takes it only
where state, clamp and tip forces are equal by value. Reusing is only a
saving: played with nothing reused, level 1's solution (a held pull, the
flight, the landing) ends in the same state bit for bit, and so does a level
whose rope lies over a peg (the engine also hands on which ropes touched, so
that their contacts are looked for without the screen), and a rope that bobs
onto a block again and again (the engine hands on how far each rope was from
the blocks, so that a rope still far from them is not screened again).
"""

import hashlib
import pathlib

import numpy as np
import pytest

from game.bench.world import _bobbing_level, _hanging_stroke
from game.sim import rope_step
from game.sim.level import level_from_dict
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


def _bobbing(monkeypatch, reuse: bool) -> tuple[str, int, int]:
    """(state digest, steps with a contact, steps that skipped the screen) of a rope bobbing onto a block."""
    step = rope_step.engine.step
    counts = {"touched": 0, "skipped": 0}

    def counted(*args, **kwargs):
        if not reuse:
            kwargs["reuse"] = rope_step.engine.NO_REUSE
        done = step(*args, **kwargs)
        counts["touched"] += bool(done.reuse.touched)
        counts["skipped"] += any(entry is kwargs["reuse"].clear.get(rope) for rope, entry in done.reuse.clear.items())
        return done

    monkeypatch.setattr(rope_step.engine, "step", counted)
    world = World(level_from_dict(_bobbing_level(True)), contact=True)
    assert world.add_stroke(_hanging_stroke(*world.anchor_point(0))).kind == "rope_made"
    digest = hashlib.sha256()
    for _ in range(150):  # 2.5 s: the anchor's period is 1 s
        world.step()
        rope = world.ropes[0]
        digest.update(rope.state.curvatures.tobytes() + rope.state.rates.tobytes())
    monkeypatch.undo()
    return digest.hexdigest(), counts["touched"], counts["skipped"]


def test_a_rope_bobbing_onto_a_block_steps_the_same_bits_with_nothing_reused(monkeypatch):
    reused, touched, skipped = _bobbing(monkeypatch, reuse=True)
    fresh, touched_fresh, skipped_fresh = _bobbing(monkeypatch, reuse=False)
    assert reused == fresh
    # it met the block, and between its visits the screen was skipped (never when nothing is reused)
    assert touched == touched_fresh > 20
    assert skipped > 20 and skipped_fresh == 0
