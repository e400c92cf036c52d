"""Refinement of every arc against the whole stroke (Levenberg-Marquardt on distances).

The paper's reconstruction only looks at the N+1 gates; between them the
curve is never asked to follow the stroke. Here all parameters are fitted to
targets ``q_j`` spread evenly along the stroke:

- parameters ``x = (theta0, kappa_0..kappa_{N-1}, log l_0..log l_{N-1})``; the
  origin stays at the stroke's first point, N never changes, G1 holds by
  construction (the curve *is* its curvatures and lengths), and the log keeps
  every length positive whatever the step; each step is projected on two
  bounds: no arc shorter than ``min_length`` and none turning by more than
  ``MAX_TURNING`` (short of a full circle), so no arc can overlap itself. A
  parameter on its bound whose gradient points outward is held fixed for the
  step (an active set): projecting a step that moves it would ruin the step;
- residuals: the signed normal distance ``n_j . (C(sigma_j) - q_j)`` from each
  target to its foot point ``sigma_j`` on the curve, plus the tip against the
  stroke's last point (weighted, both components), plus the other side: the
  distance from points spread along the curve to the nearest point of the
  stroke's polyline (``CURVE_SAMPLES`` points, weighted so that both sides
  count alike per unit length). Without it a curve may overshoot a sharp
  U-turn, where no target lies to pull it back; By the envelope theorem
  the gradient of a point-to-curve distance is ``n . dC/dx`` at the foot point,
  so this is true Gauss-Newton on the squared distances (not the slow
  point-to-point iteration of ICP);
- foot points are updated by safeguarded steps along the curve from their
  previous position (a step is kept only if it brings the point closer), so
  correspondences slide continuously and do not jump to another branch of a
  loop: the fit follows the stroke in drawing order, as the Frechet distance
  does. Each step goes to the exact foot point on the circle of the arc the
  point is on (Newton's step to first order), so one step is exact until a
  point crosses a gate;
- Jacobian in closed form: for a point in element e, the derivative with
  respect to an earlier element i is a rotation (``d kappa_i``) or a rotation
  plus a shift (``d l_i``) of everything after gate ``i+1``; see
  :func:`jacobian`. It is checked against finite differences in the tests.

Levenberg-Marquardt with Marquardt's diagonal scaling and a trust region in
natural units (``MAX_STEP``); a step whose linear model, after the bounds,
already predicts a higher cost is rejected without projecting the targets.
It stops after two accepted steps in a row that each improve the rms
distance by less than ``tol`` times the stroke's length.
All work is O(T N) numpy per iteration on (T, N) arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..curve import ArcCurve

#: Largest turning of one arc (rad): just short of a full circle, so that no
#: single arc can overlap itself and draw a loop the stroke does not have.
MAX_TURNING = 1.9 * math.pi
#: Weight of the tip residual relative to one target.
TIP_WEIGHT = 2.0
#: Largest change of theta0, of any arc's turning (at fixed length) or of any log length per step.
MAX_STEP = 0.5
#: Levenberg-Marquardt damping: start, factor after a rejected step, after an accepted one.
#: Gentle factors measured better than aggressive ones (0.1 / 4) on sparse strokes,
#: whose cost valleys are long and curved.
DAMPING_START, DAMPING_UP, DAMPING_DOWN = 1e-3, 2.0, 0.5
#: Geodesic acceleration (see :func:`_accelerated`): the probe's fraction of the step, and the
#: largest ratio of the acceleration to the step (Transtrum and Sethna's alpha).
ACCELERATION_PROBE, ACCELERATION_RATIO = 0.1, 0.75
#: Steps of the foot points after an accelerated step: it goes further along the valley than a
#: plain one, so more points cross a gate, and a foot point left short of its perpendicular
#: misstates its normal distance, so that the next steps all fail against a wrong cost.
ACCELERATED_FOOT_STEPS = 2
#: Steps of the foot points after every parameter update (three from a fresh start).
FOOT_STEPS = 1
#: Points along the curve measured against the stroke (the curve-to-stroke side of the objective).
CURVE_SAMPLES = 48
#: Weight of the curve-to-stroke side relative to the stroke-to-curve side, per unit length.
CURVE_SIDE = 0.5
#: Half-width of the stroke segments searched for a curve point's nearest: this fraction of them, at least ``WINDOW_MIN``.
WINDOW_FRACTION, WINDOW_MIN = 0.125, 8


@dataclass(frozen=True)
class RefineResult:
    """Outcome of :func:`refine`.

    Attributes
    ----------
    curve : ArcCurve
    rms : float
        Root mean square target-to-curve distance (unit).
    cost : float
        The objective the refinement lowered, per target (unit squared): both
        sides of the distance and the tip; what candidates are compared by.
    iterations : int
        Levenberg-Marquardt iterations taken.
    """

    curve: ArcCurve
    rms: float
    cost: float
    iterations: int


def _half_turn(turn: np.ndarray):
    """``(sinc(turn / 2), e^{i turn / 2})`` with ``sinc(x) = sin(x) / x``, exact at and near 0."""
    half = 0.5 * turn
    sin = np.sin(half)
    # cos + i sin written in place: the same bits as exp(i half), without a complex exponential
    rotation = np.empty(half.shape, dtype=complex)
    rotation.real = np.cos(half)
    rotation.imag = sin
    zero = half == 0.0
    # 1 / 1 at zero, sin / half exactly elsewhere (adding 0.0 changes no bit)
    return (sin + zero) / (half + zero), rotation


def _chords(u: np.ndarray, turn: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Chord ``u sinc(turn/2) e^{i turn/2} start`` of arcs of length u turning by ``turn``.

    The same as ``u phi1(i turn) start``, without the series of :mod:`special`
    (``sin(x)/x`` has no cancellation near 0).
    """
    sinc, rotation = _half_turn(turn)
    return u * sinc * start * rotation


