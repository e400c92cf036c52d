"""A sketched stroke to a G1 curve of exactly N circular arcs: the public entry points.

Pipeline (each stage its own module):

1. :func:`~game.solver.fitting.stroke.prepare_stroke`: smooth curve, unwrapped
   tangent angle and curvature, evenly sampled in arclength;
2. :func:`~game.solver.fitting.segment.segment`: exactly N pieces by dynamic
   programming on the curvature profile, with a short-piece penalty;
3. :func:`~game.solver.fitting.reconstruct.floating_tangents`: arcs through the gate
   tangents, lengths by bounded least squares (all >= ``l_min > 0``);
4. :func:`~game.solver.fitting.refine.refine`: every parameter fitted to the whole
   stroke by Levenberg-Marquardt on point-to-curve distances, from the best
   of four starts; should the result cross itself more often than the stroke
   does (a loop the player did not draw), the next start is refined too, and
   a fit without an added loop wins over a closer one with it.

The curve starts at the stroke's first point. A :class:`PreparedStroke` can
be passed instead of raw points, so that a game previewing several N for one
stroke smooths it only once.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from ..curve import ArcCurve
from ..errors import SolverInputError
from .reconstruct import floating_tangents
from .refine import refine, target_rms
from .segment import ours_costs, segment
from .stroke import PreparedStroke, prepare_stroke, resample_polyline

#: Hard upper bound on N: the dynamic program is O(m^2 N) with m >= 3 N.
MAX_ARCS = 100
#: Stroke length each arc needs (px): a 2 px arc is below what a player can see or draw.
MIN_ARC_LENGTH = 2.0
#: Samples of the curvature profile for the dynamic program (at least 3 N + 1).
DP_SAMPLES = 120
#: Targets along the stroke for the refinement.
TARGETS = 160
#: Samples of the fitted curve and of the stroke for counting self-crossings.
LOOP_SAMPLES = 100
#: Every how many targets are used to rank the starting curves.
RANKING_STRIDE = 4
#: A first start this close to the stroke (fraction of its length, rms) is refined without ranking others.
GOOD_START = 0.005
#: Shortest arc, as a fraction of the mean arc length L / N: shorter arcs add
#: nothing a player can see, slow the refinement down, and stiffen the rope
#: (the stability threshold grows as the shortest element shrinks).
MIN_LENGTH_FRACTION = 0.05
#: A sign lobe of the curvature counts for :func:`suggest_min_arcs` when it turns more than this (rad).
LOBE_TURNING = 0.2


@dataclass(frozen=True, eq=False)
class FitResult:
    """A fitted curve with what the fit knows about it.

    Attributes
    ----------
    curve : ArcCurve
        The G1 curve of exactly ``n_arcs`` arcs, starting at the stroke's start.
    initial : ArcCurve
        The start the refinement began from: the best of the four candidate
        starts (floating tangents or intrinsic lengths, on the segmentation's
        or on even gates) by distance to the stroke.
    gates : ndarray of int, shape (N+1,)
        Gate sample indices chosen by the segmentation (of ``DP_SAMPLES`` or more).
    rms : float
        Root mean square distance from the stroke's targets to the curve
        (unit; NaN when refinement is off).
    iterations : int
        Refinement iterations (0 when refinement is off).
    """

    curve: ArcCurve
    initial: ArcCurve
    gates: np.ndarray
    rms: float
    iterations: int


def as_prepared(points) -> PreparedStroke:
    """``points`` smoothed by :func:`prepare_stroke`, unless it already is a PreparedStroke."""
    return points if isinstance(points, PreparedStroke) else prepare_stroke(points)


def max_arcs(points) -> int:
    """Most arcs a stroke can carry: one per ``MIN_ARC_LENGTH`` of its length, at least 1, at most ``MAX_ARCS``.

    The smooth curve, not the raw samples, carries the arcs, so a fast stroke
    of 15 points can still take 20 arcs; what it cannot do is give each of
    them a meaningful length.
    """
    return _capacity(as_prepared(points))


def _capacity(prepared: PreparedStroke) -> int:
    return int(max(1, min(MAX_ARCS, math.floor(prepared.raw_length / MIN_ARC_LENGTH))))


def check_arcs(n_arcs, prepared: PreparedStroke) -> int:
    """``n_arcs`` as an int after checking ``1 <= n_arcs <= max_arcs``; SolverInputError otherwise."""
    capacity = _capacity(prepared)
    if isinstance(n_arcs, bool) or not isinstance(n_arcs, numbers.Integral):
        raise SolverInputError(f"the number of arcs must be a whole number, not {n_arcs!r}")
    n = int(n_arcs)
    if n < 1:
        raise SolverInputError(f"the number of arcs must be at least 1, not {n}")
    if n > capacity:
        raise SolverInputError(
            f"{n} arcs is more than this stroke can carry: at most {capacity} for its "
            f"length of {prepared.raw_length:.4g} px (one arc per {MIN_ARC_LENGTH:g} px)"
        )
    return n


def _starts(origin, s, smooth, angles, gates, min_length):
    """Two starting curves for one set of gates: floating tangents and intrinsic lengths."""
    floating = floating_tangents(origin, smooth[gates], angles[gates], s[gates], min_length=min_length)
    lengths = np.maximum(np.diff(s[gates]), min_length)
    intrinsic = ArcCurve(origin, float(angles[gates[0]]), np.diff(angles[gates]) / lengths, lengths)
    return floating, intrinsic


def count_self_crossings(points: np.ndarray) -> int:
    """Number of proper crossings between non-adjacent segments of a polyline, shape (k, 2).

    Segments i and j cross when the ends of each lie strictly on both sides of
    the other. With ``side(i, p) = d_i x p - d_i x a_i`` the four side tests of
    all pairs are outer products: a few (k, k) array operations.
    """
    a = np.asarray(points, dtype=float)
    d = np.diff(a, axis=0)
    start, end = a[:-1], a[1:]
    own = d[:, 0] * start[:, 1] - d[:, 1] * start[:, 0]
    dx, dy = d[:, 0, None], d[:, 1, None]
    side_start = dx * start[None, :, 1] - dy * start[None, :, 0] - own[:, None]
    side_end = dx * end[None, :, 1] - dy * end[None, :, 0] - own[:, None]
    straddle = side_start * side_end < 0.0
    # neighbours share an end (side 0) and never count; each crossing counts twice
    return int(np.count_nonzero(straddle & straddle.T)) // 2


def _candidates(origin, s, smooth, angles, gates, min_length, targets):
    """Starts for the refinement, best first by distance to the targets (a generator).

    For the gates of the segmentation and for evenly spaced gates, two
    curves each: the floating-tangents reconstruction (gates matched in the
    least-squares sense) and the one keeping the stroke's own piece lengths and
    turnings (``kappa_k = Delta_k / l_k``), which never distorts the lengths
    when a piece is badly matched by one arc, as happens at small N. Ranking
    costs one projection of every ``RANKING_STRIDE``-th target per candidate.
    The first, floating tangents on the segmentation's gates, is the best in
    three cases out of four: when it is already within ``GOOD_START`` of the
    stroke's length it is yielded before the others are even built.
    """
    coarse = targets[::RANKING_STRIDE]
    floating, intrinsic = _starts(origin, s, smooth, angles, gates, min_length)
    first = target_rms(floating, coarse)
    length = float(s[-1])
    if first <= GOOD_START * length:
        yield floating
    even = np.round(np.linspace(0, len(s) - 1, len(gates))).astype(np.intp)
    others = [intrinsic, *_starts(origin, s, smooth, angles, even, min_length)]
    ranked = sorted([(first, 0, floating)] + [(target_rms(c, coarse), k + 1, c) for k, c in enumerate(others)],
                    key=lambda item: item[:2])
    for _, _, curve in ranked:
        if curve is not floating or first > GOOD_START * length:
            yield curve


def fit_stroke(points, n_arcs: int, *, refined: bool = True) -> FitResult:
    """Fit exactly ``n_arcs`` circular arcs, G1, to a stroke; with diagnostics.

    Parameters
    ----------
    points : array-like, shape (n, 2), or PreparedStroke
        Pointer samples in drawing order (unit, e.g. px).
    n_arcs : int
        Number of arcs N, ``1 <= N <= max_arcs(points)``.
    refined : bool
        Run the refinement against the whole stroke (default). Without it the
        result is the best starting curve (see :func:`_candidates`), usually
        the floating-tangents reconstruction on the segmentation's gates.

    Returns
    -------
    FitResult

    Raises
    ------
    SolverInputError
        Bad points (see :func:`~game.solver.fitting.stroke.validate_points`) or N out of range.
    """
    prepared = as_prepared(points)
    raw = prepared.raw
    n = check_arcs(n_arcs, prepared)
    s, smooth, angles, curvatures = prepared.resampled(max(DP_SAMPLES, 3 * n + 1))
    gates = segment(ours_costs(curvatures, s, n), n)
    min_length = MIN_LENGTH_FRACTION * prepared.length / n
    targets = resample_polyline(raw, TARGETS)
    starts = _candidates(raw[0], s, smooth, angles, gates, min_length, targets)
    if not refined:
        first = next(starts)
        return FitResult(first, first, gates, math.nan, 0)
    stroke_loops = count_self_crossings(resample_polyline(raw, LOOP_SAMPLES))
    fits = []
    for start in starts:
        result = refine(start, targets, min_length=min_length)
        loops = count_self_crossings(result.curve.sample(LOOP_SAMPLES))
        fits.append((loops > stroke_loops, result.rms, start, result))
        if loops <= stroke_loops:
            break
    # no added loop first, then the closest; the other starts only run after an added loop
    _, _, start, result = min(fits, key=lambda fit: fit[:2])
    return FitResult(result.curve, start, gates, result.rms, result.iterations)


def fit_arcs(points, n_arcs: int) -> ArcCurve:
    """A stroke to a G1 curve of exactly ``n_arcs`` circular arcs starting at its first point.

    Parameters
    ----------
    points : array-like, shape (n, 2), or PreparedStroke
        Pointer samples in drawing order (unit, e.g. px).
    n_arcs : int
        Number of arcs N, ``1 <= N <= max_arcs(points)``.

    Returns
    -------
    ArcCurve with ``origin`` equal to the first point.

    Raises
    ------
    SolverInputError
        No points, not number pairs, NaN or infinity, fewer than two distinct
        points, N < 1, or N larger than the stroke can carry.
    """
    return fit_stroke(points, n_arcs).curve


def suggest_min_arcs(points) -> int:
    """A sensible smallest N for a stroke: one arc per curvature lobe and per quarter turn.

    A lobe is a run of one curvature sign turning more than ``LOBE_TURNING``;
    lobes are separated by inflections, and one arc cannot cross an inflection.
    The total turning of the lobes, in quarter turns, adds arcs where the
    curvature changes inside a lobe (a spiral). Capped by :func:`max_arcs`.

    Parameters
    ----------
    points : array-like, shape (n, 2), or PreparedStroke

    Returns
    -------
    int, ``1 <= N <= max_arcs(points)``.
    """
    prepared = as_prepared(points)
    s, _, _, curvatures = prepared.resampled(DP_SAMPLES)
    ds = s[1] - s[0]
    breaks = np.flatnonzero(np.diff(np.sign(curvatures)) != 0) + 1
    turning = np.array([chunk.sum() * ds for chunk in np.split(curvatures, breaks)])
    lobes = turning[np.abs(turning) > LOBE_TURNING]
    # noise can split one lobe around a flat stretch: count sign changes only
    n_lobes = 1 + int(np.count_nonzero(np.diff(np.sign(lobes)) != 0)) if len(lobes) else 1
    count = max(n_lobes, math.ceil(float(np.abs(lobes).sum()) / (math.pi / 2) - 1e-9))
    return int(min(count, max_arcs(prepared)))
