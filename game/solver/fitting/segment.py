"""Segmentation of a curvature profile into exactly N constant pieces (dynamic programming).

Paper section 5.1 (after Pei and Horng 1996): with ``c_0 .. c_{m-1}`` the
curvature at samples evenly spaced in arclength, the best split of samples
``0..i`` into ``p`` pieces is

    M(i, p) = min_{k < i} M(k, p-1) + E(k, i),

where a piece ``k..i`` (both ends included, neighbours share their gate
sample) costs its least-squares misfit to a constant plus a penalty on short
pieces. Prefix sums of ``c`` and ``c^2`` give every ``E(k, i)`` at once as an
``(m, m)`` matrix; each layer ``p`` is then one broadcast add and one
``argmin`` over ``k``: O(m^2 N) work in N numpy calls, no Python double loop.

Two cost matrices are provided:

- :func:`paper_costs`: the paper's ``E_fit + exp(-l/L)``, with the curvature
  made dimensionless as ``c * L`` (the paper does not state its units; in
  pixels the penalty would swamp the fit and the split would ignore shape).
- :func:`ours_costs`: the misfit integrated over arclength (``ds``-weighted,
  so it does not depend on the sampling) and the short-piece penalty scaled
  by the curve's own curvature variance and by N, so one setting works for
  any stroke and any N: ``penalty * var * exp(-l N / L)``.
"""

from __future__ import annotations

import numpy as np

from ..errors import SolverInputError

#: Weight of the short-piece penalty in :func:`ours_costs`.
SHORT_PIECE_PENALTY = 0.05


def _lags(m: int) -> np.ndarray:
    """``i - k`` for row k and column i, shape (m, m): a read-only view, no (m, m) computation."""
    lag = np.arange(-(m - 1), m)
    return np.lib.stride_tricks.sliding_window_view(lag, m)[::-1]


