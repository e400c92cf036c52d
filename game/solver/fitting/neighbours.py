"""A fit at one N as a start at another: split the longest arcs, or merge the most alike neighbours.

While the player scrolls N, the fit at N should never be worse than the one
at N - 1: with the N - 1 curve's longest arc split in two halves, the same
curve has N arcs, and a refinement from there can only lower the objective.
Going down, the N + 1 curve with its two most alike neighbouring arcs merged
(one arc of their total length and total turning) is close to it, and often a
better start than a fresh segmentation. Both change the arc count one at a
time until the wanted count is reached.
"""

from __future__ import annotations

import numpy as np

from ..curve import ArcCurve


def split_longest(curve: ArcCurve, n_arcs: int) -> ArcCurve:
    """The same curve with ``n_arcs >= curve.n_arcs`` arcs: the longest arc halved, repeatedly.

    Parameters
    ----------
    curve : ArcCurve
    n_arcs : int, at least ``curve.n_arcs``

    Returns
    -------
    ArcCurve with the same origin, start angle and points, ``n_arcs`` arcs.
    """
    curvatures, lengths = list(curve.curvatures), list(curve.lengths)
    while len(lengths) < n_arcs:
        k = int(np.argmax(lengths))
        half = 0.5 * lengths[k]
        lengths[k : k + 1] = [half, half]
        curvatures[k : k + 1] = [curvatures[k], curvatures[k]]
    return ArcCurve(curve.origin, curve.theta0, curvatures, lengths)


def merge_alike(curve: ArcCurve, n_arcs: int) -> ArcCurve:
    """A curve of ``1 <= n_arcs <= curve.n_arcs`` arcs: the most alike neighbours merged, repeatedly.

    Two neighbours ``i, i+1`` are alike when merging them moves the curve
    little: about ``|kappa_i - kappa_{i+1}| l_i l_{i+1}`` (the turning one of
    them gains or loses, times the lever of the other). The merged arc keeps
    their total length and total turning, so the curve after it keeps its
    direction.

    Returns
    -------
    ArcCurve with the same origin and start angle, ``n_arcs`` arcs.
    """
    kappa, lengths = np.array(curve.curvatures), np.array(curve.lengths)
    while len(lengths) > n_arcs:
        change = np.abs(np.diff(kappa)) * lengths[:-1] * lengths[1:]
        k = int(np.argmin(change))
        total = lengths[k] + lengths[k + 1]
        turning = kappa[k] * lengths[k] + kappa[k + 1] * lengths[k + 1]
        kappa = np.concatenate((kappa[:k], [turning / total], kappa[k + 2 :]))
        lengths = np.concatenate((lengths[:k], [total], lengths[k + 2 :]))
    return ArcCurve(curve.origin, curve.theta0, kappa, lengths)


def adapted(curve: ArcCurve, n_arcs: int) -> ArcCurve:
    """``curve`` brought to ``n_arcs`` arcs by :func:`split_longest` or :func:`merge_alike`."""
    if curve.n_arcs <= n_arcs:
        return split_longest(curve, n_arcs)
    return merge_alike(curve, n_arcs)


def moved_gate(curve: ArcCurve, misfits: np.ndarray, rank: int = 0) -> ArcCurve:
    """``curve`` with one gate moved: its most alike neighbours merged, its worst other arc split in halves.

    A refinement cannot carry a gate across a long arc: when the segmentation
    spends two gates on one curvature jump of the stroke (on the smoother's
    ramp) and none on a small jump elsewhere, the fit keeps two arcs on one
    circle and one arc across the small jump. Merging the alike pair (as in
    :func:`merge_alike`) frees a gate; the arc with the largest misfit, other
    than the merged one, takes it at its middle. The arc count stays.

    Parameters
    ----------
    curve : ArcCurve with at least 2 arcs
    misfits : ndarray, shape (N,)
        Each arc's misfit to the stroke (any monotone measure; see
        :func:`~game.solver.fitting.refine.arc_misfits`).

    Returns
    -------
    ArcCurve with the same origin, start angle, total length, total turning and arc count.
    """
    kappa, lengths = np.array(curve.curvatures), np.array(curve.lengths)
    k = int(np.argsort(np.abs(np.diff(kappa)) * lengths[:-1] * lengths[1:], kind="stable")[rank])
    total = lengths[k] + lengths[k + 1]
    turning = kappa[k] * lengths[k] + kappa[k + 1] * lengths[k + 1]
    kappa = np.concatenate((kappa[:k], [turning / total], kappa[k + 2 :]))
    lengths = np.concatenate((lengths[:k], [total], lengths[k + 2 :]))
    others = np.concatenate((misfits[:k], [-np.inf], misfits[k + 2 :]))
    j = int(np.argmax(others))
    kappa = np.concatenate((kappa[: j + 1], kappa[j:]))
    lengths = np.concatenate((lengths[:j], [0.5 * lengths[j]] * 2, lengths[j + 1 :]))
    return ArcCurve(curve.origin, curve.theta0, kappa, lengths)
