"""The model of game.solver.dynamics against an independent assembly, finite
differences, the rod's energy and momentum balance."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.curve import ArcCurve
from game.solver.dynamics import (
    Clamp,
    RopeModel,
    RopeState,
    accelerations,
    apply_tip_impulse,
    assemble,
    clamp_reaction,
    energy,
    kinetic_energy,
    potential_energy,
    tip_coupling,
    tip_motion,
)
from game.solver.dynamics.element_integrals import SERIES_TURN_LIMIT, element_columns
from game.solver.dynamics.model import ModelConstants
from game.solver.errors import SolverInputError
from game.solver.statics.gauss import gauss_unit
from game.solver.special import psi
from game.solver.statics import rest_rod

from .test_dynamics_reference import Reference, as_clamp, random_clamp, random_params


def _model(p):
    return RopeModel(
        p["lengths"][None],
        [p["ei"]],
        [p["rho_s"]],
        p["gravity"][None],
        p["kappa0"][None],
        p["tip_load"][None],
        [p["damping"]],
        [p["drag"]],
    )


def _case(seed, n, spread, moving=True, damping=0.2, drag=0.3, tip_load=(0.3, -0.1)):
    rng = np.random.default_rng(seed)
    p = random_params(rng, n, damping=damping, drag=drag, tip_load=tip_load)
    c = random_clamp(rng, moving)
    q, v = rng.normal(0.0, spread, n), rng.normal(0.0, 2.0, n)
    return p, c, q, v


@given(st.integers(1, 12), st.sampled_from([1e-9, 0.3, 1.5, 4.0]), st.integers(0, 10_000))
@example(1, 1e-9, 0)
@example(8, 4.0, 1)  # turns beyond the series: the closed-form path
@settings(max_examples=25, deadline=None)
def test_mass_force_and_energy_match_the_independent_assembly(n, spread, seed):
    p, c, q, v = _case(seed, n, spread)
    ref = Reference(p)
    model, clamp, state = _model(p), as_clamp(c), RopeState(q[None], v[None])
    tip = np.array([[0.5, 0.25]])
    parts = assemble(model, state, clamp, tip)
    mass, force = ref.mass(q, c), ref.force(q, v, c, 0.5 + 0.25j)
    assert np.abs(parts.mass[0] - mass).max() <= 1e-13 * np.abs(mass).max()
    assert np.abs(parts.force[0] - force).max() <= 1e-12 * (np.abs(force).max() + np.abs(mass).max())
    assert np.isclose(energy(model, state, clamp)[0], ref.energy(q, v, c), rtol=1e-12, atol=1e-12)
    assert np.allclose(parts.mass[0], parts.mass[0].T, rtol=0, atol=0)
    assert np.linalg.eigvalsh(parts.mass[0])[0] > 0


@pytest.mark.parametrize("limit", [1e-12, 0.5, 2.0, SERIES_TURN_LIMIT, 7.0, 20.0, 60.0])
def test_element_integrals_match_brute_force_quadrature(limit):
    """Series (|Y| <= pi) and halvings (beyond) against nested Gauss sums (60 nodes, 160 for the largest turns)."""
    rng = np.random.default_rng(int(limit * 7))
    turn = rng.uniform(-limit, limit, (3, 4))
    got = np.moveaxis(element_columns(turn), 0, -1)
    x, w = gauss_unit(60 if limit < 30 else 160)
    z = 1j * turn[..., None] * x
    partial = [x ** (k + 1) * psi(z, k) for k in range(3)]
    ends = [(w * x**k * np.exp(1j * turn[..., None] * x)).sum(axis=-1) for k in range(4)]
    means = [(partial[k] * w).sum(axis=-1) for k in range(3)]
    pairs = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2)]
    products = [(np.conj(partial[a]) * partial[b] * w).sum(axis=-1) for a, b in pairs]
    want = np.stack(ends + means + products + [np.conj(products[1])], axis=-1)
    assert np.abs(got - want).max() < 2e-14


def test_stiffness_is_the_rods_hessian_and_minus_the_force_jacobian():
    curve = ArcCurve([0.0, 0.0], 1.2, [0.4, -0.3, 0.8, 0.1], [0.5, 0.7, 0.4, 0.6])
    rod = rest_rod(curve, 0.8, [0.3, -9.81], tip_force=[0.2, -0.5])
    model, clamp = RopeModel.from_rods([rod]), Clamp.of_rods([rod])
    q = curve.curvatures + np.array([0.2, -0.1, 0.3, 0.05])
    zero = np.zeros_like(q)
    parts = assemble(model, RopeState(q[None], zero[None]), clamp)
    assert np.allclose(parts.stiffness[0], rod.hessian(q), rtol=1e-13, atol=1e-13 * np.abs(rod.hessian(q)).max())
    step = 1e-6
    columns = []
    for e in np.eye(4):
        plus = assemble(model, RopeState((q + step * e)[None], zero[None]), clamp, stiffness=False).force[0]
        minus = assemble(model, RopeState((q - step * e)[None], zero[None]), clamp, stiffness=False).force[0]
        columns.append(-(plus - minus) / (2 * step))
    assert np.allclose(np.array(columns).T, parts.stiffness[0], rtol=1e-6, atol=1e-6)
    # potential energy is the rod's, up to the constant that the rod leaves out
    shift = potential_energy(model, RopeState(q[None], zero[None]), clamp)[0] - rod.energy(q)
    other = potential_energy(model, RopeState(curve.curvatures[None], zero[None]), clamp)[0] - rod.energy(curve.curvatures)
    assert abs(shift - other) < 1e-12 * abs(rod.energy(q))


def test_gyroscopic_matrix_is_the_rate_derivative_of_the_force():
    p, c, q, v = _case(8, 5, 0.9, damping=0.0, drag=0.0)
    model, clamp = _model(p), as_clamp(c)
    parts = assemble(model, RopeState(q[None], v[None]), clamp)
    step = 1e-6
    columns = []
    for e in np.eye(5):
        plus = assemble(model, RopeState(q[None], (v + step * e)[None]), clamp, stiffness=False).force[0]
        minus = assemble(model, RopeState(q[None], (v - step * e)[None]), clamp, stiffness=False).force[0]
        columns.append((plus - minus) / (2 * step))
    fd = np.array(columns).T
    assert np.abs(parts.gyroscopic[0] - fd).max() < 1e-7 * np.abs(fd).max()
    assert np.abs(fd).max() > 1e-3


def test_rest_is_an_equilibrium_to_round_off():
    curve = ArcCurve([10.0, 5.0], 1.4, [0.02, -0.05, 0.03, 0.04, -0.01], [20.0, 15.0, 25.0, 10.0, 30.0])
    rod = rest_rod(curve, 0.01, [0.0, -981.0])
    model, clamp, state = RopeModel.from_rods([rod]), Clamp.of_rods([rod]), RopeState.at_rest([rod])
    parts = assemble(model, state, clamp)
    scale = rod.ei * curve.lengths * np.abs(rod.natural_curvatures - curve.curvatures).max()
    assert np.abs(parts.force[0]).max() < 1e-13 * scale.max()
    # against the acceleration that the elastic force alone would cause
    elastic = np.linalg.solve(parts.mass[0], rod.ei * curve.lengths * (rod.natural_curvatures - curve.curvatures))
    assert np.abs(accelerations(model, state, clamp)).max() < 1e-13 * np.abs(elastic).max()


def test_kinetic_energy_with_a_still_clamp_is_the_mass_quadratic_form():
    p, c, q, v = _case(3, 5, 0.6, moving=False)
    model, clamp, state = _model(p), as_clamp(c), RopeState(q[None], v[None])
    mass = assemble(model, state, clamp).mass[0]
    assert np.isclose(kinetic_energy(model, state, clamp)[0], 0.5 * v @ mass @ v, rtol=1e-13)


def test_tip_coupling_is_consistent_with_the_mass_matrix():
    p, c, q, v = _case(5, 6, 0.7)
    model, clamp, state = _model(p), as_clamp(c), RopeState(q[None], v[None])
    coupling = tip_coupling(model, state, clamp)
    parts = assemble(model, state, clamp)
    jac = parts.tip_jacobian[0]
    assert np.allclose(coupling.inverse_mass[0], jac @ np.linalg.solve(parts.mass[0], jac.T), rtol=1e-12)
    assert np.allclose(coupling.inverse_mass[0], coupling.inverse_mass[0].T, rtol=1e-12)
    assert np.all(np.linalg.eigvalsh(coupling.inverse_mass[0]) > 0)
    # the tip velocity, by finite differences of the tip position along the motion
    step = 1e-6
    later = tip_coupling(model, RopeState((q + step * v)[None], v[None]), clamp.advanced(step)).position
    earlier = tip_coupling(model, RopeState((q - step * v)[None], v[None]), clamp.advanced(-step)).position
    assert np.allclose((later - earlier) / (2 * step), coupling.velocity, rtol=1e-7, atol=1e-7)
    # an impulse P changes the tip velocity by W P and, with the clamp still
    # (a moving clamp also works on the rope), the kinetic energy by P . (v + v') / 2
    clamp = as_clamp(dict(c, v0=0j, w0=0.0, a0=0j, alpha0=0.0))
    coupling = tip_coupling(model, state, clamp)
    impulse = np.array([[0.3, -0.7]])
    after = apply_tip_impulse(state, coupling, impulse)
    new = tip_coupling(model, after, clamp)
    assert np.allclose(new.velocity - coupling.velocity, impulse @ coupling.inverse_mass[0].T, rtol=1e-12)
    work = impulse[0] @ (new.velocity[0] + coupling.velocity[0]) / 2
    gain = kinetic_energy(model, after, clamp)[0] - kinetic_energy(model, state, clamp)[0]
    assert np.isclose(gain, work, rtol=1e-11)


@pytest.mark.parametrize("turn", [0.7, 2.0 * SERIES_TURN_LIMIT])
def test_tip_motion_gives_the_couplings_kinematics_bit_for_bit(turn):
    p, c, q, v = _case(8, 5, turn)
    model, clamp, state = _model(p), as_clamp(c), RopeState(q[None], v[None])
    coupling = tip_coupling(model, state, clamp)
    motion = tip_motion(model, state, clamp)
    parts = assemble(model, state, clamp, np.array([[1.5, -2.0]]))
    assert np.array_equal(motion.position, coupling.position)
    assert np.array_equal(motion.velocity, coupling.velocity)
    assert np.array_equal(motion.jacobian, parts.tip_jacobian)
    # and the tip Jacobian is the derivative of the tip position
    step = 1e-7
    for i in range(q.size):
        bump = np.zeros_like(q)
        bump[i] = step
        ahead = tip_motion(model, RopeState((q + bump)[None], v[None]), clamp).position
        behind = tip_motion(model, RopeState((q - bump)[None], v[None]), clamp).position
        assert np.allclose((ahead - behind)[0] / (2 * step), motion.jacobian[0, :, i], rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_clamp_reaction_balances_linear_and_angular_momentum(seed):
    p, c, q, v = _case(seed, 4, 0.8)
    ref = Reference(p)
    model, clamp, state = _model(p), as_clamp(c), RopeState(q[None], v[None])
    tip_force = np.array([[0.4, 0.9]])
    a = accelerations(model, state, clamp, tip_force)[0]
    force, torque = clamp_reaction(model, state, clamp, a[None], tip_force)

    def shifted(dt):
        moved = dict(c)
        moved["r0"] = c["r0"] + dt * c["v0"] + 0.5 * dt * dt * c["a0"]
        moved["theta0"] = c["theta0"] + dt * c["w0"] + 0.5 * dt * dt * c["alpha0"]
        moved["v0"] = c["v0"] + dt * c["a0"]
        moved["w0"] = c["w0"] + dt * c["alpha0"]
        return ref.momenta(q + dt * v, v + dt * a, moved)

    step = 1e-5
    (lin_p, ang_p), (lin_m, ang_m) = shifted(step), shifted(-step)
    d_linear, d_angular = (lin_p - lin_m) / (2 * step), (ang_p - ang_m) / (2 * step)
    # external forces: clamp, gravity, tip force and tip load, drag
    _, jac, w, pos = ref._frame(q, c)
    velocity = c["v0"] + c["w0"] * 1j * (pos - c["r0"]) + jac @ v
    gravity = p["rho_s"] * complex(*p["gravity"])
    tip_load = complex(*p["tip_load"]) + complex(*tip_force[0])
    tip = ref._frame(q, c)[0].tip[0]
    drag = -p["drag"] * w * velocity
    total = complex(*force[0]) + gravity * w.sum() + tip_load + drag.sum()
    assert abs(d_linear - total) < 1e-6 * (1 + abs(total))
    moment = (
        np.imag(np.conj(c["r0"]) * complex(*force[0]))
        + torque[0]
        + np.sum(w * np.imag(np.conj(pos) * gravity))
        + np.imag(np.conj(tip) * tip_load)
        + np.sum(np.imag(np.conj(pos) * drag))
    )
    assert abs(d_angular - moment) < 1e-6 * (1 + abs(moment))


def test_static_clamp_reaction_carries_the_weight():
    curve = ArcCurve([0.0, 0.0], 0.3, [0.5, -0.2, 0.3], [0.4, 0.5, 0.6])
    rod = rest_rod(curve, 2.0, [0.0, -9.81], tip_force=[0.0, -1.5])
    model, clamp, state = RopeModel.from_rods([rod]), Clamp.of_rods([rod]), RopeState.at_rest([rod])
    force, torque = clamp_reaction(model, state, clamp, np.zeros((1, 3)))
    assert np.allclose(force[0], [0.0, 2.0 * 9.81 * curve.total_length + 1.5], rtol=1e-13)
    points = curve.sample(4001) - curve.origin
    # the weight's moment about the clamp, by the trapezoid rule (a check, not the method)
    arm = np.trapezoid(points[:, 0], dx=curve.total_length / 4000)
    moment = -2.0 * 9.81 * arm - 1.5 * (curve.tip[0] - curve.origin[0])
    assert np.isclose(-torque[0], moment, rtol=1e-6)


def test_bad_parameters_raise_one_line_errors():
    with pytest.raises(SolverInputError):
        RopeModel([[1.0, -1.0]], [1.0], [1.0], [[0, -1]], [[0, 0]], [[0, 0]], [0.0], [0.0])
    with pytest.raises(SolverInputError):
        RopeModel([[1.0, 1.0]], [1.0], [1.0], [[0, -1]], [[0, 0, 0]], [[0, 0]], [0.0], [0.0])
    with pytest.raises(SolverInputError):
        RopeModel([[1.0]], [1.0], [1.0], [[0, -1]], [[0]], [[0, 0]], [-0.1], [0.0])
    with pytest.raises(SolverInputError):
        Clamp.fixed([[0.0, math.nan]], [0.0])


@pytest.mark.parametrize("rows", [[0], [1, 3], [2, 4, 5, 6], [0, 1, 2, 3, 4, 5, 6]])
def test_a_taken_models_constants_are_those_it_would_build(rows):
    # the ropes differ in every parameter, and only some are damped, dragged or loaded
    rng = np.random.default_rng(3)
    count, n = 7, 9
    model = RopeModel(
        rng.uniform(1.0, 50.0, (count, n)), rng.uniform(1.0, 1e4, count), rng.uniform(1e-4, 1e-2, count),
        rng.normal(size=(count, 2)) * 900.0, rng.normal(size=(count, n)) * 0.01,
        np.where(rng.random((count, 1)) < 0.5, 0.0, rng.normal(size=(count, 2))),
        np.where(rng.random(count) < 0.5, 0.0, 0.02), np.where(rng.random(count) < 0.5, 0.0, 1e-4),
    )
    index = np.array(rows)
    taken = model.take(index)
    built = ModelConstants.of(RopeModel(*(getattr(model, name)[index] for name in RopeModel.__dataclass_fields__)))
    for name in ModelConstants.__dataclass_fields__:
        mine, theirs = getattr(taken.constants, name), getattr(built, name)
        if isinstance(theirs, bool):
            assert mine == theirs, name
        else:
            assert mine.shape == theirs.shape and mine.dtype == theirs.dtype, name
            assert mine.tobytes() == theirs.tobytes(), name
    for name in RopeModel.__dataclass_fields__:
        assert np.array_equal(getattr(taken, name), getattr(model, name)[index]), name