def _misfits(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``sum_{k..i} (c - mean)^2`` for every pair ``k <= i`` and the sample counts, both (m, m)."""
    s1 = np.concatenate(([0.0], np.cumsum(c)))
    s2 = np.concatenate(([0.0], np.cumsum(c * c)))
    count = _lags(len(c)) + 1
    sum1 = np.subtract.outer(s1[:-1], s1[1:])
    with np.errstate(divide="ignore", invalid="ignore"):
        misfit = np.subtract.outer(s2[1:], s2[:-1]).T
        misfit -= sum1 * sum1 / count
    return np.maximum(misfit, 0.0, out=misfit), count


def curvature_misfits(curvatures: np.ndarray, arclengths: np.ndarray) -> np.ndarray:
    """``sum_{k..i} (c L - mean)^2`` for every piece ``k <= i``, shape (m, m): what both cost matrices start from.

    Computed once, it can be passed to :func:`paper_costs` and :func:`ours_costs`
    (as ``misfit``) when one stroke is segmented several ways.
    """
    return _misfits(np.asarray(curvatures, dtype=float) * float(arclengths[-1]))[0]


def paper_costs(curvatures: np.ndarray, arclengths: np.ndarray, misfit: np.ndarray | None = None) -> np.ndarray:
    """The paper's piece cost ``E_fit(k, i) + exp(-l_ki / L)``, shape (m, m), row k, column i.

    ``misfit``: :func:`curvature_misfits` of the same profile, if already computed.
    """
    length = float(arclengths[-1])
    if misfit is None:
        misfit = curvature_misfits(curvatures, arclengths)
    # evenly spaced samples: exp(-l / L) depends on i - k only, a Toeplitz view of one row
    m = len(arclengths)
    lag = np.arange(-(m - 1), m) * (length / (m - 1))
    return misfit + np.lib.stride_tricks.sliding_window_view(np.exp(-lag / length), m)[::-1]


def ours_costs(curvatures: np.ndarray, arclengths: np.ndarray, n_pieces: int,
               penalty: float = SHORT_PIECE_PENALTY, margin: int = 0,
               misfit: np.ndarray | None = None) -> np.ndarray:
    """Arclength-weighted misfit plus a scaled short-piece penalty, shape (m, m).

    The misfit is ``int (c L - mean)^2 ds / L`` over the piece (dimensionless),
    leaving out ``margin`` samples at either end if asked: the smoother turns a
    jump of the curvature into a ramp about a bandwidth wide, and a piece that
    has to fit the ramp of a large jump may rather spend a gate on the ramp
    (two gates around an inflection) than on a small jump elsewhere. The
    penalty is ``penalty * V * exp(-l N / L)`` with ``V`` the misfit of the
    whole curve as a single piece, so the balance does not change with the
    stroke's size, its sampling or N. ``misfit``: :func:`curvature_misfits` of
    the same profile, if already computed.
    """
    length = float(arclengths[-1])
    ds = length / (len(arclengths) - 1)
    if misfit is None:
        misfit = curvature_misfits(curvatures, arclengths)
    misfit = misfit * (ds / length)
    scale = max(float(misfit[0, -1]), 1e-12)
    m = len(arclengths)
    margin = min(int(margin), (m - 1) // 4)
    if margin > 0:
        # the misfit of k..i becomes that of k+margin..i-margin (nothing for pieces shorter than that)
        inner = np.zeros_like(misfit)
        inner[: m - margin, margin:] = misfit[margin:, : m - margin]
        inner[_lags(m) < 2 * margin] = 0.0
        misfit = inner
    # evenly spaced samples: the penalty depends on |i - k| only, a Toeplitz view of one row
    shape = penalty * scale * np.exp(-np.abs(np.arange(-(m - 1), m)) * ds * n_pieces / length)
    return misfit + np.lib.stride_tricks.sliding_window_view(shape, m)[::-1]


def segment(costs: np.ndarray, n_pieces: int) -> np.ndarray:
    """Gate sample indices of the cheapest split into exactly ``n_pieces`` pieces.

    Parameters
    ----------
    costs : ndarray, shape (m, m), or (B, m, m) for B splits of one sampling at once
        ``costs[k, i]``: cost of one piece from sample k to sample i (k < i);
        entries with ``k >= i`` are ignored.
    n_pieces : int, 1 <= n_pieces <= m - 1

    Returns
    -------
    ndarray of int, shape (n_pieces + 1,), or (B, n_pieces + 1): 0 = g_0 < g_1 < ... < g_N = m - 1.
    """
    stack = np.asarray(costs)
    single = stack.ndim == 2
    if single:
        stack = stack[None]
    count, m = stack.shape[:2]
    if not 1 <= n_pieces <= m - 1:
        raise SolverInputError(f"cannot split {m} samples into {n_pieces} pieces")
    # row i holds the costs of the pieces ending at i: reductions run along contiguous memory;
    # B programs run in the same calls
    rows = np.arange(m)
    ending = np.where(rows[:, None] > rows[None, :], stack.transpose(0, 2, 1), np.inf)
    best = np.full((count, m), np.inf)
    best[:, 0] = 0.0
    choice = np.zeros((n_pieces, count, m), dtype=np.intp)
    # after `layer` + 1 pieces the end lies in layer + 1 .. m - n_pieces + layer (each piece
    # spans a sample at least), and the previous end one lower: a band of `width` rows and
    # columns per layer, not the whole (m, m) table
    width = m - n_pieces
    total = np.empty((count, width, width))
    flat = total.reshape(count * width, width)
    every = np.arange(count * width)
    for layer in range(n_pieces - 1):
        np.add(ending[:, layer + 1 : layer + 1 + width, layer : layer + width],
               best[:, None, layer : layer + width], out=total)
        local = np.argmin(total, axis=2)
        choice[layer, :, layer + 1 : layer + 1 + width] = local + layer
        best = np.full((count, m), np.inf)
        best[:, layer + 1 : layer + 1 + width] = flat[every, local.ravel()].reshape(count, width)
    # the last piece ends at the last sample: one row each
    choice[-1, :, -1] = np.argmin(ending[:, -1] + best, axis=1)
    gates = np.empty((count, n_pieces + 1), dtype=np.intp)
    gates[:, -1] = m - 1
    programs = np.arange(count)
    for layer in range(n_pieces - 1, -1, -1):
        gates[:, layer] = choice[layer, programs, gates[:, layer + 1]]
    return gates[0] if single else gates
