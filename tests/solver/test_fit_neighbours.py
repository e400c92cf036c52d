"""Fits passed between N: split and merge of arcs, the series' monotone objective, exact recovery."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.bench.stroke_corpus import synthetic_strokes
from game.solver.curve import ArcCurve
from game.solver.fitting.fit import fit_series
from game.solver.fitting.neighbours import merge_alike, moved_gate, split_longest
from game.solver.fitting.refine import StrokeTargets, arc_misfits


def _curve(kappa, lengths):
    return ArcCurve([3.0, -2.0], 0.4, kappa, lengths)


arcs = st.lists(st.tuples(st.floats(-0.05, 0.05), st.floats(1.0, 200.0)), min_size=1, max_size=12)


@given(arcs, st.integers(0, 10))
@example([(0.01, 50.0)], 5)
@settings(max_examples=60, deadline=None)
def test_splitting_the_longest_arcs_keeps_the_curve(pieces, more):
    kappa, lengths = map(list, zip(*pieces, strict=True))
    curve = _curve(kappa, lengths)
    split = split_longest(curve, curve.n_arcs + more)
    assert split.n_arcs == curve.n_arcs + more
    s = np.linspace(0.0, curve.total_length, 101)
    assert np.allclose(split.points_at(s), curve.points_at(s), atol=1e-9 * curve.total_length)


@given(arcs, st.integers(1, 12))
@example([(0.01, 50.0), (0.02, 50.0), (-0.01, 30.0)], 2)
@settings(max_examples=60, deadline=None)
def test_merging_keeps_length_turning_and_merges_the_most_alike_first(pieces, wanted):
    kappa, lengths = map(list, zip(*pieces, strict=True))
    curve = _curve(kappa, lengths)
    wanted = min(wanted, curve.n_arcs)
    merged = merge_alike(curve, wanted)
    assert merged.n_arcs == wanted
    assert merged.total_length == pytest.approx(curve.total_length, rel=1e-12)
    turning = float(np.dot(curve.curvatures, curve.lengths))
    assert float(np.dot(merged.curvatures, merged.lengths)) == pytest.approx(turning, abs=1e-9)


def test_two_equal_neighbours_merge_into_one_arc_of_the_same_circle():
    curve = _curve([0.01, 0.03, 0.03, -0.02], [40.0, 60.0, 20.0, 50.0])
    merged = merge_alike(curve, 3)
    assert merged.curvatures.tolist() == pytest.approx([0.01, 0.03, -0.02])
    assert merged.lengths.tolist() == pytest.approx([40.0, 80.0, 50.0])


@given(arcs.filter(lambda pieces: len(pieces) >= 2), st.integers(0, 2 ** 32 - 1))
@example([(0.01, 50.0), (0.03, 60.0), (0.03, 20.0), (-0.02, 50.0)], 0)
@settings(max_examples=60, deadline=None)
def test_a_gate_move_keeps_the_count_the_length_and_the_turning(pieces, seed):
    kappa, lengths = map(list, zip(*pieces, strict=True))
    curve = _curve(kappa, lengths)
    misfits = np.random.default_rng(seed).random(curve.n_arcs)
    moved = moved_gate(curve, misfits)
    assert moved.n_arcs == curve.n_arcs
    assert moved.total_length == pytest.approx(curve.total_length, rel=1e-12)
    turning = float(np.dot(curve.curvatures, curve.lengths))
    assert float(np.dot(moved.curvatures, moved.lengths)) == pytest.approx(turning, abs=1e-9)


def test_a_gate_move_merges_the_alike_pair_and_splits_the_worst_other_arc():
    curve = _curve([0.01, 0.03, 0.03, -0.02], [40.0, 60.0, 20.0, 50.0])
    # the merged pair (1, 2) has the largest misfit; the worst other arc is 0
    moved = moved_gate(curve, np.array([0.5, 9.0, 9.0, 0.1]))
    assert moved.curvatures.tolist() == pytest.approx([0.01, 0.01, 0.03, -0.02])
    assert moved.lengths.tolist() == pytest.approx([20.0, 20.0, 80.0, 50.0])
    # the next most alike pair is (0, 1) when asked for rank 1
    second = moved_gate(curve, np.array([0.5, 9.0, 1.0, 0.1]), rank=1)
    assert second.lengths.tolist() == pytest.approx([100.0, 10.0, 10.0, 50.0])


def test_the_misfit_of_a_wrong_last_arc_lies_on_that_arc():
    true = _curve([0.01, -0.015, 0.02], [120.0, 100.0, 110.0])
    stroke = StrokeTargets(true.sample(160), true.sample(320))
    assert arc_misfits(true, stroke).max() < 1e-12
    wrong = _curve([0.01, -0.015, 0.024], [120.0, 100.0, 110.0])
    misfits = arc_misfits(wrong, stroke)
    assert int(np.argmax(misfits)) == 2
    assert misfits[:2].max() < 1e-9 < misfits[2]


@pytest.mark.parametrize("index", [0, 5, 9, 12])
def test_the_series_objective_never_rises_with_n(index):
    stroke = synthetic_strokes(0, jitter=1.0)[index]
    fits = fit_series(stroke.points, (3, 5, 8, 12))
    costs = [fits[n].cost for n in sorted(fits) if not fits[n].added_loop]
    # each N is refined from the one below with its longest arc split: the same curve, so no
    # rise beyond the difference of fresh and slid foot points
    assert all(b <= a * (1 + 1e-3) + 1e-9 for a, b in itertools.pairwise(costs))


def _random_exact_curve(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 11))
    lengths = rng.uniform(60.0, 160.0, n)
    kappa = rng.uniform(-0.02, 0.02, n)
    # neighbours with nearly equal curvatures (0.0015 to 0.003 1/px apart), as in issue 18
    for k in np.flatnonzero(rng.random(n - 1) < 0.3):
        kappa[k + 1] = kappa[k] + rng.choice([-1.0, 1.0]) * rng.uniform(0.0015, 0.003)
    kappa = np.clip(kappa, -1.5 * math.pi / lengths, 1.5 * math.pi / lengths)
    return ArcCurve(rng.uniform(0.0, 400.0, 2), rng.uniform(-3.0, 3.0), kappa, lengths)


def test_fifty_random_exact_arc_curves_are_recovered_to_a_tenth_of_a_pixel():
    gaps = []
    for seed in range(50):
        true = _random_exact_curve(seed)
        n = true.n_arcs
        fit = fit_series(true.sample(1200), range(max(1, n - 2), n + 3))[n].curve
        s = np.linspace(0.0, 1.0, 2000)
        gaps.append(np.hypot(*(fit.points_at(s * fit.total_length) - true.points_at(s * true.total_length)).T).max())
    assert max(gaps) < 0.1, sorted(gaps)[-8:]
