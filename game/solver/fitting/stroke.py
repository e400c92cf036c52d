"""Stroke preparation: raw pointer samples to a smooth curve with tangents and curvatures.

Pointer input is integer pixels, unevenly spaced, with repeated samples (the
pen rests), jitter (about 1 px), and for a fast stroke only 15 to 30 points
tens of pixels apart. The fitting stages need a smooth curve evenly sampled
in arclength whose tangent angle and curvature can be trusted.

Choice of smoother: local cubic regression (a Gaussian-weighted local
polynomial fit, "LOESS" of degree 3) of x(s) and y(s), where s is the
arclength of the raw polyline resampled evenly at about ``bandwidth / 2``.
Why this one rather than the paper's modified Potrace spline or a global
smoothing spline:

- Derivatives come out of the fit itself (the local coefficients), so the
  tangent and curvature are those of a least-squares cubic, not finite
  differences of noisy positions. Degree 3 is the odd degree above the second
  derivative, which keeps the curvature free of first-order bias, also at the
  two ends, where the window becomes one-sided instead of being mirrored
  (mirroring would force the end curvature to zero).
- Uneven sampling and repeated samples do not bias it: it regresses on the
  polyline's arclength measure (the even resampling), not on sample counts.
- The bandwidth can vary along the stroke: it is the largest of a noise floor
  in pixels (integer rounding), a multiple of the jitter estimated from the
  raw points' third differences, and a fraction of the local raw spacing, so
  a sparse fast stroke is rounded over its corners while a dense slow one
  keeps its detail. A global smoothing spline would need one penalty for
  both, and a banded solver numpy does not provide.
- It is one batched 4 x 4 solve per sample, all vectorized: well under a
  millisecond for a few hundred samples.

All lengths are in the stroke's units (the game: pixels).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import SolverInputError

#: Smallest smoothing bandwidth (Gaussian sigma, px): covers integer rounding
#: (0.29 px rms) and about 1 px of hand jitter.
NOISE_FLOOR_PX = 6.0
#: Bandwidth in units of the estimated noise of the raw points (see
#: :func:`_noise_sigma`); curvature noise falls like h**-2.5.
NOISE_SIGMAS = 10.0
#: Largest noise-driven bandwidth, in noise floors: jitter never blurs the shape away.
NOISE_CAP = 3.0
#: Bandwidth as a fraction of the local raw sample spacing (sparse strokes).
SPACING_FRACTION = 0.6
#: Half-width of the local window in bandwidths.
WINDOW_SIGMAS = 2.5
#: Largest half window in fine samples (bounds the cost; the bandwidth is capped to match).
MAX_HALF_WINDOW = 48
#: Cap on the internal resolution: beyond it the spacing grows with the stroke.
MAX_FINE_SAMPLES = 4000


@dataclass(frozen=True, eq=False)
class PreparedStroke:
    """A stroke made ready for fitting; independent of the number of arcs.

    Attributes
    ----------
    raw : ndarray, shape (n, 2)
        Input points with consecutive duplicates removed (unit).
    arclengths : ndarray, shape (m,)
        Arclength of each smooth sample, evenly spaced from 0 to ``length``.
    points : ndarray, shape (m, 2)
        Smooth curve at ``arclengths``.
    angles : ndarray, shape (m,)
        Unwrapped tangent angle (rad), so drawn loops keep their winding.
    curvatures : ndarray, shape (m,)
        Signed curvature (1/unit), positive counter-clockwise.
    bandwidth : float
        Largest smoothing bandwidth used (unit).
    """

    raw: np.ndarray
    arclengths: np.ndarray
    points: np.ndarray
    angles: np.ndarray
    curvatures: np.ndarray
    bandwidth: float

    @property
    def length(self) -> float:
        """Arclength of the smooth curve (unit)."""
        return float(self.arclengths[-1])

    @property
    def raw_length(self) -> float:
        """Arclength of the raw polyline (unit)."""
        return float(np.sum(np.hypot(*np.diff(self.raw, axis=0).T)))

    def resampled(self, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``count`` samples evenly in arclength: (s, points (count, 2), angles, curvatures)."""
        s = np.linspace(0.0, self.length, int(count))
        points = np.stack([np.interp(s, self.arclengths, self.points[:, k]) for k in range(2)], axis=-1)
        return (
            s,
            points,
            np.interp(s, self.arclengths, self.angles),
            np.interp(s, self.arclengths, self.curvatures),
        )


