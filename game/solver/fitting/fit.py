"""A sketched stroke to a G1 curve of exactly N circular arcs: the public entry points.

Pipeline (each stage its own module):

1. :func:`~game.solver.fitting.stroke.prepare_stroke`: smooth curve, unwrapped
   tangent angle and curvature, evenly sampled in arclength;
2. :func:`~game.solver.fitting.segment.segment`: exactly N pieces by dynamic
   programming on the curvature profile, with a short-piece penalty;
3. :func:`~game.solver.fitting.reconstruct.floating_tangents`: arcs through the gate
   tangents, lengths by bounded least squares (all >= ``l_min > 0``);
4. :func:`~game.solver.fitting.refine.refine`: every parameter fitted to the whole
   stroke by Levenberg-Marquardt on both sides of the distance, from the
   best of several starts by the same objective: the two reconstructions
   above on the segmentation's and on even gates, the paper's own
   reconstruction (:mod:`~game.solver.fitting.paper`, moved to the stroke's
   start) and any curves the caller passes (fits at other N, brought to N by
   :mod:`~game.solver.fitting.neighbours`). Should the result cross itself
   more often than the stroke does (a loop the player did not draw), the
   next start is refined too, and a fit without an added loop wins over a
   closer one with it.

:func:`fit_series` fits several N of one stroke and passes each fit to its
neighbours as a start, so that the objective never rises with N.

The curve starts at the stroke's first point. A :class:`PreparedStroke` can
be passed instead of raw points, so that a game previewing several N for one
stroke smooths it only once.
"""

from __future__ import annotations

import itertools
import math
import numbers
from dataclasses import dataclass

import numpy as np

from ..curve import ArcCurve
from ..errors import SolverInputError
from .neighbours import adapted, moved_gate
from .paper import paper_curve
from .reconstruct import floating_lengths
from .refine import StrokeTargets, arc_misfits, objectives, refine, sample_curve
from .segment import curvature_misfits, ours_costs, paper_costs, segment
from .stroke import PreparedStroke, prepare_stroke, resample_polyline