_SERIES_TERMS = 11
_SERIES = 1.0 / (np.array([math.factorial(k) for k in range(_SERIES_TERMS)]) * (np.arange(_SERIES_TERMS) + 2.0))
# the series at a = i turn in real arithmetic: even powers give the real part, odd ones the
# imaginary part, both polynomials in turn^2 with the signs of i^k
_SIGNS = np.array([1.0, 1.0, -1.0, -1.0] * 3)[:_SERIES_TERMS]
_SERIES_REAL = (_SIGNS * _SERIES)[0::2]
_SERIES_IMAG = (_SIGNS * _SERIES)[1::2]
# both polynomials' coefficients, highest power first, as columns (2, 1): evaluated by one Horner
# loop on a (2, m) array; the imaginary one, a term shorter, starts from 0 (0 z^2 + c is c exactly)
_SERIES_BOTH = np.stack((_SERIES_REAL[::-1], np.concatenate(([0.0], _SERIES_IMAG[::-1]))), axis=1)[:, :, None]


def _moment(turn: np.ndarray) -> np.ndarray:
    """``psi_1(i turn) = int_0^1 x e^{i turn x} dx`` for real ``turn``.

    Closed form ``((a - 1) e^a + 1) / a^2`` with ``a = i turn``, in real
    arithmetic ``(t sin t + cos t - 1) / t^2 + i (sin t - t cos t) / t^2``, where
    ``|turn| >= 1/4`` (cancellation costs at most about 1.7 digits there);
    below, 11 terms of ``sum a^k / (k! (k + 2))`` (truncation under 3e-16).
    The same function as :func:`special.psi` with ``k = 1``, for imaginary
    arguments only, in a few array operations.
    """
    turn = np.asarray(turn, dtype=float)
    small = np.abs(turn) < 0.25
    safe = np.where(small, 1.0, turn)
    sin, cos = np.sin(safe), np.cos(safe)
    inverse = 1.0 / (safe * safe)
    result = np.empty(turn.shape, dtype=complex)
    result.real = (safe * sin + cos - 1.0) * inverse
    result.imag = (sin - safe * cos) * inverse
    if small.any():
        z = turn[small]
        z2 = z * z
        both = np.repeat(_SERIES_BOTH[0], len(z), axis=1)
        for coefficients in _SERIES_BOTH[1:]:
            both *= z2
            both += coefficients
        result.real[small] = both[0]
        result.imag[small] = z * both[1]
    return result


