"""Kinematics at quadrature nodes: closed forms against the curve, finite
differences and adaptive quadrature; the node table against a fine reference."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from game.solver.curve import ArcCurve
from .node_kinematics import node_frame, nodes_needed, swept_centripetal
from game.solver.special import psi, sinc

LOOPY = (np.array([0.4, -2.0, 0.0, 9.0, 1e-9]), np.array([1.0, 0.5, 2.0, 1.2, 0.8]))  # 9*1.2 > 2 pi


def _frame(curvatures, lengths, nodes=None, theta0=0.3, origin=(1.0, 2.0)):
    return node_frame(np.array([origin]), [theta0], np.array([curvatures]), np.array([lengths]), nodes=nodes)


def _as_complex(points):
    return points[:, 0] + 1j * points[:, 1]


curvature_lists = st.lists(st.floats(-6.0, 6.0), min_size=1, max_size=7)


@given(curvature_lists, st.floats(-math.pi, math.pi))
@example([0.0], 0.0)
@example([9.0, -9.0, 1e-12], 1.0)
@settings(max_examples=30, deadline=None)
def test_node_positions_are_the_curve(curvatures, theta0):
    lengths = np.linspace(0.5, 1.5, len(curvatures))
    frame = _frame(curvatures, lengths, theta0=theta0)
    curve = ArcCurve([1.0, 2.0], theta0, curvatures, lengths)
    expected = _as_complex(curve.points_at(frame.s.ravel()))
    assert np.allclose(frame.position.ravel(), expected, rtol=0, atol=1e-13)
    assert np.allclose(frame.tip, _as_complex(curve.tip[None]), atol=1e-13)
    assert np.allclose(np.exp(1j * frame.theta.ravel()), np.exp(1j * curve.angles_at(frame.s.ravel())))


@pytest.mark.parametrize("case", ["loopy", "straight", "random"])
def test_jacobian_matches_central_differences(case):
    if case == "loopy":
        curvatures, lengths = LOOPY
    elif case == "straight":
        curvatures, lengths = np.zeros(4), np.array([1.0, 2.0, 0.5, 1.0])
    else:
        rng = np.random.default_rng(7)
        curvatures, lengths = rng.normal(0, 2, 12), rng.uniform(0.2, 1.5, 12)
    frame = _frame(curvatures, lengths)
    s = frame.s.ravel()
    step = 1e-6
    for j in range(len(curvatures)):
        plus, minus = np.array(curvatures, float), np.array(curvatures, float)
        plus[j] += step
        minus[j] -= step
        cp, cm = ArcCurve([1.0, 2.0], 0.3, plus, lengths), ArcCurve([1.0, 2.0], 0.3, minus, lengths)
        fd = (_as_complex(cp.points_at(s)) - _as_complex(cm.points_at(s))) / (2 * step)
        scale = max(1.0, np.abs(fd).max())
        assert np.abs(frame.jacobian[0].reshape(-1, len(curvatures))[:, j] - fd).max() < 1e-6 * scale
        fd_tip = (_as_complex(cp.tip[None]) - _as_complex(cm.tip[None]))[0] / (2 * step)
        assert abs(frame.tip_jacobian[0, j] - fd_tip) < 1e-6 * scale


def test_weights_integrate_polynomials_exactly():
    frame = _frame(*LOOPY)
    total = LOOPY[1].sum()
    assert np.isclose(frame.weight.sum(), total, rtol=1e-15)
    assert np.isclose((frame.weight * frame.s**3).sum(), total**4 / 4, rtol=1e-14)


def test_centripetal_term_matches_adaptive_quadrature():
    curvatures, lengths = LOOPY
    curve = ArcCurve([1.0, 2.0], 0.3, curvatures, lengths)
    rates = np.array([0.3, -1.0, 2.0, 0.5, -0.7])
    clamp_rate = 0.9
    frame = _frame(curvatures, lengths)
    swept = swept_centripetal(frame, [clamp_rate], rates[None])[0].ravel()
    starts = curve.gate_arclengths[:-1]

    def integrand(u, part):
        rate = clamp_rate + np.clip(u - starts, 0.0, lengths) @ rates
        value = rate**2 * np.exp(1j * curve.angles_at([u])[0])
        return value.real if part == 0 else value.imag

    for s_value, got in list(zip(frame.s.ravel(), swept))[::7]:
        breaks = [b for b in curve.gate_arclengths[1:-1] if b < s_value]
        want = [quad(integrand, 0, s_value, args=(p,), points=breaks or None, limit=200, epsabs=1e-13)[0] for p in (0, 1)]
        assert abs(got - complex(*want)) < 1e-11


def _integrals(frame, magnitude=False):
    """Mass matrix, gravity Hessian and gradient of one rope (per unit rhoS).

    With ``magnitude`` the integrands are replaced by their absolute values:
    the scale against which round-off in a cancelling integral is judged.
    """
    n = frame.lengths.shape[1]
    jac = frame.jacobian[0].reshape(-1, n)
    w = frame.weight[0].ravel()
    lever = frame.lever[0].reshape(-1, n)
    arm = frame.total_length[0] - frame.s[0].ravel()
    g = 0.3 - 1.0j
    along = np.real(np.conj(g) * frame.tangent[0].ravel())
    across = np.real(np.conj(g) * 1j * frame.tangent[0].ravel())
    if magnitude:
        jac, along, across = np.abs(jac), np.abs(g), np.abs(g)
    mass = np.real(np.einsum("n,ni,nj->ij", w, jac, jac.conj()))
    hessian = np.einsum("n,ni,nj->ij", w * arm * along, lever, lever)
    gradient = np.einsum("n,ni->i", w * arm * across, lever)
    return mass, hessian, gradient


@pytest.mark.parametrize("half_turn", [0.3, 0.9, 1.9, 3.1, 4.7, 6.3, 9.4, 12.5, 15.9, 19.9, 30.0])
def test_node_table_reaches_the_round_off_floor(half_turn):
    rng = np.random.default_rng(int(half_turn * 10))
    for _ in range(4):
        n = int(rng.integers(1, 8))
        lengths = rng.uniform(0.2, 3.0, n)
        curvatures = rng.uniform(-1, 1, n) * 2 * half_turn / lengths
        curvatures[0] = 2 * half_turn / lengths[0]
        chosen = _integrals(_frame(curvatures, lengths))
        reference = _integrals(_frame(curvatures, lengths, nodes=90))
        scales = _integrals(_frame(curvatures, lengths, nodes=90), magnitude=True)
        for got, want, scale in zip(chosen, reference, scales):
            assert np.abs(got - want).max() <= 1e-13 * scale.max()


def test_node_count_grows_with_turning():
    assert nodes_needed(np.zeros(3), np.ones(3)) == 7
    assert nodes_needed(np.array([2 * math.pi]), np.ones(1)) < nodes_needed(np.array([4 * math.pi]), np.ones(1))


def test_batched_frame_equals_single_frames():
    rng = np.random.default_rng(3)
    curvatures, lengths = rng.normal(0, 1, (4, 6)), rng.uniform(0.5, 1.0, (4, 6))
    origins, angles = rng.normal(size=(4, 2)), rng.normal(size=4)
    batch = node_frame(origins, angles, curvatures, lengths, nodes=9)
    for b in range(4):
        single = node_frame(origins[b : b + 1], angles[b : b + 1], curvatures[b : b + 1], lengths[b : b + 1], nodes=9)
        assert np.array_equal(batch.jacobian[b], single.jacobian[0])
        assert np.array_equal(batch.position[b], single.position[0])


@settings(max_examples=60, deadline=None)
@given(st.floats(-6.0, 6.0), st.floats(-6.0, 6.0))
@example(0.0, 0.0)
@example(0.999, 0.0)
@example(0.0, -1.0)
def test_psi_matches_quadrature_on_both_sides_of_the_series_radius(re, im):
    z = complex(re, im)
    # 40-point Gauss-Legendre is exact to round-off for exp of |z| <= 9 on [0, 1]
    nodes, weights = np.polynomial.legendre.leggauss(40)
    x, w = 0.5 * (nodes + 1.0), 0.5 * weights
    scale = max(1.0, abs(np.exp(z)))
    for k in range(3):
        reference = np.sum(w * x**k * np.exp(z * x))
        assert abs(psi(np.array([z]), k)[0] - reference) <= 1e-13 * scale


@given(st.lists(st.floats(-50.0, 50.0, allow_nan=False), min_size=1, max_size=12))
@example([0.0, -0.0, 1e-300, 2 * math.pi, -math.pi])
def test_sinc_is_numpys_sinc_of_x_over_pi_to_the_bit(values):
    x = np.array(values)
    assert np.array_equal(sinc(x), np.sinc(x / np.pi))
    # the form the chord formulas use, a half turn: the same as numpy's sinc(turn / 2 pi)
    assert np.array_equal(sinc(0.5 * x), np.sinc(x / (2.0 * np.pi)))
