"""Sampling curves given as arrays (game.solver.curve.sample_curve_arrays): each curve's own sample
to 1e-12 px, loops and curves of different N included, and a non-finite curve costs only its own row."""

import math
import warnings

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.curve import ArcCurve, padded_rows, sample_curve_arrays
from game.solver.errors import SolverInputError

from .curve_strategies import arc_curves

#: px: a few ulps of the largest coordinate these curves reach (about 1600 px)
TOLERANCE = 1e-12


def _arrays(curves):
    """The four arrays of ``curves``, padded with zero-length elements to the longest."""
    origin = np.array([curve.origin for curve in curves])
    theta0 = np.array([curve.theta0 for curve in curves])
    return (origin, theta0, padded_rows([curve.curvatures for curve in curves]),
            padded_rows([curve.lengths for curve in curves]))


LOOP = ArcCurve((100.0, 200.0), -1.0, [0.0, 2.0 * math.pi / 90.0, 0.0], [40.0, 90.0, 40.0])  # one whole turn


@settings(max_examples=80, deadline=None)
@given(arc_curves(6), st.integers(2, 120))
@example([LOOP], 96)
@example([ArcCurve((0.0, 0.0), 0.0, [0.0], [10.0]), LOOP, ArcCurve((1.0, 2.0), 1.0, [0.1, -0.1], [5.0, 6.0])], 2)
def test_sampling_arrays_is_sampling_each_curve(curves, k):
    batch = sample_curve_arrays(*_arrays(curves), k)
    assert batch.shape == (len(curves), k, 2)
    for points, curve in zip(batch, curves):
        assert np.abs(points - curve.sample(k)).max() <= TOLERANCE


def test_a_loop_is_sampled_round_its_whole_turn():
    points = sample_curve_arrays(*_arrays([LOOP]), 96)[0]
    assert np.abs(points - LOOP.sample(96)).max() <= TOLERANCE
    steps = np.diff(points, axis=0)
    turning = np.angle(steps[1:, 0] + 1j * steps[1:, 1]) - np.angle(steps[:-1, 0] + 1j * steps[:-1, 1])
    assert math.isclose(float(np.sum((turning + np.pi) % (2 * np.pi) - np.pi)), 2 * math.pi, rel_tol=1e-6)


def test_a_non_finite_curve_gets_non_finite_points_without_an_error_or_a_warning():
    good = ArcCurve((10.0, -5.0), 0.5, [0.01, -0.02, 0.03], [30.0, 30.0, 30.0])
    origin, theta0, curvatures, lengths = _arrays([good, good, good, good])
    curvatures[1, 1] = np.nan
    lengths[2, 0] = np.inf
    origin[3, 0] = -np.inf
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        batch = sample_curve_arrays(origin, theta0, curvatures, lengths, 50)
    assert np.abs(batch[0] - good.sample(50)).max() <= TOLERANCE
    for row in batch[1:]:
        assert not np.all(np.isfinite(row))


def test_sampling_no_curve_is_empty_and_one_point_is_refused():
    assert sample_curve_arrays(np.zeros((0, 2)), np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3)), 7).shape == (0, 7, 2)
    with pytest.raises(SolverInputError):
        sample_curve_arrays(*_arrays([LOOP]), 1)


def test_padded_rows_stack_equal_rows_and_pad_shorter_ones_with_zeros():
    assert np.array_equal(padded_rows([np.array([1.0, 2.0]), np.array([3.0, 4.0])]), [[1.0, 2.0], [3.0, 4.0]])
    assert np.array_equal(padded_rows([np.array([1.0]), np.array([2.0, 3.0, 4.0])]), [[1.0, 0.0, 0.0], [2.0, 3.0, 4.0]])
    assert padded_rows([]).shape == (0, 0)