def validate_points(points) -> np.ndarray:
    """The stroke as a float array with consecutive repeats removed.

    Parameters
    ----------
    points : array-like, shape (n, 2)

    Returns
    -------
    ndarray, shape (k, 2), k >= 2, no two consecutive points equal.

    Raises
    ------
    SolverInputError
        No points, not pairs of numbers, NaN or infinity, or fewer than two
        distinct points.
    """
    try:
        array = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise SolverInputError("points must be a list of [x, y] number pairs") from None
    if array.size == 0:
        raise SolverInputError("the stroke has no points")
    if array.ndim != 2 or array.shape[1] != 2:
        raise SolverInputError("points must be a list of [x, y] number pairs")
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        raise SolverInputError(f"point {int(np.argmax(bad))} is not finite (NaN or infinity)")
    keep = np.concatenate(([True], np.any(np.diff(array, axis=0) != 0.0, axis=1)))
    distinct = array[keep]
    if len(distinct) < 2:
        raise SolverInputError("the stroke needs at least two distinct points")
    return distinct


def resample_polyline(points: np.ndarray, count: int) -> np.ndarray:
    """``count`` points evenly spaced in arclength along a polyline, ends included.

    Parameters
    ----------
    points : ndarray, shape (n, 2), no two consecutive points equal
    count : int, >= 2

    Returns
    -------
    ndarray, shape (count, 2)
    """
    s = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))))
    t = np.linspace(0.0, s[-1], int(count))
    return np.stack([np.interp(t, s, points[:, k]) for k in range(2)], axis=-1)


def _local_bandwidth(s_raw: np.ndarray, s: np.ndarray, floor: float) -> np.ndarray:
    """Bandwidth at each fine sample: the noise floor or a fraction of the local raw spacing."""
    spacing = np.diff(s_raw)
    # the wider of a segment and its neighbours, so h does not jump inside a window
    wide = np.maximum(spacing, np.maximum(np.r_[spacing[:1], spacing[:-1]], np.r_[spacing[1:], spacing[-1:]]))
    segment = np.clip(np.searchsorted(s_raw, s, side="right") - 1, 0, len(spacing) - 1)
    return np.maximum(floor, SPACING_FRACTION * wide[segment])


def _noise_sigma(raw: np.ndarray) -> float:
    """Robust per-coordinate noise of the raw points (unit), from third differences.

    The normal component of ``p_{i+2} - 3 p_{i+1} + 3 p_i - p_{i-1}`` cancels a
    smooth curve's curvature to first order and spacing changes (tangential),
    and has variance ``20 sigma^2`` for white noise; its median absolute value
    over ``0.6745 sqrt(20)`` is therefore sigma, with outliers ignored.
    """
    if len(raw) < 6:
        return 0.0
    third = raw[3:] - 3.0 * raw[2:-1] + 3.0 * raw[1:-2] - raw[:-3]
    chord = raw[3:] - raw[:-3]
    norm = np.hypot(chord[:, 0], chord[:, 1])
    ok = norm > 0.0
    normal = (chord[ok, 0] * third[ok, 1] - chord[ok, 1] * third[ok, 0]) / norm[ok]
    if normal.size == 0:
        return 0.0
    return float(np.median(np.abs(normal))) / (0.6745 * math.sqrt(20.0))