class _Shape:
    """Gates of B curves of N arcs given by the rows of ``x``, shape (B, 2N+1) (complex positions).

    Arrays of the elements are (B, N) and of the gates (B, N+1); a point on
    the curves is addressed by a flat element index ``b N + e``, so that B
    curves are evaluated in the same numpy calls as one (the starts are
    ranked that way), and for one curve the flat index is the element.
    """

    def __init__(self, z0: complex, x: np.ndarray, n: int):
        x = np.atleast_2d(x)
        count = x.shape[0]
        self.n = n
        self.theta0 = x[:, 0]
        self.kappa = x[:, 1 : n + 1]
        self.lengths = np.exp(x[:, n + 1 :])
        turn = self.kappa * self.lengths
        # running sums written after a leading zero: one call each instead of cumsum and concatenate
        self.gate_s = np.zeros((count, n + 1))
        np.cumsum(self.lengths, axis=1, out=self.gate_s[:, 1:])
        self.gate_angle = np.repeat(self.theta0[:, None], n + 1, axis=1)
        self.gate_angle[:, 1:] += np.cumsum(turn, axis=1)
        self.unit = np.exp(1j * self.gate_angle)
        chords = _chords(self.lengths, turn, self.unit[:, :-1])
        # z0: one origin, or one per curve (B,)
        if np.ndim(z0):
            self.gates = np.zeros((count, n + 1), dtype=complex)
            self.gates += np.reshape(z0, (-1, 1))
        else:
            self.gates = np.full((count, n + 1), z0, dtype=complex)
        self.gates[:, 1:] += np.cumsum(chords, axis=1)
        self.total = self.gate_s[:, -1:]
        # per element, flat (b N + e): its curvature, length, start arclength, start tangent and start point
        self.kappa_flat = self.kappa.ravel()
        self.lengths_flat = self.lengths.ravel()
        self.start_s = self.gate_s[:, :-1].ravel()
        self.start_unit = self.unit[:, :-1].ravel()
        self.start_point = self.gates[:, :-1].ravel()

    def locate(self, sigma: np.ndarray):
        """Flat elements and offsets in them of the arclengths ``sigma``, shape (B, K), each in ``[0, L_b]``."""
        if len(sigma) == 1:
            # searching the inner gates only gives 0 .. N-1 directly, the tip included
            element = np.searchsorted(self.gate_s[0, 1:-1], sigma[0], side="right")[None, :]
        else:
            element = np.count_nonzero(self.gate_s[:, None, 1:-1] <= sigma[:, :, None], axis=2)
            element += (np.arange(len(sigma)) * self.n)[:, None]
        return element, sigma - self.start_s[element]

    def at(self, element: np.ndarray, u: np.ndarray):
        """Points (complex), unit tangents (complex) and curvatures at offsets ``u`` in flat ``element``."""
        k = self.kappa_flat[element]
        sinc, rotation = _half_turn(k * u)
        half_way = self.start_unit[element] * rotation
        return self.start_point[element] + u * sinc * half_way, half_way * rotation, k


def _project(shape: _Shape, q: np.ndarray, sigma: np.ndarray, steps: int, samples,
             element: np.ndarray | None = None):
    """Foot points of ``q`` (T,) on each curve by safeguarded steps from ``sigma`` (B, T), each to
    the exact foot point on the circle of the arc a point is on.

    A step is kept only where it brings the foot point closer to its target,
    so the distances never grow: the cost the refinement compares between
    iterations is then a continuous, descending function of the foot points,
    and each foot point slides along its own branch without jumping to another.
    ``element``, when given, is the flat element each ``sigma`` lies in (saves the search).
    The curve's own points of the other side (``samples``, see :func:`_samples`)
    are evaluated in the same call as the first foot points.

    Returns
    -------
    (sigma, element, u, point, tangent), each (B, T): arclength, flat element,
    offset in it, complex position and unit tangent of every foot point; and
    (element, u, point, tangent) of the samples, each (B, K).
    """
    limit = shape.total / 16.0
    if element is None:
        element, u = shape.locate(sigma)
    else:
        u = sigma - shape.start_s[element]
    sample_element, fraction = samples
    sample_u = fraction * shape.lengths_flat[sample_element]
    count = u.shape[1]
    point, tangent, k = shape.at(np.concatenate((element, sample_element), axis=1),
                                 np.concatenate((u, sample_u), axis=1))
    sampled = (sample_element, sample_u, point[:, count:], tangent[:, count:])
    point, tangent, k = point[:, :count], tangent[:, :count], k[:, :count]
    offset = q - point
    distance = np.abs(offset)
    for remaining in range(steps - 1, -1, -1):
        d = offset * np.conj(tangent)
        # d.real along the tangent, d.imag along the normal: the foot point on the element's own
        # circle is atan2(k d.real, 1 - k d.imag) / k along it (d.real / (1 - k d.imag), Newton's
        # step, to first order); 0 / 0 is read as 1 where k d.real is 0 (then k or d.real is)
        turn = k * d.real
        zero = turn == 0.0
        step = d.real * ((np.arctan2(turn, 1.0 - k * d.imag) + zero) / (turn + zero))
        trial = np.minimum(np.maximum(sigma + np.minimum(np.maximum(step, -limit), limit), 0.0), shape.total)
        trial_element, trial_u = shape.locate(trial)
        trial_point, trial_tangent, trial_k = shape.at(trial_element, trial_u)
        trial_offset = q - trial_point
        trial_distance = np.abs(trial_offset)
        better = trial_distance < distance
        if better.all():
            # the common case: every foot point came closer (no selection needed)
            sigma, element, u, point, tangent = trial, trial_element, trial_u, trial_point, trial_tangent
            k, offset, distance = trial_k, trial_offset, trial_distance
            continue
        sigma = np.where(better, trial, sigma)
        element = np.where(better, trial_element, element)
        u = np.where(better, trial_u, u)
        point = np.where(better, trial_point, point)
        tangent = np.where(better, trial_tangent, tangent)
        if remaining:
            k = np.where(better, trial_k, k)
            offset = np.where(better, trial_offset, offset)
            distance = np.where(better, trial_distance, distance)
    return (sigma, element, u, point, tangent), sampled


