"""Held ropes touch the blocks: the hand constraint and the contacts solved together (game/solver/dynamics/held_contact.py)."""

import numpy as np
import pytest

from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, contact, energy, engine, tip_motion
from game.solver.statics import rest_rod

H = 1.0 / 240.0
RADIUS = 3.0
#: x from 100 to 200, top at 90: the rope arches 40 px over it, its tip beyond its right edge
BLOCK = [(100.0, -200.0), (200.0, -200.0), (200.0, 90.0), (100.0, 90.0)]


def _held_rope(n=10):
    curve = ArcCurve((0.0, 100.0), 0.5, np.full(n, -1.0 / 300.0), np.full(n, 30.0))
    rod = rest_rod(curve, 0.0002, [0.0, -900.0], margin=7.5)
    model = RopeModel.from_rods([rod], damping=0.02)
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    clamp = Clamp.of_rods([rod])
    return ropes, clamp


def _depth(model, q, clamp, obstacles, spacing=0.5):
    lengths = model.lengths[0]
    element, u = contact.samples(lengths, spacing, skip=RADIUS)
    points = contact.positions(lengths, q, clamp.position[0], float(clamp.angle[0]), element, u)
    distance, _, _ = contact.distances(obstacles, np.arange(len(obstacles)), points)
    return float(max(0.0, -(distance - RADIUS).min()))


def _pull(contacts, mass, ticks=480):
    """The tip, held by a body of ``mass`` (np.inf: a kinematic hand), is pulled down past the block's right edge.

    The kinematic hand goes from (288, 100) to (215, 0) in the first half, then stays: the rope
    wraps on the block's corner (200, 90) with about 8 px to spare; the body falls on the rope.
    """
    ropes, clamp = _held_rope()
    model = ropes.models[0]
    state = engine.EngineState.at_rest(ropes)
    hand = tip_motion(model, state.rope(0), clamp).position[0].copy()
    velocity = np.zeros(2)
    coupling = (np.zeros((2, 2)) if np.isinf(mass) else np.eye(2) / mass)[None, None]
    block = contact.Obstacles.of([BLOCK], [0.5])
    deepest, misses, energies, touched = 0.0, 0.0, [], 0
    for k in range(ticks):
        drive_velocity = np.array((-73.0, -100.0)) * 240.0 / (ticks // 2) if k < ticks // 2 else np.zeros(2)
        free = drive_velocity if np.isinf(mass) else velocity + H * np.array((0.0, -900.0))
        holds = engine.Holds(np.array([0]), coupling, hand[None], free[None])
        done = engine.step(ropes, state, engine.Drive(clamp, clamp, np.zeros((1, 2)), holds, contacts), H)
        assert not done.snapped.any()
        velocity = free - (coupling[0, 0] @ done.held.impulse[0])
        hand = hand + H * velocity
        state = done.state
        if done.contacts is not None:
            touched = max(touched, len(done.contacts.rope))
        deepest = max(deepest, _depth(model, state.curvatures[0], clamp, block))
        misses = max(misses, done.held.residual)
        energies.append(float(energy(model, state.rope(0), clamp)[0]) + (0.0 if np.isinf(mass) else 0.5 * mass * velocity @ velocity + mass * 900.0 * hand[1]))
    return deepest, misses, np.array(energies), touched


@pytest.mark.parametrize("mass", [np.inf, 0.1])
def test_a_held_rope_pulled_across_a_block_edge_wraps_on_it_no_more_than_1_px_inside(mass):
    contacts = contact.Contacts.of(contact.Obstacles.of([BLOCK], [0.5]), [RADIUS])
    deepest, misses, _, touched = _pull(contacts, mass)
    assert touched >= 2
    assert deepest <= 1.0
    assert misses <= 0.01  # the hand still holds the tip
    without, _, _, _ = _pull(None, mass)
    assert without > 10.0  # the test can fail: without contact the rope cuts through the block


def test_a_body_falling_on_a_held_rope_over_a_corner_never_gains_energy_from_the_contact():
    """The body (mass 0.1) falls on its rope, which wraps over the block's corner and swings it:
    the total energy (rope + body, in gravity) never rises from one step to the next by more than
    pymunk's creep would (here the body is integrated the same way: m g^2 h^2 / 2)."""
    contacts = contact.Contacts.of(contact.Obstacles.of([BLOCK], [0.5]), [RADIUS])
    _, _, energies, touched = _pull(contacts, 0.1)
    assert touched >= 2
    creep = 0.5 * 0.1 * 900.0**2 * H * H
    assert np.diff(energies).max() <= creep + 1e-9 * abs(energies).max()
    assert energies[-1] < energies[0]  # friction and the inelastic contacts took some