#: Hard upper bound on N: the dynamic program is O(m^2 N) with m >= 3 N.
MAX_ARCS = 100
#: Stroke length each arc needs (px): a 2 px arc is below what a player can see or draw.
MIN_ARC_LENGTH = 2.0
#: Samples of the curvature profile for the dynamic program (at least 3 N + 1).
DP_SAMPLES = 120
#: Targets along the stroke for the refinement.
TARGETS = 160
#: Every how many targets are used to rank the starting curves.
RANKING_STRIDE = 4
#: Most points of the polyline the curve's own points are measured against (the raw stroke, or it resampled).
POLYLINE_POINTS = 320
#: Samples of the fitted curve and of the stroke for counting self-crossings.
LOOP_SAMPLES = 100
#: Most gate moves (:func:`~game.solver.fitting.neighbours.moved_gate`) tried per N in :func:`fit_series`.
GATE_MOVES = 1
#: Pairs of neighbours tried for the merge of a gate move, the most alike first.
GATE_PAIRS = 2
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
        The start the kept refinement began from (see :func:`_candidates`).
    gates : ndarray of int, shape (N+1,)
        Gate sample indices chosen by the segmentation (of ``DP_SAMPLES`` or more).
    rms : float
        Root mean square distance from the stroke's targets to the curve
        (unit; NaN when refinement is off).
    cost : float
        The refinement's objective per target (unit squared; see
        :class:`~game.solver.fitting.refine.RefineResult`), before any step
        when refinement is off.
    added_loop : bool
        The curve crosses itself more often than the stroke does.
    iterations : int
        Refinement iterations (0 when refinement is off).
    """

    curve: ArcCurve
    initial: ArcCurve
    gates: np.ndarray
    rms: float
    cost: float
    added_loop: bool
    iterations: int

    def better_than(self, other: FitResult) -> bool:
        """No added loop first, then the lower objective."""
        return (self.added_loop, self.cost) < (other.added_loop, other.cost)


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


@dataclass(frozen=True, eq=False)
class _Start:
    """A starting curve's parameters, as :class:`ArcCurve` holds them, without its checks: of the
    half dozen starts only the one or two refined become curves (:meth:`curve`)."""

    origin: np.ndarray
    theta0: float
    curvatures: np.ndarray
    lengths: np.ndarray

    @classmethod
    def through(cls, origin, gate_angles: np.ndarray, lengths: np.ndarray) -> _Start:
        """The arcs of these lengths turning from one gate angle to the next."""
        return cls(origin, float(gate_angles[0]), np.diff(gate_angles) / lengths, lengths)

    def curve(self) -> ArcCurve:
        return ArcCurve(self.origin, self.theta0, self.curvatures, self.lengths)


def _as_curve(start) -> ArcCurve:
    return start.curve() if isinstance(start, _Start) else start


def _starts(origin, s, smooth, angles, gates, min_length):
    """Two starts for one set of gates: floating tangents and intrinsic lengths."""
    gate_angles = angles[gates]
    floating = floating_lengths(origin, smooth[gates], gate_angles, s[gates], min_length=min_length)
    return _Start.through(origin, gate_angles, floating), _Start.through(
        origin, gate_angles, np.maximum(np.diff(s[gates]), min_length))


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


def _candidates(prepared: PreparedStroke, n: int, problem: _Problem, extra):
    """Starts for the refinement, best first by the refinement's objective: (objective, curve) pairs.

    For the gates of the segmentation and for evenly spaced gates, two
    curves each: the floating-tangents reconstruction (gates matched in the
    least-squares sense) and the one keeping the stroke's own piece lengths and
    turnings (``kappa_k = Delta_k / l_k``), which never distorts the lengths
    when a piece is badly matched by one arc, as happens at small N. Then
    floating tangents on the gates of a segmentation that leaves the
    smoother's ramps at the pieces' ends out of their misfit (a bandwidth on
    either side; see :func:`~game.solver.fitting.segment.ours_costs`), which
    finds small curvature jumps beside large ones. Then the
    paper's reconstruction moved to the stroke's first point, so that the fit
    is never worse than the paper's by the objective, and the caller's curves
    (fits at other N) brought to N arcs. Ranking uses every
    ``RANKING_STRIDE``-th target only.
    """
    raw = prepared.raw
    s, smooth, angles, curvatures = prepared.resampled(max(DP_SAMPLES, 3 * n + 1))
    ramp = max(1, round(prepared.bandwidth / (s[1] - s[0])))
    # the three segmentations share their misfits and run as one batched dynamic program
    misfit = curvature_misfits(curvatures, s)
    gates, ramp_gates, paper_gates = segment(np.stack((
        ours_costs(curvatures, s, n, misfit=misfit),
        ours_costs(curvatures, s, n, margin=ramp, misfit=misfit),
        paper_costs(curvatures, s, misfit=misfit),
    )), n)
    even = np.round(np.linspace(0, len(s) - 1, n + 1)).astype(np.intp)
    paper = paper_curve(smooth, angles, paper_gates, prepared.length)
    curves = [
        *_starts(raw[0], s, smooth, angles, gates, problem.min_length),
        *_starts(raw[0], s, smooth, angles, even, problem.min_length),
        _Start.through(raw[0], angles[ramp_gates], floating_lengths(
            raw[0], smooth[ramp_gates], angles[ramp_gates], s[ramp_gates], min_length=problem.min_length)),
        _Start(raw[0], paper.theta0, paper.curvatures, paper.lengths),
        *(adapted(curve, n) for curve in extra),
    ]
    costs = objectives(curves, problem.coarse)
    # a stable sort: ties keep the order above; a start becomes an ArcCurve only when it is used
    return gates, [(float(costs[k]), curves[k]) for k in np.argsort(costs, kind="stable")]


def fit_stroke(points, n_arcs: int, *, refined: bool = True, starts=()) -> FitResult:
    """Fit exactly ``n_arcs`` circular arcs, G1, to a stroke; with diagnostics.

    Parameters
    ----------
    points : array-like, shape (n, 2), or PreparedStroke
        Pointer samples in drawing order (unit, e.g. px).
    n_arcs : int
        Number of arcs N, ``1 <= N <= max_arcs(points)``.
    refined : bool
        Run the refinement against the whole stroke (default). Without it the
        result is the best starting curve by the objective (see :func:`_candidates`).
    starts : iterable of ArcCurve
        More starting curves, of any arc count (fits of the same stroke at
        other N): their longest arcs are split or their most alike neighbours
        merged until they have N arcs. They should start at the stroke's first point.

    Returns
    -------
    FitResult

    Raises
    ------
    SolverInputError
        Bad points (see :func:`~game.solver.fitting.stroke.validate_points`) or N out of range.
    """
    prepared = as_prepared(points)
    n = check_arcs(n_arcs, prepared)
    return _fit(prepared, _Problem(_Sides(prepared), n), refined, tuple(starts))


def _fit(prepared: PreparedStroke, problem: _Problem, refined: bool, starts: tuple) -> FitResult:
    """:func:`fit_stroke` of a checked N, against a problem that may share its stroke with other N."""
    n = problem.n
    gates, ranked = _candidates(prepared, n, problem, starts)
    if not refined:
        cost, first = ranked[0]
        first = _as_curve(first)
        return FitResult(first, first, gates, math.nan, cost, problem.adds_loop(first), 0)
    best = None
    for _, start in ranked:
        fit = problem.refined(_as_curve(start), gates)
        if best is None or fit.better_than(best):
            best = fit
        # the other starts only run after an added loop
        if not fit.added_loop:
            break
    return best


class _Sides:
    """What the fit measures curves against, the same for every N: built once per stroke (per series)."""

    def __init__(self, prepared: PreparedStroke):
        targets = resample_polyline(prepared.raw, TARGETS)
        raw = prepared.raw
        polyline = raw if len(raw) <= POLYLINE_POINTS else resample_polyline(raw, POLYLINE_POINTS)
        # every start is ranked against the coarse targets, every refinement against the full ones
        self.stroke = StrokeTargets(targets, polyline)
        self.coarse = StrokeTargets(targets[::RANKING_STRIDE], polyline)
        self.stroke_loops = count_self_crossings(resample_polyline(prepared.raw, LOOP_SAMPLES))
        self.length = prepared.length


class _Problem:
    """What every start of one stroke at one N is refined against."""

    def __init__(self, sides: _Sides, n: int):
        self.n = n
        self.stroke, self.coarse, self.stroke_loops = sides.stroke, sides.coarse, sides.stroke_loops
        self.min_length = MIN_LENGTH_FRACTION * sides.length / n

    def adds_loop(self, curve: ArcCurve) -> bool:
        return count_self_crossings(sample_curve(curve, LOOP_SAMPLES)) > self.stroke_loops

    def refined(self, start: ArcCurve, gates: np.ndarray) -> FitResult:
        result = refine(start, self.stroke, min_length=self.min_length)
        return FitResult(result.curve, start, gates, result.rms, result.cost, self.adds_loop(result.curve),
                         result.iterations)


def fit_series(points, arc_counts) -> dict[int, FitResult]:
    """Fits of one stroke at several N, each a start for its neighbours: the objective falls with N.

    Every N is first fitted on its own; then, from the largest N down, the
    next larger fit with its most alike arcs merged is tried as a start; then
    each N tries up to ``GATE_MOVES`` gate moves
    (:func:`~game.solver.fitting.neighbours.moved_gate`, with the
    ``GATE_PAIRS`` most alike pairs); last, from the smallest N up, the next
    smaller fit with its longest arcs split. A refit is kept when it is better
    (:meth:`FitResult.better_than`). The last pass starts each N from the same
    curve as the N below it, so the objective never rises with N (among fits
    without an added loop).

    Parameters
    ----------
    points : array-like, shape (n, 2), or PreparedStroke
    arc_counts : iterable of int, each ``1 <= N <= max_arcs(points)``

    Returns
    -------
    dict from N to FitResult, in increasing N.
    """
    prepared = as_prepared(points)
    counts = sorted({check_arcs(n, prepared) for n in arc_counts})
    sides = _Sides(prepared)
    problems = {n: _Problem(sides, n) for n in counts}
    fits = {n: _fit(prepared, problems[n], True, ()) for n in counts}
    for previous, n in itertools.pairwise(counts[::-1]):
        _keep_better(fits, n, problems[n].refined(adapted(fits[previous].curve, n), fits[n].gates))
    for n in counts:
        for _ in range(GATE_MOVES if n >= 2 else 0):
            misfits = arc_misfits(fits[n].curve, sides.stroke)
            refits = [problems[n].refined(moved_gate(fits[n].curve, misfits, rank), fits[n].gates)
                      for rank in range(min(GATE_PAIRS, n - 1))]
            if not _keep_better(fits, n, min(refits, key=lambda fit: (fit.added_loop, fit.cost))):
                break
    # last, so that each N starts from the final fit below it: the objective never rises with N
    for previous, n in itertools.pairwise(counts):
        _keep_better(fits, n, problems[n].refined(adapted(fits[previous].curve, n), fits[n].gates))
    return {n: fits[n] for n in counts}


def _keep_better(fits: dict, n: int, refit: FitResult) -> bool:
    """Put ``refit`` in ``fits[n]`` if it is better (:meth:`FitResult.better_than`); whether it was."""
    better = refit.better_than(fits[n])
    if better:
        fits[n] = refit
    return better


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