def _feasible(x: np.ndarray, n: int, log_min_length: float) -> np.ndarray:
    """``x`` projected on the bounds: every length at least the minimum, every turning
    ``|kappa_i l_i|`` at most ``MAX_TURNING`` (projected Levenberg-Marquardt)."""
    capped = x.copy()
    capped[n + 1 :] = np.maximum(x[n + 1 :], log_min_length)
    limit = MAX_TURNING / np.exp(capped[n + 1 :])
    capped[1 : n + 1] = np.minimum(np.maximum(x[1 : n + 1], -limit), limit)
    return capped


def _held(x: np.ndarray, gradient: np.ndarray, n: int, log_min_length: float) -> np.ndarray:
    """Parameters on a bound of :func:`_feasible` that a descent step would push across it, bool (2N+1,).

    A length at its minimum whose cost falls as it shrinks, and a curvature at
    its turning limit whose cost falls as it turns further.
    """
    held = np.zeros(len(x), dtype=bool)
    held[n + 1 :] = (x[n + 1 :] <= log_min_length) & (gradient[n + 1 :] > 0.0)
    # |kappa| at the limit :func:`_feasible` clips it to, the slope pointing the other way
    kappa, slope = x[1 : n + 1], gradient[1 : n + 1]
    held[1 : n + 1] = (np.abs(kappa) >= MAX_TURNING / np.exp(x[n + 1 :])) & (kappa * slope < 0.0)
    return held


