"""Points along many arc curves at once (for drawing and picking), in one array operation.

Inside element i, ``r(s_i + u) = r_i + u sinc(kappa_i u / 2) exp(i (theta_i + kappa_i u / 2))``
(solver notes section 1), evaluated for B curves of N elements at
``per_arc`` evenly spaced points of every element plus the tip.
"""

from __future__ import annotations

import numpy as np


def sample_arcs(origin: np.ndarray, theta0: np.ndarray, curvatures: np.ndarray, lengths: np.ndarray,
                per_arc: int) -> np.ndarray:
    """Centre-line points of B curves.

    Parameters
    ----------
    origin : (B, 2) start points (px)
    theta0 : (B,) start tangent angles (rad)
    curvatures, lengths : (B, N) per element (1/px, px)
    per_arc : int >= 1, points per element (the element's start included)

    Returns
    -------
    ndarray, shape (B, N * per_arc + 1, 2)
    """
    kappa = np.asarray(curvatures, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    b, n = kappa.shape
    turn = kappa * lengths
    start = np.asarray(theta0, dtype=float)[:, None] + np.cumsum(turn, axis=1) - turn
    half = 0.5 * turn
    chord = lengths * np.sinc(half / np.pi) * np.exp(1j * (start + half))
    gates = np.cumsum(chord, axis=1) - chord
    u = lengths[:, :, None] * (np.arange(per_arc) / per_arc)
    half_u = 0.5 * kappa[:, :, None] * u
    inner = u * np.sinc(half_u / np.pi) * np.exp(1j * (start[:, :, None] + half_u))
    points = (gates[:, :, None] + inner).reshape(b, n * per_arc)
    r0 = origin[:, 0] + 1j * origin[:, 1]
    z = np.concatenate((points, (gates[:, -1] + chord[:, -1])[:, None]), axis=1) + r0[:, None]
    return np.stack((z.real, z.imag), axis=-1)