def _local_cubic(s: np.ndarray, xy: np.ndarray, h: np.ndarray, ds: float):
    """Gaussian-weighted local cubic fit at every sample: position, first and second derivative.

    Parameters
    ----------
    s : ndarray, shape (m,), evenly spaced by ``ds``
    xy : ndarray, shape (m, 2)
    h : ndarray, shape (m,), bandwidth per sample (unit)

    Returns
    -------
    (position (m, 2), d/ds (m, 2), d2/ds2 (m, 2))
    """
    m = len(s)
    half = max(3, int(math.ceil(WINDOW_SIGMAS * float(h.max()) / ds)))
    offsets = np.arange(-half, half + 1)
    index = np.arange(m)[:, None] + offsets[None, :]
    inside = (index >= 0) & (index < m)
    index = np.clip(index, 0, m - 1)
    u = (s[index] - s[:, None]) / h[:, None]
    w = np.exp(-0.5 * u * u) * inside
    # the Gram matrix of [1, u, u^2, u^3] only needs the moments of u^0..u^6
    moments = np.empty((m, 7))
    weighted = np.empty((m, 4, index.shape[1]))
    term = w
    for k in range(7):
        moments[:, k] = term.sum(axis=1)
        if k < 4:
            weighted[:, k, :] = term
        term = term * u
    gram = moments[:, np.add.outer(np.arange(4), np.arange(4))]
    rhs = weighted @ xy[index]
    gram += np.eye(4) * (1e-12 * moments[:, :1, None])
    beta = np.linalg.solve(gram, rhs)
    return beta[:, 0, :], beta[:, 1, :] / h[:, None], 2.0 * beta[:, 2, :] / (h * h)[:, None]


def prepare_stroke(points, *, noise_px: float = NOISE_FLOOR_PX, samples: int | None = None) -> PreparedStroke:
    """Smooth a raw stroke into an evenly sampled curve with angles and curvatures.

    Parameters
    ----------
    points : array-like, shape (n, 2)
        Pointer samples in order (unit, e.g. px).
    noise_px : float
        Smallest smoothing bandwidth (unit); see :data:`NOISE_FLOOR_PX`.
    samples : int, optional
        Number of output samples; default: about two per bandwidth.

    Returns
    -------
    PreparedStroke

    Raises
    ------
    SolverInputError
        For the bad input listed in :func:`validate_points`.
    """
    raw = validate_points(points)
    s_raw = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(raw, axis=0).T))))
    length = float(s_raw[-1])
    fine_count = int(min(MAX_FINE_SAMPLES, max(16, math.ceil(2.0 * length / noise_px) + 1)))
    s = np.linspace(0.0, length, fine_count)
    ds = float(s[1] - s[0])
    xy = np.stack([np.interp(s, s_raw, raw[:, k]) for k in range(2)], axis=-1)
    floor = max(noise_px, 2.0 * ds)
    noise_h = min(NOISE_SIGMAS * _noise_sigma(raw), NOISE_CAP * floor)
    h = np.maximum(_local_bandwidth(s_raw, s, floor), noise_h)
    # very sparse strokes (two points far apart) would ask for huge windows: cap them
    h = np.minimum(h, MAX_HALF_WINDOW * ds / WINDOW_SIGMAS)
    position, d1, d2 = _local_cubic(s, xy, h, ds)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    speed = np.maximum(speed, 1e-9 * max(1.0, float(speed.max())))
    angles = np.unwrap(np.arctan2(d1[:, 1], d1[:, 0]))
    curvatures = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
    # arclength of the smooth curve itself: its speed against the raw parameter
    arc = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * ds)))
    count = fine_count if samples is None else int(samples)
    t = np.linspace(0.0, float(arc[-1]), count)
    return PreparedStroke(
        raw=raw,
        arclengths=t,
        points=np.stack([np.interp(t, arc, position[:, k]) for k in range(2)], axis=-1),
        angles=np.interp(t, arc, angles),
        curvatures=np.interp(t, arc, curvatures),
        bandwidth=float(h.max()),
    )