class StrokeTargets:
    """The targets, the stroke's polyline and the tip (complex), for both sides.

    Built once per stroke and passed to :func:`objectives` and :func:`refine`
    in place of ``targets`` when several curves are measured against the same
    stroke (the fit's starts and its refinements).

    The curve's own points sit at fixed fractions of its length
    (:func:`_samples`), so the stroke segments each of them is searched in
    (:meth:`windows`) are fixed too: gathered once here, shape (K, W).
    """

    def __init__(self, targets: np.ndarray, polyline: np.ndarray | None):
        self.q = targets[:, 0] + 1j * targets[:, 1]
        self.tip = self.q[-1]
        line = targets if polyline is None else polyline
        self.ax, self.ay = line[:-1, 0], line[:-1, 1]
        self.dx, self.dy = np.diff(line[:, 0]), np.diff(line[:, 1])
        squared = self.dx**2 + self.dy**2
        self.inverse = 1.0 / np.maximum(squared, 1e-300)
        self.arclength = np.concatenate(([0.0], np.cumsum(np.sqrt(squared))))
        self.length = float(self.arclength[-1])
        # per sample, so that a unit of curve weighs as much as a unit of stroke
        self.curve_weight = math.sqrt(CURVE_SIDE * len(self.q) / CURVE_SAMPLES)
        self.fraction = (np.arange(CURVE_SAMPLES) + 0.5) / CURVE_SAMPLES
        window = self.windows(self.fraction)
        self.window_ax, self.window_ay = self.ax[window], self.ay[window]
        self.window_dx, self.window_dy = self.dx[window], self.dy[window]
        self.window_inverse = self.inverse[window]

    def windows(self, fraction: np.ndarray) -> np.ndarray:
        """Segments searched for curve points at these fractions of the curve's length, int (K, W).

        A curve that follows the stroke in drawing order is near the same
        fraction of the stroke's length; a window of a quarter of the stroke
        around it costs a quarter of the full search, and a curve point is
        never matched to another branch of a loop far along the stroke.
        """
        segments = len(self.dx)
        width = min(segments, 2 * max(WINDOW_MIN, int(WINDOW_FRACTION * segments)) + 1)
        centre = np.searchsorted(self.arclength, fraction * self.length) - 1
        first = np.clip(centre - width // 2, 0, segments - width)
        return first[:, None] + np.arange(width)[None, :]

    def nearest(self, point: np.ndarray) -> np.ndarray:
        """Offsets from the curve points (B, K) to their nearest points on the polyline in their windows, complex (B, K)."""
        dx, dy = self.window_dx, self.window_dy
        ox = point.real[..., None] - self.window_ax
        oy = point.imag[..., None] - self.window_ay
        along = np.minimum(np.maximum((ox * dx + oy * dy) * self.window_inverse, 0.0), 1.0)
        ox -= along * dx
        oy -= along * dy
        best = np.argmin(ox * ox + oy * oy, axis=-1)
        flat = best.ravel() + np.arange(best.size) * ox.shape[-1]
        return (ox.ravel()[flat] + 1j * oy.ravel()[flat]).reshape(best.shape)


def _samples(shape: _Shape, stroke: StrokeTargets):
    """Curve points for the curve-to-stroke side: flat element and fraction of it, both (B, K).

    Evenly in arclength, at the stroke's fixed fractions (so its search
    windows are fixed). They stay at their fraction of their element while
    the refinement runs, so that the side's Jacobian is the one
    :func:`jacobian` gives for fixed ``u / l_e``.
    """
    element, u = shape.locate(stroke.fraction * shape.total)
    return element, u / shape.lengths_flat[element]


def _residuals(shape: _Shape, stroke: StrokeTargets, foot, sampled):
    """Both sides of the distance and the weighted tip offset, with the rows' Jacobian inputs.

    Target side: inside the curve the foot point is a perpendicular one and
    the residual is the signed normal distance; a foot point held at either
    end is not perpendicular, and there the residual is the full distance,
    along the unit vector from the target to the end. Curve side: the distance
    from each curve sample to its nearest stroke point, along the unit vector
    between them (weighted). Either way ``direction . dC/dx`` is the
    residual's gradient (by the envelope theorem for the nearest point).

    Returns
    -------
    (residuals (B, T + K + 2), the (target side, curve side) pairs of element,
    u, point, tangent and direction: :func:`_rows` makes them the rows of :func:`jacobian`)
    """
    sigma, element, u, point, tangent = foot
    offset = point - stroke.q
    direction = 1j * tangent
    at_end = (sigma <= 0.0) | (sigma >= shape.total)
    if at_end.any():
        size = np.abs(offset[at_end])
        direction[at_end] = np.where(size > 0.0, offset[at_end] / np.where(size > 0.0, size, 1.0),
                                     direction[at_end])
    distance = (offset * np.conj(direction)).real
    sample_element, sample_u, sample_point, sample_tangent = sampled
    gap = stroke.nearest(sample_point)
    size = np.abs(gap)
    sample_direction = stroke.curve_weight * np.where(size > 0.0, gap / np.where(size > 0.0, size, 1.0),
                                                      1j * sample_tangent)
    end = TIP_WEIGHT * (shape.gates[:, -1:] - stroke.tip)
    r = np.concatenate((distance, stroke.curve_weight * size, end.real, end.imag), axis=1)
    parts = ((element, sample_element), (u, sample_u), (point, sample_point), (tangent, sample_tangent),
             (direction, sample_direction))
    return r, parts


def _rows(parts) -> tuple:
    """The Jacobian inputs of :func:`_residuals`' ``parts``, both sides' rows joined and flattened:
    only for the curve whose Jacobian is wanted (a rejected trial needs none)."""
    return tuple(np.concatenate(pair, axis=1).ravel() for pair in parts)


def jacobian(shape: _Shape, z0: complex, element: np.ndarray, u: np.ndarray, point: np.ndarray,
             tangent: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Derivatives of the residuals of :func:`_residuals` with respect to ``x``, shape (T + 2, 2N + 1).

    For a point ``C`` at offset ``u`` in element ``e`` and an earlier element ``i < e``:
    ``dC/dkappa_i = i (M_i + l_i (C - g_{i+1}))`` with the element moment
    ``M_i = l_i^2 psi_1(i kappa_i l_i) e^{i phi_i}``, and
    ``dC/dl_i = t_{i+1} + i kappa_i (C - g_{i+1})``; inside its own element,
    ``dC/dkappa_e = i u^2 psi_1(i kappa_e u) e^{i phi_e}`` and, with ``u / l_e``
    held fixed, ``dC/dl_e = (u / l_e) t(C)``. The tip is a point past the last element.
    """
    n, count = shape.n, len(element)
    lengths, kappa, unit, gates = shape.lengths[0], shape.kappa[0], shape.unit[0], shape.gates[0]
    # one call for the element moments and the moments inside each target's own element
    moments = _moment(np.concatenate((kappa * lengths, kappa[element] * u)))
    moment = lengths**2 * moments[:n] * unit[:-1]
    later, unit_next = gates[1:], unit[1:]
    # target rows in real arithmetic: Re(a w) = a.re w.re - a.im w.im with a = i conj(direction);
    # Re(conj(direction) w) = Re(a (-i w)). One matrix product gives, for every target and
    # element, Re(a M_i), Re(a g_{i+1}) and Re(a (-i t_{i+1}))
    a = 1j * np.conj(direction)
    left = np.empty((count, 2))
    left[:, 0], left[:, 1] = a.real, -a.imag
    right = np.empty((2, 3 * n))
    right[0, :n], right[0, n : 2 * n], right[0, 2 * n :] = moment.real, later.real, unit_next.imag
    right[1, :n], right[1, n : 2 * n], right[1, 2 * n :] = moment.imag, later.imag, -unit_next.real
    products = left @ right
    # D[j, i] = Re(a_j (C_j - g_{i+1})), shared by both blocks
    rel = (a * point).real[:, None] - products[:, n : 2 * n]
    before = np.arange(n)[None, :] < element[:, None]
    jac = np.empty((count + 2, 2 * n + 1))
    jac[:count, 0] = (a * (point - z0)).real
    np.multiply(products[:, :n] + lengths * rel, before, out=jac[:count, 1 : n + 1])
    np.multiply(lengths * (products[:, 2 * n :] + kappa * rel), before, out=jac[:count, n + 1 :])
    rows = np.arange(count)
    jac[rows, 1 + element] = (a * u * u * moments[n:] * unit[element]).real
    jac[rows, n + 1 + element] = u * (-1j * a * tangent).real
    # the tip: a point past the last element, both components
    tip_rel = gates[-1] - later
    tip = TIP_WEIGHT * np.concatenate((
        [1j * (gates[-1] - z0)],
        1j * (moment + lengths * tip_rel),
        lengths * (unit_next + 1j * kappa * tip_rel),
    ))
    jac[count] = tip.real
    jac[count + 1] = tip.imag
    return jac


def second_derivative(shape: _Shape, z0: complex, x: np.ndarray, v: np.ndarray, feet: tuple,
                      jac: np.ndarray) -> np.ndarray:
    """Second directional derivative of the residuals along ``v`` with the feet held, shape (T + K + 2,).

    ``r_vv = (2 / h) ((r(x + h v) - r(x)) / h - J v)`` with ``h = ACCELERATION_PROBE``:
    the curve's points at the same element and fraction of it, measured along the
    same directions as :func:`jacobian`'s rows (``feet``, from :func:`_rows`), and
    the tip. The error is of order ``h |v|^3``.
    """
    probe = _Shape(z0, x + ACCELERATION_PROBE * v, shape.n)
    element, u, point, _, direction = feet
    moved, _, _ = probe.at(element, u * (probe.lengths_flat[element] / shape.lengths_flat[element]))
    tip = TIP_WEIGHT * (probe.gates[0, -1] - shape.gates[0, -1])
    change = np.concatenate(((np.conj(direction) * (moved - point)).real, [tip.real, tip.imag]))
    return (2.0 / ACCELERATION_PROBE) * (change / ACCELERATION_PROBE - jac @ v)


def _accelerated(x: np.ndarray, trial_x: np.ndarray, shape: _Shape, z0: complex, feet: tuple,
                 jac: np.ndarray, damped: np.ndarray, metric: np.ndarray, held: np.ndarray, n: int,
                 log_min: float) -> np.ndarray:
    """The step ``v = trial_x - x`` with its geodesic acceleration (Transtrum and Sethna 2012), as a new trial point.

    The cost valleys of a chain of arcs are curved: a change of one arc's
    curvature or length turns everything after it, and the tail's points move
    on circles, quadratically in the step, by about ``r alpha^2 / 2`` on a
    lever ``r``; where two neighbours have nearly equal curvatures, moving
    their common gate is such a valley, and a plain Gauss-Newton step is
    held back by the damping to a few hundredths, one step per iteration (a
    curve of exact arcs then stops 0.1 to 0.4 px short of its minimum). The
    second directional derivative of the residuals along ``v``, by a finite
    difference ``r_vv = (2 / h) ((r(x + h v) - r(x)) / h - J v)`` with the
    foot points and their directions held, gives the acceleration
    ``a = -(J^T J + lambda D)^{-1} J^T r_vv`` and the step ``v + a / 2``,
    which follows the valley's bend. The acceleration is used only while
    ``|a|_D <= ACCELERATION_RATIO |v|_D`` (the parabola is trusted that far);
    otherwise the plain step is kept. The trust region caps ``v``; the
    accelerated step can exceed it by at most half that ratio.
    """
    v = trial_x - x
    rhs = -(jac.T @ second_derivative(shape, z0, x, v, feet, jac))
    rhs[held] = 0.0
    acceleration = np.linalg.solve(damped, rhs)
    if float(acceleration**2 @ metric) > ACCELERATION_RATIO**2 * float(v**2 @ metric):
        return trial_x
    return _feasible(x + v + 0.5 * acceleration, n, log_min)


def sample_curve(curve: ArcCurve, count: int) -> np.ndarray:
    """``count >= 2`` points of ``curve`` evenly in arclength, ends included, shape (count, 2).

    The same points as ``ArcCurve.sample`` by the closed form of this module
    (a sine and an exponential per point) instead of the general series.
    """
    x = np.concatenate(([curve.theta0], curve.curvatures, np.log(curve.lengths)))
    shape = _Shape(complex(curve.origin[0], curve.origin[1]), x, curve.n_arcs)
    with np.errstate(over="ignore", invalid="ignore"):
        point, _, _ = shape.at(*shape.locate(_even(shape.total, count)))
    return np.stack((point[0].real, point[0].imag), axis=-1)


def _even(total: np.ndarray, count: int) -> np.ndarray:
    """``count`` arclengths evenly from 0 to each row's ``total`` (B, 1), as ``np.linspace`` spaces them, (B, count)."""
    sigma = np.arange(count) * (total / (count - 1))
    sigma[:, -1] = total[:, 0]
    return sigma


def objectives(curves, targets: np.ndarray, polyline: np.ndarray | None = None) -> np.ndarray:
    """The objective :func:`refine` lowers, per target, for each curve before any step (unit squared), (B,).

    Both sides of the distance and the tip, with fresh foot points: a cheap
    way to rank starting curves. ``curves`` is a sequence of B ArcCurves (or anything with their
    ``origin``, ``theta0``, ``curvatures`` and ``lengths``) of
    the same arc count, all evaluated in one pass (a leading batch axis);
    ``targets`` (or a :class:`StrokeTargets`) and ``polyline`` as in :func:`refine`.
    """
    stroke = _targets(targets, polyline)
    z0 = np.array([complex(curve.origin[0], curve.origin[1]) for curve in curves])
    x = np.array([np.concatenate(([curve.theta0], curve.curvatures, np.log(curve.lengths))) for curve in curves])
    shape = _Shape(z0, x, len(curves[0].curvatures))
    with np.errstate(over="ignore", invalid="ignore"):
        foot, sampled = _project(shape, stroke.q, _even(shape.total, len(stroke.q)), FOOT_STEPS + 2,
                                 _samples(shape, stroke))
        r, _ = _residuals(shape, stroke, foot, sampled)
    return np.einsum("bk,bk->b", r, r) / len(stroke.q)


def arc_misfits(curve, stroke: StrokeTargets) -> np.ndarray:
    """Squared distances of the targets whose foot points lie on each arc, summed per arc (unit squared), (N,).

    Fresh foot points, as :func:`objectives` finds them; where a curve misses a
    curvature jump of the stroke, the arc spanning it collects the misfit.
    """
    n = len(curve.curvatures)
    x = np.concatenate(([curve.theta0], curve.curvatures, np.log(curve.lengths)))
    shape = _Shape(complex(curve.origin[0], curve.origin[1]), x, n)
    with np.errstate(over="ignore", invalid="ignore"):
        foot, sampled = _project(shape, stroke.q, _even(shape.total, len(stroke.q)), FOOT_STEPS + 2,
                                 _samples(shape, stroke))
        r, _ = _residuals(shape, stroke, foot, sampled)
    return np.bincount(foot[1][0], weights=r[0, : len(stroke.q)] ** 2, minlength=n)


def refine(curve: ArcCurve, targets: np.ndarray, *, polyline: np.ndarray | None = None,
           min_length: float = 0.0, max_iter: int = 20, tol: float = 3e-6) -> RefineResult:
    """Fit all of ``curve``'s parameters to the targets, keeping its origin and N.

    Parameters
    ----------
    curve : ArcCurve
        Starting curve; its origin is kept and should be ``targets[0]``.
    targets : ndarray, shape (T, 2), or StrokeTargets
        Points along the stroke in drawing order, evenly spaced in arclength;
        the last one is where the tip should end (or those and the polyline,
        built once for several calls).
    polyline : ndarray, shape (P, 2), optional
        The stroke the curve's own points are measured against (default: the
        targets' polyline). Denser than the targets where it matters: on a
        curved stroke the chords between targets lie inside the curve, and a
        curve pulled onto them shrinks.
    min_length : float
        Lower bound of every arc length (unit). Without one, an arc the stroke
        does not need (at a sharp corner, say) shrinks towards zero length a
        constant factor per step, and the iteration creeps.
    max_iter : int
        Largest number of Levenberg-Marquardt iterations.
    tol : float
        Stop when two accepted steps in a row lower the rms distance by less
        than ``tol`` times the stroke's length each (3e-6: 0.002 px on a 600 px
        stroke, far below what a player sees).

    Returns
    -------
    RefineResult
    """
    with np.errstate(over="ignore", invalid="ignore"):
        return _refine(curve, _targets(targets, polyline), min_length, max_iter, tol)


def _targets(targets, polyline) -> StrokeTargets:
    if isinstance(targets, StrokeTargets):
        if polyline is not None:
            raise ValueError("a StrokeTargets already holds its polyline")
        return targets
    return StrokeTargets(targets, polyline)


def _refine(curve: ArcCurve, stroke: StrokeTargets, min_length: float, max_iter: int, tol: float) -> RefineResult:
    n = curve.n_arcs
    z0 = complex(curve.origin[0], curve.origin[1])
    q = stroke.q
    log_min = math.log(min_length) if min_length > 0.0 else -np.inf
    x = _feasible(np.concatenate(([curve.theta0], curve.curvatures, np.log(curve.lengths))), n, log_min)
    shape = _Shape(z0, x, n)
    samples = _samples(shape, stroke)
    foot, sampled = _project(shape, q, _even(shape.total, len(q)), FOOT_STEPS + 2, samples)
    r, parts = _residuals(shape, stroke, foot, sampled)
    r, feet = r[0], _rows(parts)
    cost = float(r @ r)
    damping = DAMPING_START
    iterations = slow = 0
    for iterations in range(1, max_iter + 1):
        jac = jacobian(shape, z0, *feet)
        element, u = foot[1], foot[2]
        normal = jac.T @ jac
        gradient = jac.T @ r
        diag = normal.diagonal().copy()
        diag = np.maximum(diag, 1e-12 * max(1.0, float(diag.max())))
        metric = diag.copy()
        # a parameter on a bound that the gradient pushes further out stays where it is:
        # projecting the unconstrained step instead ruins it (the step is rejected, and the
        # iteration creeps at high damping)
        held = _held(x, gradient, n, log_min)
        if held.any():
            normal[held, :] = 0.0
            normal[:, held] = 0.0
            diag[held] = 1.0
            gradient[held] = 0.0
        # a trust region in natural units: no angle or log-length moves by more than MAX_STEP
        natural = np.ones(len(x))
        natural[1 : n + 1] = shape.lengths[0]
        accepted = False
        while damping < 1e10:
            damped = normal + np.diag(damping * diag + held)
            step = np.linalg.solve(damped, -gradient)
            size = float(np.max(np.abs(step) * natural))
            if size > MAX_STEP:
                step *= MAX_STEP / size
            trial_x = _feasible(x + step, n, log_min)
            # the bounds can turn the step into one the linear model already says is worse:
            # no need to project the targets to find out (one matrix product instead)
            linear = r + jac @ (trial_x - x)
            if not float(linear @ linear) <= cost:
                damping *= DAMPING_UP
                continue
            plain = trial_x
            trial_x = _accelerated(x, trial_x, shape, z0, feet, jac, damped, metric, held, n, log_min)
            foot_steps = FOOT_STEPS if trial_x is plain else ACCELERATED_FOOT_STEPS
            trial = _Shape(z0, trial_x, n)
            # keep each foot point at the same fraction of its element, then re-project
            trial_sigma = trial.start_s[element] + u * (trial.lengths_flat[element] / shape.lengths_flat[element])
            trial_foot, sampled = _project(trial, q, trial_sigma, foot_steps, samples, element)
            trial_r, trial_parts = _residuals(trial, stroke, trial_foot, sampled)
            trial_r = trial_r[0]
            trial_cost = float(trial_r @ trial_r)
            if np.isfinite(trial_cost) and trial_cost <= cost:
                accepted = True
                break
            damping *= DAMPING_UP
        if not accepted:
            break
        decrease = math.sqrt(cost / len(q)) - math.sqrt(trial_cost / len(q))
        damping = max(damping * DAMPING_DOWN, 1e-9)
        x, shape, cost = trial_x, trial, trial_cost
        r, feet, foot = trial_r, _rows(trial_parts), trial_foot
        # one small decrease can be a step the damping held back: stop after two in a row
        slow = slow + 1 if decrease < tol * stroke.length else 0
        if slow == 2:
            break
    rms = float(np.sqrt(np.mean(r[: len(q)] ** 2)))
    result = ArcCurve(curve.origin, float(x[0]), x[1 : n + 1], np.exp(x[n + 1 :]))
    return RefineResult(result, rms, cost / len(q), iterations)

