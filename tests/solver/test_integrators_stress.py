"""Stress: a clamp shaken at 5 Hz with amplitude L/5 for 10 s, then held still.

The stable integrator (linearly implicit Euler) must survive every sampled
point of N in 1..50, EI in 1.01..1e4 times the threshold, h in 1/1000..1/30 s:
no NaN, no blow-up, and no energy gain once the clamp stops (while it shakes
the clamp works on the rope, so energy is free to change). One batch per
(N, h) holds the three stiffnesses, so the grid costs one rope's steps per cell.
The implicit midpoint's survival is reported in the README (measured by
``python -m game.bench dynamics --stress``), not asserted here.
"""

import math
import os

import numpy as np
import pytest

from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, RopeState, energy
from game.solver.dynamics import small_linalg
from game.solver.dynamics.engine import stable_stiffness
from game.solver.dynamics.integrators import LinearlyImplicitEuler
from game.solver.statics import rest_rod

LENGTH = 300.0
FACTORS = (1.01, 10.0, 1e4)


def upright_rods(n):
    """A rope standing up in an S (its threshold is positive), at three stiffnesses."""
    arc = (np.arange(n) + 0.5) / n
    curve = ArcCurve([0.0, 0.0], 1.2, 2.5 / LENGTH * np.sin(2.0 * math.pi * arc), np.full(n, LENGTH / n))
    base = rest_rod(curve, 0.01, [0.0, -981.0])
    assert base.ei_min_exact > 0.0
    return [rest_rod(curve, 0.01, [0.0, -981.0], ei=f * base.ei_min_exact) for f in FACTORS]


def shaken(t, count, still_after):
    """Horizontal shake r0 = (L/5) sin(2 pi 5 t), exactly still after ``still_after`` s."""
    if t >= still_after:
        return Clamp.fixed(np.zeros((count, 2)), np.full(count, 0.0))
    w = 2.0 * math.pi * 5.0
    a = LENGTH / 5.0
    x, v, acc = a * math.sin(w * t), a * w * math.cos(w * t), -a * w * w * math.sin(w * t)
    return Clamp(
        np.tile([x, 0.0], (count, 1)), np.zeros(count), np.tile([v, 0.0], (count, 1)), np.zeros(count),
        np.tile([acc, 0.0], (count, 1)), np.zeros(count),
    )


def shake_run(n, h, shake_seconds=10.0, still_seconds=2.0):
    rods = upright_rods(n)
    for rod in rods:  # the clamps of the test sit at the world origin, angle 1.2
        assert rod.curve.theta0 == 1.2
    model = RopeModel.from_rods(rods)
    state = RopeState.at_rest(rods)
    stepper = LinearlyImplicitEuler()
    total = int(round((shake_seconds + still_seconds) / h))
    shake_steps = int(round(shake_seconds / h))
    energies, largest = [], 0.0
    for k in range(total):
        t = k * h
        clamp = lambda dt, t=t: _angled(shaken(t + dt, 3, shake_seconds))
        state = stepper.step(model, state, h, clamp).state
        assert np.all(np.isfinite(state.curvatures)) and np.all(np.isfinite(state.rates)), (n, h, t)
        largest = max(largest, float(np.max(np.abs(state.curvatures * model.lengths))))
        if k + 1 >= shake_steps:
            energies.append(energy(model, state, _angled(shaken(shake_seconds, 3, shake_seconds))))
    return np.array(energies), largest


def _angled(clamp):
    return Clamp.unchecked(
        clamp.position, clamp.angle + 1.2, clamp.velocity, clamp.angular_velocity, clamp.acceleration,
        clamp.angular_acceleration,
    )


# (N, h): every N at the largest step, where the integrator is most stressed;
# the small steps (10 000 steps of a 10 s shake) take a minute and run with
# SPRINGLINE_LONG_TESTS=1 (they passed when last run: see the README section).
LONG = os.environ.get("SPRINGLINE_LONG_TESTS") == "1"
GRID = [(1, 1 / 30), (5, 1 / 30), (20, 1 / 30), (50, 1 / 30)]
LONG_GRID = [(50, 1 / 240), (10, 1 / 1000)]


