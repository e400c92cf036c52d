"""Stroke preparation: validation, the local cubic smoother, tangents and curvatures."""

import math

import numpy as np
import pytest

from game.solver.fitting import stroke
from game.solver.errors import SolverInputError
from game.solver.fitting.stroke import prepare_stroke, resample_polyline, validate_points


@pytest.mark.parametrize(
    "points, words",
    [
        ([], "no points"),
        ([[1.0, 2.0, 3.0]], "pairs"),
        ([[0, 0], [1, float("nan")]], "not finite"),
        ([[0, 0], [float("inf"), 1]], "not finite"),
        ([[3, 4], [3, 4], [3, 4]], "two distinct"),
        ([[3, 4]], "two distinct"),
        ([["a", 1], [2, 3]], "pairs"),
        ("not points", "pairs"),
    ],
)
def test_bad_strokes_raise_one_line_naming_the_problem(points, words):
    with pytest.raises(SolverInputError) as error:
        validate_points(points)
    message = str(error.value)
    assert words in message and "\n" not in message


def test_repeated_samples_are_dropped_and_the_order_kept():
    raw = validate_points([[0, 0], [0, 0], [1, 0], [1, 0], [1, 0], [2, 1], [1, 0]])
    assert raw.tolist() == [[0, 0], [1, 0], [2, 1], [1, 0]]


def test_resampled_polyline_is_evenly_spaced_and_keeps_the_ends():
    points = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [10.0, 1.0]])
    even = resample_polyline(points, 12)
    gaps = np.hypot(*np.diff(even, axis=0).T)
    assert np.allclose(gaps, 11.0 / 11.0)
    assert np.allclose(even[[0, -1]], points[[0, -1]])


def test_local_cubic_reproduces_a_cubic_and_its_derivatives_exactly():
    s = np.linspace(0.0, 50.0, 101)
    xy = np.stack((0.1 * s**3 - s**2 + 3 * s + 1, -0.02 * s**3 + 0.5 * s), axis=-1)
    h = np.full(s.size, 2.0) + 0.5 * np.sin(s)  # uneven bandwidths: a cubic stays exact anyway
    position, d1, d2 = stroke._local_cubic(s, xy, h, s[1] - s[0])
    assert np.allclose(position, xy, rtol=1e-9, atol=1e-8)
    assert np.allclose(d1, np.stack((0.3 * s**2 - 2 * s + 3, -0.06 * s**2 + 0.5), -1), rtol=1e-8, atol=1e-7)
    assert np.allclose(d2, np.stack((0.6 * s - 2, -0.12 * s), -1), rtol=1e-7, atol=1e-6)


def _circle_stroke(radius, turn, count, rng, jitter=0.0):
    t = np.sort(rng.uniform(0.0, turn, count))
    t[0], t[-1] = 0.0, turn
    xy = np.stack((radius * np.cos(t), radius * np.sin(t)), axis=-1) + rng.normal(0.0, jitter, (count, 2))
    return np.round(xy + 500.0)


@pytest.mark.parametrize("radius, count, jitter, tolerance", [
    (100.0, 240, 0.0, 0.25),   # slow stroke, integer pixels
    (40.0, 90, 0.0, 0.25),
    (150.0, 120, 1.0, 0.35),   # 1 px hand jitter
    (120.0, 20, 0.0, 0.15),    # fast stroke: 20 points 30 px apart
])
def test_curvature_and_tangent_of_a_sketched_circle(radius, count, jitter, tolerance):
    rng = np.random.default_rng(5)
    prepared = prepare_stroke(_circle_stroke(radius, 1.5 * math.pi, count, rng, jitter))
    inner = (prepared.arclengths > 3 * prepared.bandwidth) & (
        prepared.arclengths < prepared.length - 3 * prepared.bandwidth)
    relative = prepared.curvatures[inner] * radius - 1.0
    assert np.sqrt(np.mean(relative**2)) < tolerance
    center = prepared.points - 500.0
    expected = np.unwrap(np.arctan2(center[:, 1], center[:, 0])) + math.pi / 2
    offset = prepared.angles - expected
    assert np.degrees(np.abs(offset[inner] - 2 * math.pi * np.round(offset[inner] / (2 * math.pi)))).max() < 10.0
    assert abs(prepared.length - 1.5 * math.pi * radius) < 0.03 * prepared.length


def test_samples_are_even_in_arclength_and_angles_unwrapped_through_loops():
    theta = np.linspace(0.0, 4 * math.pi, 800)
    radius = 30 + 12 * theta
    prepared = prepare_stroke(np.round(np.stack((radius * np.cos(theta), radius * np.sin(theta)), -1)))
    assert np.allclose(np.diff(prepared.arclengths), prepared.arclengths[1])
    turning = prepared.angles[-1] - prepared.angles[0]
    assert abs(turning - 4 * math.pi) < 0.6  # end tangents are one-sided fits; a wrap error would be 2 pi


def test_noise_estimate_tracks_white_jitter():
    rng = np.random.default_rng(2)
    x = np.linspace(0.0, 600.0, 200)
    base = np.stack((x, 80 * np.sin(x / 90)), axis=-1)
    for sigma in (0.5, 1.0, 2.0):
        estimate = stroke._noise_sigma(base + rng.normal(0.0, sigma, base.shape))
        assert 0.7 * sigma < estimate < 1.3 * sigma


def test_a_two_point_stroke_is_a_straight_segment():
    prepared = prepare_stroke([[0, 0], [30, 40]])
    assert prepared.length == pytest.approx(50.0)
    assert np.allclose(prepared.angles, math.atan2(40, 30))
    assert np.allclose(prepared.curvatures, 0.0, atol=1e-9)
