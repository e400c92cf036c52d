"""The fit on the test strokes: against the paper, monotone in N, no added loops, jitter.

The error is the issue's measure: the discrete Frechet distance (px) between
the fitted curve sampled at 300 points and the stroke polyline resampled at
300 points, both evenly in arclength. The benchmark (``python -m game.bench
fit``) prints the same comparison with timings; these tests hold the
properties.
"""

import functools
import json
import pathlib

import numpy as np
import pytest

from game.bench.frechet import discrete_frechet
from game.bench.paper_fit import paper_fit
from game.bench.stroke_corpus import synthetic_strokes
from game.solver.fitting.fit import count_self_crossings, fit_arcs
from game.solver.fitting.stroke import resample_polyline

STROKES = sorted((pathlib.Path(__file__).resolve().parents[1] / "data" / "strokes").glob("*.json"))
ARC_COUNTS = (4, 8, 12, 16, 20)


def _load(path):
    document = json.loads(path.read_text())
    return document["name"], np.array(document["points"], dtype=float)


def _error(curve, reference, samples=300):
    reference = resample_polyline(np.asarray(reference, dtype=float), samples)
    return discrete_frechet(curve.sample(samples), reference)


@functools.cache
def _errors():
    ours, paper = np.empty((len(STROKES), len(ARC_COUNTS))), np.empty((len(STROKES), len(ARC_COUNTS)))
    for i, path in enumerate(STROKES):
        _, points = _load(path)
        for j, n in enumerate(ARC_COUNTS):
            ours[i, j] = _error(fit_arcs(points, n), points)
            paper[i, j] = _error(paper_fit(points, n), points)
    return ours, paper


def test_the_set_is_varied():
    names = {_load(path)[0] for path in STROKES}
    assert {"loop", "spiral", "s_curve", "hook", "near_straight"} <= names
    assert sum(name.startswith("hershey_") for name in names) >= 5
    for path in STROKES:
        points = _load(path)[1]
        assert np.array_equal(points, np.round(points))
        gaps = np.hypot(*np.diff(points, axis=0).T)
        assert gaps[gaps > 0].std() > 0.05 * gaps[gaps > 0].mean()  # uneven sampling


def test_mean_error_is_at_least_half_below_the_papers_at_every_n():
    ours, paper = _errors()
    assert np.all(ours.mean(axis=0) <= 0.5 * paper.mean(axis=0)), (ours.mean(axis=0), paper.mean(axis=0))


def test_mean_error_does_not_increase_with_n():
    ours, _ = _errors()
    mean = ours.mean(axis=0)
    assert np.all(np.diff(mean) <= 0.0), mean


@pytest.mark.parametrize("path", STROKES, ids=lambda p: p.stem)
def test_no_fit_adds_a_loop_the_stroke_does_not_have(path):
    _, points = _load(path)
    drawn = count_self_crossings(resample_polyline(points, 300))
    for n in (1, 2, 3, 4, 6, 8, 12, 16, 20, 30):
        assert count_self_crossings(fit_arcs(points, n).sample(300)) <= drawn, n


def test_the_papers_method_does_add_loops_here():
    """The baseline is the paper's as published: alpha changes sign, a loop appears (its Figure 5)."""
    added = 0
    for path in STROKES:
        _, points = _load(path)
        drawn = count_self_crossings(resample_polyline(points, 300))
        added += sum(count_self_crossings(paper_fit(points, n).sample(300)) > drawn for n in ARC_COUNTS)
    assert added > 0


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_one_pixel_of_jitter_stays_within_three_pixels_of_the_clean_curve(seed):
    """Against the clean curve, at 1000 samples a side.

    With 300 samples the discrete measure alone adds up to half the sample
    spacing (2.2 px on the 1300 px spiral), whatever the fit; 1000 samples
    bring that under 0.7 px, so the bound is about the fit. The 300-sample
    value is held to the same bound plus that half spacing.
    """
    for stroke in synthetic_strokes(seed, jitter=1.0):
        if stroke.name.endswith("_fast"):
            continue  # 15-30 points: the error there is undersampling, not jitter
        half_spacing = 0.5 * np.sum(np.hypot(*np.diff(stroke.clean, axis=0).T)) / 299
        for n in (16, 20):
            curve = fit_arcs(stroke.points, n)
            fine = _error(curve, stroke.clean, samples=1000)
            assert fine <= 3.0, (stroke.name, n, fine)
            assert _error(curve, stroke.clean) <= 3.0 + half_spacing, (stroke.name, n)
