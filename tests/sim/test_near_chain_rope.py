"""A rope drawn in a shape that nearly hangs is no chain of free links: let go after a pull, it never winds up.

The data are the level 08_two_anchors and its solution as they were on 2026-12-24
(``tests/data/near_chain``): the drawn shape nearly hangs, so its stiffness threshold is
7e-10 of its floor, and at the shipped margin the rope got EI 0.27. After the let-go its
8 px tip arc whipped round its neighbour, wound up 54 rad at 1300 rad/s and the
engine reset the rope (a ``rope_snapped`` event). The default stiffness is now at least
``margin * SOFTEST * floor`` (:mod:`game.solver.statics.rest`).
"""

import pathlib

import numpy as np

from game.sim.level import TICK, load_level
from game.sim.replay import load_replay

from .settle import let_go

DATA = pathlib.Path(__file__).resolve().parents[1] / "data" / "near_chain"


def test_a_nearly_hanging_rope_let_go_after_a_pull_is_never_reset_and_never_whips():
    level = load_level(DATA / "level.json")
    replay = load_replay(DATA / "attempt.replay.json")
    world = let_go(level, replay.tick_inputs(), replay.ticks)
    assert world is not None, "the attempt never lets go"
    fastest = 0.0
    for _ in range(round(5.0 / TICK)):
        assert not any(event.kind == "rope_snapped" for event in world.step()), "the engine reset the rope"
        for rope in world.ropes.values():
            # each arc's turn rate (rad/s): an arc of the old rope reached 1332, the new one's at most 5.5
            fastest = max(fastest, float(np.abs(rope.state.rates[0] * np.asarray(rope.rod.curve.lengths)).max()))
    assert fastest < 20.0
