"""A rope's state as the rope stepper leaves it (its rows, a RopeState made when asked), its solver clamp made
once per clamp motion, and clamp motions read into one array (game.sim.rope, game.sim.coupling)."""

import math

import numpy as np

from game.sim.coupling import ClampMotion, motion_rows
from game.sim.input import Stroke
from game.sim.world import World
from game.solver.dynamics import RopeState

from .helpers import make_level


def _rope():
    world = World(make_level(blocks=[]))
    x, y = world.anchor_point(0)
    points = tuple((x + 10.0 * math.sin(3.0 * t), y - 150.0 * t) for t in np.linspace(0.0, 1.0, 30))
    assert world.add_stroke(Stroke(points, 6)).kind == "rope_made"
    return world.ropes[0]


def test_a_stepped_rope_keeps_the_engines_rows_and_makes_its_state_of_them():
    rope = _rope()
    n = len(rope.curvatures)
    curvatures, rates = np.linspace(0.0, 0.01, n), np.linspace(-1.0, 1.0, n)
    rope.stepped(curvatures, rates, 3, False, True)
    assert rope.rows[0] is curvatures and rope.rows[1] is rates
    assert (rope.calm, rope.asleep, rope.snapped) == (3, False, True)
    state = rope.state
    assert state.curvatures.shape == (1, n) and np.shares_memory(state.curvatures, curvatures)
    assert state.rates.tolist() == [rates.tolist()]
    assert rope.state is state, "made once until the next step"
    other = RopeState(np.zeros((1, n)), np.ones((1, n)))
    rope.state = other
    assert rope.state is other and rope.rates.tolist() == [1.0] * n and rope.curvatures.tolist() == [0.0] * n


def test_a_ropes_solver_clamp_is_one_object_per_clamp_motion():
    rope = _rope()
    clamp = rope.clamp_now()
    assert rope.clamp_now() is clamp
    rope.motion = rope.motion._replace(x=rope.motion.x + 1.0)
    moved = rope.clamp_now()
    assert moved is not clamp and moved.position[0].tolist() == [rope.motion.x, rope.motion.y]
    assert rope.clamp_now() is moved


def test_motion_rows_have_the_bits_of_the_motions():
    motions = [ClampMotion(1.5, -0.0, math.pi, math.inf, -math.inf, 1e-300, -2.0, 3.0, 4.0),
               ClampMotion(*range(9)), ClampMotion(math.nan, *([0.25] * 8))]
    rows = motion_rows(motions)
    assert rows.shape == (3, 9)
    assert rows.tobytes() == np.array(motions, dtype=float).tobytes()
    assert motion_rows([]).shape == (0, 9)
