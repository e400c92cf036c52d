"""The Gauss-node assembly of a lone rope against the closed forms, and the integrator's use of it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, RopeState, assemble, energy, energy_parts
from game.solver.integrators import LinearlyImplicitEuler
from game.solver.node_assembly import LARGEST_N, LEVELS, TURN_LIMIT, NodeEvaluation, evaluate, node_rules
from game.solver.statics import rest_rod


def lone_rope(n, turn_norm, seed, *, damping=0.0, tip_load=(0.0, 0.0), margin=None):
    """A rope of n arcs whose element turns have the Euclidean norm ``turn_norm``, and a state with rates.

    It rests in its drawn shape with EI = ``margin`` x its stability threshold
    (1.5 x by default; a single arc's threshold is 0, and then EI is the default one's).
    """
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(10.0, 40.0, n)
    turns = rng.normal(size=n)
    turns *= turn_norm / np.linalg.norm(turns)
    curve = ArcCurve(rng.uniform(-50.0, 50.0, 2), rng.uniform(-3.0, 3.0), turns / lengths, lengths)
    rod = rest_rod(curve, 5e-4, [0.0, -900.0], tip_force=tip_load)
    if margin is not None and rod.ei_min_exact > 0.0:
        rod = rest_rod(curve, 5e-4, [0.0, -900.0], tip_force=tip_load, ei=margin * rod.ei_min_exact)
    model = RopeModel.from_rods([rod], damping=damping)
    rates = rng.normal(size=(1, n)) * 2.0 / lengths
    return model, Clamp.of_rods([rod]), RopeState(np.array(rod.curve.curvatures)[None], rates)


def relative(found, expected, scale=None):
    return float(np.max(np.abs(found - expected)) / (np.max(np.abs(expected)) if scale is None else scale))


@given(
    n=st.integers(1, LARGEST_N),
    turn_norm=st.floats(1e-9, 0.9999 * TURN_LIMIT),  # at the limit itself round-off decides
    seed=st.integers(0, 2**16),
    damped=st.booleans(),
    loaded=st.booleans(),
    pulled=st.booleans(),
)
@example(1, 1e-9, 0, False, False, True)  # one straight element
@example(10, 0.9999 * TURN_LIMIT, 3, False, False, False)  # at the turn limit
@example(1, 0.9999 * TURN_LIMIT, 3, False, False, False)  # one element turning by the limit
@example(7, 0.9999 * LEVELS[0][0], 5, False, False, False)  # at the cheaper level's limit
@example(1, 0.9999 * LEVELS[0][0], 2, False, False, False)  # one element turning by it
@example(1, 1.001 * LEVELS[0][0], 2, False, False, False)  # just beyond it
@example(LARGEST_N, 2.0, 7, True, True, True)
@settings(max_examples=60, deadline=None)
def test_the_node_assembly_equals_the_closed_forms_to_round_off(n, turn_norm, seed, damped, loaded, pulled):
    model, clamp, state = lone_rope(n, turn_norm, seed, damping=0.3 if damped else 0.0, tip_load=(0.2, -0.1) if loaded else (0.0, 0.0))
    pull = np.array([[0.3, 0.7]]) if pulled else None  # an external tip force, as a hand holding the tip
    closed = assemble(model, state, clamp, pull, gyroscopic=False)
    potential, kinetic = energy_parts(model, state, clamp)
    spinning = evaluate(model, state, clamp, gyroscopic=True, tip_force=pull)
    closed_spinning = assemble(model, state, clamp, pull, gyroscopic=True)
    # |J| ~ l L, |d sigma / d q'| ~ theta' l L: the size of the rate derivative's terms
    spin_scale = model.rho_s[0] * np.abs(state.rates * model.lengths).sum() * model.lengths.max() ** 2 * model.lengths.sum() ** 3
    assert relative(spinning.gyroscopic, closed_spinning.gyroscopic[0], spin_scale) < 1e-13
    evaluation = evaluate(model, state, clamp, tip_force=pull)
    assert evaluation.gyroscopic is None
    assert np.array_equal(evaluation.force, spinning.force)
    nodes, node_potential, node_kinetic, momentum = evaluation.assembly(), evaluation.potential, evaluation.kinetic, evaluation.momentum
    assert relative(nodes.mass, closed.mass) < 1e-13
    # H = EI l minus nearly as much load (EI is 1.5 x the threshold): measure it against its parts
    load_scale = model.rho_s[0] * 900.0 * model.lengths.sum() ** 3
    assert relative(nodes.stiffness, closed.stiffness, np.max(model.constants.ei_l) + load_scale) < 1e-13
    assert relative(nodes.tip_jacobian, closed.tip_jacobian) < 1e-13
    # the force of a rope at rest in its drawn shape is round-off: measure it against its parts
    force_scale = np.max(np.abs(model.constants.ei_l * (state.curvatures - model.natural_curvatures))) + np.max(
        np.abs(closed.geometry.mean_jacobian * model.constants.weight_column)
    )
    assert relative(nodes.force, closed.force, force_scale) < 1e-13
    energy_scale = abs(potential[0]) + kinetic[0] + model.rho_s[0] * 900.0 * model.lengths.sum() * np.abs(closed.geometry.tip)
    assert abs(node_potential - potential[0]) < 1e-13 * energy_scale
    assert abs(node_kinetic - kinetic[0]) <= 1e-13 * kinetic[0]
    assert relative(momentum, (closed.mass @ state.rates[:, :, None])[0, :, 0]) < 1e-13
    assert np.array_equal(nodes.damping, closed.damping) and nodes.gyroscopic is None
    # the shape's geometry, when asked for, is the closed form's
    assert nodes.geometry is closed.geometry


def test_the_nodes_cover_lone_ropes_of_few_elements_without_drag_and_turns_within_the_limit():
    model, clamp, state = lone_rope(6, 1.0, 1)
    assert node_rules(model) is node_rules(model) and len(node_rules(model)) == len(LEVELS)
    pair = RopeModel(np.repeat(model.lengths, 2, axis=0), [1.0, 1.0], [1.0, 1.0], [[0, -1]] * 2, np.zeros((2, 6)), np.zeros((2, 2)), 0.0, 0.0)
    assert node_rules(pair) == () and evaluate(pair, RopeState(np.zeros((2, 6)), np.zeros((2, 6))), Clamp.fixed(np.zeros((2, 2)), [0, 0])) is None
    assert node_rules(RopeModel(model.lengths, 1.0, 1.0, [0, -1], np.zeros((1, 6)), [0, 0], 0.0, 0.1)) == ()
    long = RopeModel(np.ones((1, LARGEST_N + 1)), 1.0, 1.0, [0, -1], np.zeros((1, LARGEST_N + 1)), [0, 0], 0.0, 0.0)
    assert node_rules(long) == ()
    beyond = RopeState(state.curvatures * 0.0 + 1.01 * TURN_LIMIT / math.sqrt(6) / model.lengths, state.rates)
    assert evaluate(model, beyond, clamp) is None


@pytest.mark.parametrize(("softness", "swing", "pull"), [(None, 0.0, 0.0), (None, 1.0, 0.0), (0.5, 0.0, 0.0), (None, 0.0, 0.05)])
def test_a_lone_rope_steps_as_the_same_rope_in_a_closed_form_batch(softness, swing, pull):
    """A batch of two is assembled from the closed forms, the lone rope from the nodes.

    The rope is let go from 0.5 % off its drawn shape, or (``swing``, rad/s
    per element) swinging: then it turns by more than 0.02 rad per step and
    both paths take the centripetal force's rate derivative; or pulled at its
    tip (``pull``, force, as a hand holding it; no energy check then). At half its
    stiffness threshold (``softness``) its stiffness is not positive
    definite: the falling modes are clipped on both paths, and neither gains
    energy.
    """
    model, clamp, state = lone_rope(10, 1.5, 11, damping=0.0 if softness else 0.05, margin=softness)
    rates = swing / model.lengths * np.cos(np.arange(10))
    state = RopeState(state.curvatures * 1.005, rates)
    if softness:
        assert np.linalg.eigvalsh(assemble(model, state, clamp).stiffness[0])[0] < 0.0
    pair = RopeModel(*(np.repeat(getattr(model, name), 2, axis=0) for name in ("lengths", "ei", "rho_s", "gravity", "natural_curvatures", "tip_load", "damping", "drag")))
    pair_clamp = Clamp.fixed(np.repeat(clamp.position, 2, axis=0), np.repeat(clamp.angle, 2))
    lone, both = LinearlyImplicitEuler(), LinearlyImplicitEuler()
    lone_state, start = state, state
    pair_state = RopeState(np.repeat(state.curvatures, 2, axis=0), np.repeat(state.rates, 2, axis=0))
    energies, from_nodes, motion = [energy(model, lone_state, clamp)[0]], 0, 0.0
    force = np.array([[pull, -pull]]) if pull else None
    for _ in range(120):
        result = lone.step(model, lone_state, 1.0 / 60.0, clamp, force)
        from_nodes += isinstance(result.linearized[2], NodeEvaluation)
        lone_state = result.state
        pair_state = both.step(pair, pair_state, 1.0 / 60.0, pair_clamp, None if force is None else np.repeat(force, 2, axis=0)).state
        energies.append(energy(model, lone_state, clamp)[0])
        motion = max(motion, np.max(np.abs((lone_state.curvatures - start.curvatures) * model.lengths)))
    assert from_nodes == 120 and not node_rules(pair)
    assert motion > 1e-3  # rad: the rope moved
    angle_error = np.max(np.abs((lone_state.curvatures - pair_state.curvatures[:1]) * model.lengths))
    assert angle_error < 1e-10 * motion
    if not pull:
        assert np.all(np.diff(energies) <= 1e-12 * np.abs(energies).max())


@given(
    n=st.integers(1, LARGEST_N),
    stiffness=st.sampled_from([1.01, 10.0, 1e4]),
    rate=st.sampled_from([30.0, 60.0, 240.0, 1000.0]),
    seed=st.integers(0, 2**16),
)
@example(1, 1.01, 30.0, 0)
@example(LARGEST_N, 1e4, 30.0, 1)
@settings(max_examples=20, deadline=None)
def test_a_lone_rope_on_the_nodes_never_gains_energy_nor_blows_up(n, stiffness, rate, seed):
    """Let go 5 % off its shape and kicked: 150 steps of the stable integrator, whichever assembly each step takes."""
    model, clamp, state = lone_rope(n, 1.0, seed, margin=stiffness)
    state = RopeState(state.curvatures * 1.05, state.rates * 0.1)
    stepper, h = LinearlyImplicitEuler(), 1.0 / rate
    energies, from_nodes = [energy(model, state, clamp)[0]], 0
    for _ in range(150):
        result = stepper.step(model, state, h, clamp)
        from_nodes += isinstance(result.linearized[2], NodeEvaluation)
        state = result.state
        energies.append(energy(model, state, clamp)[0])
    assert np.all(np.isfinite(state.curvatures)) and np.all(np.isfinite(state.rates))
    assert np.all(np.diff(energies) <= 1e-12 * np.abs(energies).max())
    assert from_nodes > 0
