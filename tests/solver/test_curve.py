"""The arc curve value type: geometry against quadrature, JSON, validation."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.curve import ArcCurve, sample_curves
from game.solver.errors import SolverInputError

from .curve_strategies import arc_curves


def _integrated_points(curve: ArcCurve, arclengths: np.ndarray, steps: int = 20000) -> np.ndarray:
    """Positions by integrating the tangent with the trapezoid rule on a fine grid."""
    grid = np.linspace(0.0, curve.total_length, steps + 1)
    angles = curve.angles_at(grid)
    tangents = np.stack((np.cos(angles), np.sin(angles)), axis=-1)
    ds = np.diff(grid)[:, None]
    cumulative = np.concatenate(([[0.0, 0.0]], np.cumsum(0.5 * (tangents[1:] + tangents[:-1]) * ds, axis=0)))
    return curve.origin + np.stack(
        [np.interp(arclengths, grid, cumulative[:, k]) for k in range(2)], axis=-1
    )


def test_full_circle_closes_and_half_circle_is_a_diameter_away():
    radius = 3.0
    circle = ArcCurve([1.0, 2.0], 0.0, [1 / radius], [2 * math.pi * radius])
    assert np.allclose(circle.tip, [1.0, 2.0], atol=1e-14)
    half = ArcCurve([0.0, 0.0], 0.0, [1 / radius], [math.pi * radius])
    assert np.allclose(half.tip, [0.0, 2 * radius], atol=1e-14)


def test_straight_elements_are_exact():
    rod = ArcCurve([0.0, 0.0], math.pi / 6, [0.0, 0.0], [1.0, 2.0])
    assert np.allclose(rod.tip, 3.0 * np.array([math.cos(math.pi / 6), math.sin(math.pi / 6)]), atol=1e-15)


@given(
    st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=8),
    st.floats(-math.pi, math.pi),
)
@example([1e-12, -1e-12], 0.0)
@settings(max_examples=40, deadline=None)
def test_points_match_the_integrated_tangent(curvatures, theta0):
    lengths = np.linspace(1.0, 2.0, len(curvatures))
    curve = ArcCurve([0.5, -0.25], theta0, curvatures, lengths)
    s = np.linspace(0.0, curve.total_length, 37)
    assert np.allclose(curve.points_at(s), _integrated_points(curve, s), atol=1e-6)
    assert np.allclose(curve.sample(2), [curve.origin, curve.tip])


def test_sample_is_even_in_arclength_and_g1():
    curve = ArcCurve([0.0, 0.0], 0.3, [0.5, -1.0, 2.0], [1.0, 0.7, 1.3])
    points = curve.sample(2001)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.allclose(steps, curve.total_length / 2000, rtol=1e-5)
    gates = curve.gate_arclengths[1:-1]
    left = curve.angles_at(gates - 1e-12)
    right = curve.angles_at(gates + 1e-12)
    assert np.allclose(left, right, atol=1e-10)


def test_transform_maps_the_curve():
    curve = ArcCurve([1.0, 2.0], 0.3, [0.5, -1.0], [1.0, 0.7])
    moved = curve.transformed(offset=(3.0, -1.0), angle=0.7, scale=2.5)
    c, s = math.cos(0.7), math.sin(0.7)
    rotation = np.array([[c, -s], [s, c]])
    expected = 2.5 * curve.sample(50) @ rotation.T + [3.0, -1.0]
    assert np.allclose(moved.sample(50), expected, atol=1e-12)


def test_json_round_trip_is_exact():
    curve = ArcCurve([0.1, 0.2], 1 / 3, [math.pi, -1e-300, 0.0], [0.1, 1e3, 7.0])
    assert ArcCurve.from_json(curve.to_json()) == curve


@pytest.mark.parametrize(
    "data, words",
    [
        ({"origin": [0, 0], "theta0": 0, "curvatures": [1]}, "missing"),
        ({"origin": [0, 0], "theta0": 0, "curvatures": [1], "lengths": [0]}, "> 0"),
        ({"origin": [0, 0], "theta0": 0, "curvatures": [], "lengths": []}, "at least one"),
        ({"origin": [0, float("nan")], "theta0": 0, "curvatures": [1], "lengths": [1]}, "finite"),
        ({"origin": [0, 0], "theta0": 0, "curvatures": [1, 2], "lengths": [1]}, "differ"),
        ({"origin": [0, 0], "theta0": "x", "curvatures": [1], "lengths": [1]}, "number"),
    ],
)
def test_bad_curves_name_the_problem(data, words):
    with pytest.raises(SolverInputError, match=words):
        ArcCurve.from_dict(data)


@settings(max_examples=60, deadline=None)
@given(arc_curves(), st.integers(2, 40))
@example([ArcCurve((0.0, 0.0), 0.0, [0.0], [10.0]), ArcCurve((1.0, 2.0), 1.0, [0.1, -0.1, 0.0], [5.0, 6.0, 7.0])], 2)
def test_sampling_many_curves_at_once_is_sampling_each(curves, k):
    batch = sample_curves(curves, k)
    assert batch.shape == (len(curves), k, 2)
    for points, curve in zip(batch, curves):
        assert np.array_equal(points, curve.sample(k))


def test_sampling_no_curve_or_one_point_is_refused_or_empty():
    assert sample_curves([], 5).shape == (0, 5, 2)
    with pytest.raises(SolverInputError):
        sample_curves([ArcCurve((0.0, 0.0), 0.0, [0.0], [1.0])], 1)
