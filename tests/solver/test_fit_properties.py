"""Properties of ``fit_arcs`` on any stroke: exactly N, finite, positive, anchored; invariance; bad input."""

import json
import math
import pathlib

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from game.solver import fit_arcs
from game.solver.errors import SolverInputError
from game.solver.fitting.fit import MAX_ARCS, max_arcs, suggest_min_arcs

STROKES = pathlib.Path(__file__).resolve().parents[1] / "data" / "strokes"


def _points(name):
    return np.array(json.loads((STROKES / f"{name}.json").read_text())["points"], dtype=float)


def _check_curve(curve, points, n_arcs):
    assert curve.n_arcs == n_arcs
    assert curve.curvatures.shape == curve.lengths.shape == (n_arcs,)
    assert np.all(np.isfinite(curve.curvatures)) and np.all(np.isfinite(curve.lengths))
    assert math.isfinite(curve.theta0)
    assert np.all(curve.lengths > 0.0)
    assert np.array_equal(curve.origin, np.asarray(points[0], dtype=float))
    assert np.all(np.isfinite(curve.sample(50)))


steps = st.lists(st.tuples(st.integers(-25, 25), st.integers(-25, 25)), min_size=1, max_size=60)


@given(steps, st.integers(1, 30), st.integers(-2000, 2000), st.integers(-2000, 2000))
@example([(1, 0)], 1, 0, 0)                       # the shortest stroke: one pixel, one arc
@example([(10, 0), (-10, 0)], 2, 0, 0)            # back along itself: a cusp
@example([(0, 0), (0, 0), (3, 4)], 2, 5, 5)       # repeated samples only at the start
@example([(5, 0)] * 40, 30, 100, 100)             # a straight line with many arcs
@example([(7, 1), (-1, 7), (-7, -1), (1, -7)] * 6, 30, 0, 0)  # going round the same square
@example([(25, 25), (-25, -25)] * 3, 7, 0, 0)     # zigzag on one diagonal
@example([(3000, 0), (0, 40)], 12, 0, 0)          # two points far apart: once asked for a 6000-sample window
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_any_stroke_gives_exactly_n_finite_positive_arcs_from_its_start(moves, n_arcs, x0, y0):
    points = np.concatenate(([[x0, y0]], np.array(moves, dtype=float))).cumsum(axis=0)
    assume(np.any(points != points[0]))
    n_arcs = min(n_arcs, max_arcs(points))
    _check_curve(fit_arcs(points, n_arcs), points, n_arcs)


@pytest.mark.parametrize("name", ["s_curve", "loop", "hershey_S", "spiral_fast", "hook"])
@pytest.mark.parametrize("n_arcs", [5, 12])
def test_rigid_motions_move_the_fit_with_the_stroke(name, n_arcs):
    points = _points(name)
    length = float(np.sum(np.hypot(*np.diff(points, axis=0).T)))
    base = fit_arcs(points, n_arcs)
    # rigid motions change only the rounding, but the refinement stops where a step gains less
    # than 3e-6 of the length (and the nearest stroke segment of a curve point is discrete):
    # two fits of the same stroke may stop 1e-5 L apart, far below the 0.1 px of exact recovery
    for angle, offset, scale, tolerance in [
        (0.0, (37.5, -12.25), 1.0, 1e-4),
        (0.7, (0.0, 0.0), 1.0, 1e-4),
        (2.5, (100.0, 50.0), 1.0, 1e-4),
        # the smoother's noise floor is in pixels, so scaling is invariant only nearly
        (0.0, (0.0, 0.0), 2.0, 0.02),
        (1.1, (5.0, 5.0), 0.5, 0.02),
    ]:
        c, s = math.cos(angle), math.sin(angle)
        moved = scale * points @ np.array([[c, s], [-s, c]]) + offset
        fit = fit_arcs(moved, n_arcs)
        expected = base.transformed(offset=offset, angle=angle, scale=scale)
        t = np.linspace(0.0, 1.0, 400)
        gap = np.hypot(*(fit.points_at(t * fit.total_length) - expected.points_at(t * expected.total_length)).T)
        assert gap.max() <= tolerance * scale * length, (angle, offset, scale)


@pytest.mark.parametrize(
    "points, n_arcs, words",
    [
        ([], 3, "no points"),
        ([[0, 0], [1, float("nan")]], 3, "not finite"),
        ([[0, 0], [float("-inf"), 1]], 3, "not finite"),
        ([[4, 4], [4, 4]], 1, "two distinct"),
        ([[0, 0], [100, 0]], 0, "at least 1"),
        ([[0, 0], [100, 0]], -2, "at least 1"),
        ([[0, 0], [100, 0]], 51, "more than this stroke can carry"),
        ([[0, 0], [100, 0]], 2.5, "whole number"),
        ([[0, 0], [100, 0]], True, "whole number"),
        ([[0, 0, 0], [1, 1, 1]], 2, "pairs"),
    ],
)
def test_bad_input_raises_one_line_naming_the_problem(points, n_arcs, words):
    with pytest.raises(SolverInputError) as error:
        fit_arcs(points, n_arcs)
    assert words in str(error.value) and "\n" not in str(error.value)


def test_capacity_is_one_arc_per_two_pixels_up_to_the_cap():
    assert max_arcs([[0, 0], [100, 0]]) == 50
    assert max_arcs([[0, 0], [1, 0]]) == 1
    assert max_arcs([[0, 0], [10_000, 0]]) == MAX_ARCS
    fit_arcs([[0, 0], [100, 0]], 50)


@pytest.mark.parametrize("name, low, high", [
    ("near_straight", 1, 2),
    ("arc", 1, 4),
    ("s_curve", 2, 4),
    ("hershey_S", 2, 6),
    ("spiral", 6, 12),
    ("double_loop", 6, 14),
])
def test_suggested_minimum_follows_inflections_and_turning(name, low, high):
    assert low <= suggest_min_arcs(_points(name)) <= high


def test_suggestion_is_capped_by_what_the_stroke_can_carry():
    zigzag = np.cumsum([[0, 0]] + [[1, (-1) ** k * 1] for k in range(8)], axis=0)
    assert 1 <= suggest_min_arcs(zigzag) <= max_arcs(zigzag)
