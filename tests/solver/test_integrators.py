"""Integrators: declared order against an independent reference, exact rest,
energy behaviour."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, RopeState, energy
from game.solver.errors import SolverInputError
from game.solver.dynamics.integrators import INTEGRATORS, ImplicitMidpoint, LinearlyImplicitEuler, integrator
from game.solver.statics import rest_rod

from .test_dynamics_reference import Reference, as_clamp


def game_rope(n, *, turns=-2.0, length=300.0, origin=(0.0, 0.0), theta0=1.2, margin=1.5, tip_force=None):
    """A rope as the game draws it: pixels, y up, g = 981 px/s^2, EI = margin * threshold."""
    arc = np.linspace(0.0, 1.0, n)
    curve = ArcCurve(origin, theta0, np.full(n, turns / length) * np.cos(3.0 * arc), np.full(n, length / n))
    rod = rest_rod(curve, 0.01, [0.0, -981.0], tip_force=tip_force)
    if margin != 1.5:
        rod = rest_rod(curve, 0.01, [0.0, -981.0], ei=margin * rod.ei_min_exact, tip_force=tip_force)
    return rod


def run(name, model, state, clamp, h, steps, tip_force=None):
    """States after every step, (steps + 1, B, N) curvatures and rates, and the energies."""
    step = INTEGRATORS[name]()
    curvatures, rates, energies = [state.curvatures], [state.rates], [energy(model, state, clamp)]
    for _ in range(steps):
        state = step.step(model, state, h, clamp, tip_force).state
        curvatures.append(state.curvatures)
        rates.append(state.rates)
        energies.append(energy(model, state, clamp))
    return np.array(curvatures), np.array(rates), np.array(energies)


# ------------------------------------------------------------------ order
PARAMS = {
    "lengths": np.array([0.5, 0.4, 0.6]),
    "ei": 4.0,
    "rho_s": 1.2,
    "gravity": np.array([0.5, -9.81]),
    "kappa0": np.array([0.6, -0.4, 0.9]),
    "tip_load": np.array([0.2, -0.3]),
    "damping": 0.02,
    "drag": 0.1,
}
TIP_FORCE = np.array([0.8, 0.4])
START = (np.array([0.2, 0.5, -0.3]), np.array([0.5, -1.0, 2.0]))


def _path(t):
    """A clamp moving along a smooth path (complex position)."""
    return {
        "r0": 0.1 * math.sin(3 * t) + 0.05j * math.cos(2 * t),
        "theta0": 1.0 + 0.3 * math.sin(2 * t),
        "v0": 0.3 * math.cos(3 * t) - 0.1j * math.sin(2 * t),
        "w0": 0.6 * math.cos(2 * t),
        "a0": -0.9 * math.sin(3 * t) - 0.2j * math.cos(2 * t),
        "alpha0": -1.2 * math.sin(2 * t),
    }


def _clamp_at(t):
    return as_clamp(_path(t))


@pytest.fixture(scope="module")
def reference_solution():
    ref = Reference(PARAMS)
    n = PARAMS["lengths"].size

    def rhs(t, y):
        return np.concatenate((y[n:], ref.acceleration(y[:n], y[n:], _path(t), complex(*TIP_FORCE))))

    solution = solve_ivp(rhs, (0.0, 0.5), np.concatenate(START), method="DOP853", rtol=1e-12, atol=1e-13)
    assert solution.success
    return solution.y[:n, -1]


@pytest.mark.parametrize("name", sorted(INTEGRATORS))
def test_declared_order_is_the_measured_convergence_to_an_independent_reference(name, reference_solution):
    p = PARAMS
    model = RopeModel(
        p["lengths"][None], [p["ei"]], [p["rho_s"]], p["gravity"][None], p["kappa0"][None],
        p["tip_load"][None], [p["damping"]], [p["drag"]],
    )
    steps = np.array([25, 50, 100, 200])
    errors = []
    for count in steps:
        h = 0.5 / count
        state = RopeState(START[0][None], START[1][None])
        stepper = INTEGRATORS[name]()
        for k in range(count):
            t = k * h
            state = stepper.step(model, state, h, lambda dt, t=t: _clamp_at(t + dt), TIP_FORCE[None]).state
        errors.append(np.abs(state.curvatures[0] - reference_solution).max())
    slope = np.polyfit(np.log(0.5 / steps), np.log(errors), 1)[0]
    print(f"{name}: slope {slope:.3f}, errors {errors}")
    assert abs(slope - INTEGRATORS[name].order) < 0.2, (slope, errors)
    assert errors[-1] < (1e-2 if INTEGRATORS[name].order == 1 else 1e-4)


# ------------------------------------------------------------------- rest
def _rest_rods():
    loopy = ArcCurve([50.0, 80.0], -0.4, [0.03, 0.05, 0.04, -0.02, 0.0], [60.0, 50.0, 40.0, 30.0, 30.0])
    upright = ArcCurve([0.0, 0.0], 1.5, [0.002, -0.004, 0.003, 0.001, -0.002], [50.0, 40.0, 60.0, 50.0, 40.0])
    return [
        game_rope(5),
        rest_rod(loopy, 0.01, [0.0, -981.0]),
        rest_rod(upright, 0.02, [0.0, -981.0], tip_force=[0.0, -3.0]),
    ]


@pytest.mark.parametrize("name", sorted(INTEGRATORS))
def test_rest_is_exact_for_60_s_at_240_hz(name):
    """Batched: three rods (a game rope, a loop, an upright rod carrying a load) at once."""
    rods = _rest_rods()
    model, clamp, state = RopeModel.from_rods(rods), Clamp.of_rods(rods), RopeState.at_rest(rods)
    rest = state.curvatures
    stepper = INTEGRATORS[name]()
    deviation = []
    for _ in range(60 * 240):
        state = stepper.step(model, state, 1.0 / 240.0, clamp).state
        deviation.append(np.abs(state.curvatures - rest).max(axis=1) / np.abs(rest).max(axis=1))
    deviation = np.array(deviation)
    # Round-off only: the force at rest is a cancellation of terms near 1e7
    # (game units), so each step kicks the rope by a few ulps at random and the
    # lightly damped slow mode wanders (saturating, not growing). A systematic
    # drift of one ulp per step would reach 14400 ulps (~1e-12 relative) here.
    assert deviation.max() < 1e-13
    assert np.all(deviation[-240:].max(axis=0) < 1e-13)


# ----------------------------------------------------------------- energy
def test_midpoint_keeps_energy_within_a_tenth_of_a_percent_for_60_s():
    rods = [game_rope(10)]
    model, clamp = RopeModel.from_rods(rods), Clamp.of_rods(rods)
    rest = RopeState.at_rest(rods)
    arc = np.linspace(0.0, 1.0, 10)
    start = RopeState(rest.curvatures + 0.002 * np.sin(math.pi * arc), np.zeros((1, 10)))
    _, _, energies = run("midpoint", model, start, clamp, 1.0 / 240.0, 60 * 240)
    excess = energies[0] - energy(model, rest, clamp)
    drift = np.abs(energies - energies[0]).max(axis=0)
    # judged against the energy put in (the total depends on where y = 0 is)
    assert np.all(drift < 1e-3 * excess)
    assert np.all(drift < 1e-3 * np.abs(energies[0]))


def test_linearly_implicit_euler_never_gains_energy():
    rods = [game_rope(10), game_rope(10, turns=5.0, theta0=-0.3), game_rope(10, margin=1.01)]
    model, clamp = RopeModel.from_rods(rods), Clamp.of_rods(rods)
    rest = RopeState.at_rest(rods)
    rng = np.random.default_rng(0)
    start = RopeState(rest.curvatures + rng.normal(0.0, 0.004, rest.curvatures.shape), rng.normal(0.0, 0.01, (3, 10)))
    for h in (1.0 / 240.0, 1.0 / 30.0):
        _, _, energies = run("implicit-euler", model, start, clamp, h, int(10.0 / h))
        gains = np.diff(energies, axis=0)
        assert np.all(gains <= 1e-12 * np.abs(energies).max(axis=0)), gains.max(axis=0)
        assert np.all(energies[-1] < energies[0])


def test_integrators_by_name():
    assert isinstance(integrator("implicit-euler"), LinearlyImplicitEuler)
    assert isinstance(integrator("midpoint"), ImplicitMidpoint)
    assert {cls.order for cls in INTEGRATORS.values()} == {1, 2}
    with pytest.raises(SolverInputError, match="unknown integrator"):
        integrator("rk4")
    with pytest.raises(SolverInputError):
        ImplicitMidpoint(tolerance=0.0)
