"""Discrete Frechet distance (Eiter and Mannila 1994), iterative and vectorized.

The coupling distance ``c(i, j) = max(d(i, j), min(c(i-1, j), c(i-1, j-1), c(i, j-1)))``
depends only on the two previous anti-diagonals ``i + j = k - 1, k - 2``, so
the table is swept one anti-diagonal at a time with numpy: n + m - 1 vector
steps, O(n m) work, O(n + m) memory beyond the distance matrix, and no
recursion (the textbook recursive form overflows Python's stack near 1000
points).
"""

from __future__ import annotations

import numpy as np

from game.solver.errors import SolverInputError


def _as_polyline(points, name: str) -> np.ndarray:
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or array.shape[0] < 1 or array.shape[1] < 1:
        raise SolverInputError(f"{name} must be a non-empty (n, d) array of points")
    if not np.all(np.isfinite(array)):
        raise SolverInputError(f"{name} has a NaN or infinite coordinate")
    return array


def discrete_frechet(p, q) -> float:
    """Discrete Frechet distance between two point sequences.

    Parameters
    ----------
    p : array-like, shape (n, d)
    q : array-like, shape (m, d), same d

    Returns
    -------
    float, in the points' unit: the smallest over monotone couplings of both
    sequences, from first to last points, of the largest coupled distance.
    """
    p = _as_polyline(p, "first curve")
    q = _as_polyline(q, "second curve")
    if p.shape[1] != q.shape[1]:
        raise SolverInputError("both curves must have the same dimension")
    n, m = len(p), len(q)
    d = np.sqrt(((p[:, None, :] - q[None, :, :]) ** 2).sum(axis=-1))
    # index 0 is a sentinel for i = -1, so row i lives at i + 1
    before_last = np.full(n + 1, np.inf)
    last = np.full(n + 1, np.inf)
    last[1] = d[0, 0]
    for k in range(1, n + m - 1):
        lo, hi = max(0, k - m + 1), min(n - 1, k)
        i = np.arange(lo, hi + 1)
        reach = np.minimum(np.minimum(last[i], last[i + 1]), before_last[i])
        current = np.full(n + 1, np.inf)
        current[i + 1] = np.maximum(d[i, k - i], reach)
        before_last, last = last, current
    return float(last[n])