@pytest.mark.parametrize(
    "n, h",
    GRID + [pytest.param(*cell, marks=pytest.mark.skipif(not LONG, reason="SPRINGLINE_LONG_TESTS=1")) for cell in LONG_GRID],
)
def test_stable_integrator_survives_a_shaken_clamp(n, h):
    energies, largest = shake_run(n, h, still_seconds=1.0)
    # Bounded. A soft rope whipped at 60 g coils up (its mass matrix shrinks as
    # an element curls, so coiling is cheap): the N = 1 rope reaches ~50 rad in
    # its one element, and as much with fine steps; a blow-up runs to 1e10.
    assert largest < 200.0
    gains = np.diff(energies, axis=0)
    assert np.all(gains <= 1e-12 * np.abs(energies).max(axis=0)), gains.max(axis=0)
    assert np.all(energies[-1] <= energies[0])


@pytest.mark.parametrize("public", [False, True])
def test_batched_cholesky_flags_each_matrix_and_solve_each_system(public):
    """Both paths of small_linalg (LAPACK's gufuncs, numpy.linalg) agree with numpy.linalg, matrix by matrix."""
    rng = np.random.default_rng(3)
    base = rng.normal(size=(400, 5, 5))
    matrices = base @ np.swapaxes(base, 1, 2) + rng.normal(0.0, 2.0, (400, 1, 1)) * np.eye(5)
    want = np.linalg.eigvalsh(matrices)[:, 0] > 0
    assert 0.2 < want.mean() < 0.8
    with np.errstate(invalid="ignore"):
        factors = small_linalg.cholesky(matrices, public=public)
    assert np.array_equal(~np.isnan(factors[:, -1, -1]), want)
    assert np.array_equal(np.isnan(factors).all(axis=(1, 2)), ~want)
    assert np.array_equal(factors[want], np.linalg.cholesky(matrices[want]))
    rhs = rng.normal(size=(400, 5))
    singular = matrices.copy()
    singular[7] = 0.0
    with np.errstate(invalid="ignore"):
        solutions = small_linalg.solve(singular, rhs, public=public)
    assert np.isnan(solutions[7]).all()
    keep = np.arange(400) != 7
    assert np.array_equal(solutions[keep], np.linalg.solve(matrices[keep], rhs[keep][..., None])[..., 0])
    columns = rng.normal(size=(400, 5, 2))
    with np.errstate(invalid="ignore"):
        both = small_linalg.solve_columns(singular, columns, public=public)
    assert np.isnan(both[7]).all()
    assert np.array_equal(both[keep], np.linalg.solve(matrices[keep], columns[keep]))


def test_stable_stiffness_clips_only_the_falling_modes():
    rng = np.random.default_rng(4)
    base = rng.normal(size=(50, 4, 4))
    stiffness = base @ np.swapaxes(base, 1, 2) + rng.normal(0.0, 2.0, (50, 1, 1)) * np.eye(4)
    half = rng.normal(size=(50, 4, 4))
    mass = half @ np.swapaxes(half, 1, 2) + np.eye(4)
    with np.errstate(invalid="ignore"):  # stable_stiffness's contract (small_linalg)
        fixed = stable_stiffness(stiffness, mass)
    good = np.linalg.eigvalsh(stiffness)[:, 0] > 0
    assert np.array_equal(fixed[good], stiffness[good])
    for k in np.flatnonzero(~good):
        values = np.linalg.eigvals(np.linalg.solve(mass[k], stiffness[k])).real
        clipped = np.sort(np.linalg.eigvals(np.linalg.solve(mass[k], fixed[k])).real)
        assert np.allclose(clipped, np.sort(np.maximum(values, 0.0)), atol=1e-9 * np.abs(values).max())
