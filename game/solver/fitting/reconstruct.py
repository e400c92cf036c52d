"""Reconstruction by floating tangents, in the form linear in the arc lengths.

Given gates ``p_0 .. p_N`` on the smooth stroke and the tangent angles
``phi_0 .. phi_N`` there, the arcs interpolate the tangents exactly and the
gates in the least-squares sense (paper section 5.2). The paper writes each
chord as ``alpha_k d_k`` (Lemma 5.1), which is undefined for straight pieces
(``d_k = 0``) and lets ``alpha_k`` change sign, swapping gates and adding a
loop. Here each chord is written through its length ``l_k``:

    p'_{k+1} - p'_k = l_k * phi1(i Delta_k) * exp(i phi_k),

``phi1(z) = (e^z - 1)/z`` (so ``l sinc(Delta/2) e^{i(phi + Delta/2)}``), with
the turning ``Delta_k = phi_{k+1} - phi_k`` taken from the *unwrapped* tangent
angle, so a drawn loop keeps its winding and no loop can appear that was not
drawn. The problem is linear in ``l`` and bounded below by ``l_min > 0``: a
small bounded least-squares problem, solved exactly by an active-set method
(the bounds the unconstrained solution violates as the first guess, then
Lawson-Hanson should the guess not settle). A light pull towards the gate-to-gate arclengths of the
stroke makes the solution unique when chords are parallel (straight strokes).
The start ``p'_0`` is pinned to the stroke's first point: the rope hangs from
where the player began to draw.
"""

from __future__ import annotations

import numpy as np

from ..curve import ArcCurve

#: Weight of the pull towards the stroke's gate-to-gate arclengths (dimensionless).
LENGTH_PRIOR = 0.05
#: Corrections of the guessed active set in :func:`nonnegative_least_squares` before Lawson-Hanson takes over.
WARM_ROUNDS = 4


def nonnegative_least_squares(a: np.ndarray, b: np.ndarray, *, max_iter: int | None = None) -> np.ndarray:
    """``argmin ||a x - b||`` subject to ``x >= 0`` (warm-started active set, then Lawson and Hanson 1974).

    Parameters
    ----------
    a : ndarray, shape (r, n), full column rank
    b : ndarray, shape (r,)

    Returns
    -------
    ndarray, shape (n,), all >= 0.
    """
    n = a.shape[1]
    gram = a.T @ a
    rhs = a.T @ b
    x = np.linalg.solve(gram, rhs)
    if np.all(x >= 0.0):
        return x
    tol = 1e-12 * max(1.0, float(np.abs(rhs).max()))
    # usually only a few bounds bind: guess them from the unconstrained solution and correct
    # the guess by the optimality conditions; the unique optimum (full column rank) is then
    # found in two or three solves, where Lawson and Hanson free one variable per solve
    passive = x > 0.0
    for _ in range(WARM_ROUNDS):
        if not passive.any():
            break
        z = np.zeros(n)
        z[passive] = np.linalg.solve(gram[np.ix_(passive, passive)], rhs[passive])
        pushing = ~passive & (rhs - gram @ z > tol)
        if np.all(z[passive] > 0.0) and not pushing.any():
            return z
        passive = (passive & (z > 0.0)) | pushing
    passive = np.zeros(n, dtype=bool)
    x = np.zeros(n)
    for _ in range(max_iter or 3 * n + 10):
        w = rhs - gram @ x
        if passive.all() or np.max(np.where(passive, -np.inf, w)) <= tol:
            break
        passive[np.argmax(np.where(passive, -np.inf, w))] = True
        while True:
            z = np.zeros(n)
            z[passive] = np.linalg.solve(gram[np.ix_(passive, passive)], rhs[passive])
            if np.all(z[passive] > 0.0):
                x = z
                break
            blocking = passive & (z <= 0.0)
            step = np.min(x[blocking] / (x[blocking] - z[blocking]))
            x = x + step * (z - x)
            passive &= x > tol
            x[~passive] = 0.0
    return x


def chord_factors(angles: np.ndarray) -> np.ndarray:
    """Unit-length chord of each arc between consecutive gate angles, complex (N,)."""
    half = 0.5 * np.diff(angles)
    # phi1(i Delta) = sinc(Delta / 2) e^{i Delta / 2}; numpy's sinc is exact at 0
    return np.sinc(half / np.pi) * np.exp(1j * (angles[:-1] + half))


def floating_tangents(origin: np.ndarray, gate_points: np.ndarray, gate_angles: np.ndarray,
                      gate_arclengths: np.ndarray, *, min_length: float) -> ArcCurve:
    """The arcs through the gate tangents closest to the gate points: :func:`floating_lengths` as a curve.

    Returns
    -------
    ArcCurve with ``N`` arcs, ``theta0 = gate_angles[0]``, curvature ``Delta_k / l_k``.
    """
    lengths = floating_lengths(origin, gate_points, gate_angles, gate_arclengths, min_length=min_length)
    return ArcCurve(np.asarray(origin, dtype=float), float(gate_angles[0]), np.diff(gate_angles) / lengths, lengths)


def floating_lengths(origin: np.ndarray, gate_points: np.ndarray, gate_angles: np.ndarray,
                     gate_arclengths: np.ndarray, *, min_length: float) -> np.ndarray:
    """The arcs through the gate tangents closest to the gate points, lengths >= ``min_length``.

    Parameters
    ----------
    origin : ndarray, shape (2,)
        Start of the curve (pinned).
    gate_points : ndarray, shape (N+1, 2)
        Gates on the stroke; the first is replaced by ``origin``.
    gate_angles : ndarray, shape (N+1,)
        Unwrapped tangent angles at the gates (rad).
    gate_arclengths : ndarray, shape (N+1,)
        Arclength of each gate along the stroke (for the length prior).
    min_length : float
        Lower bound of every arc length (unit), > 0.

    Returns
    -------
    ndarray, shape (N,): the arc lengths, all >= ``min_length``.
    """
    chords = chord_factors(gate_angles)
    n = len(chords)
    z0 = complex(origin[0], origin[1])
    target = (gate_points[1:, 0] + 1j * gate_points[1:, 1]) - z0
    lower = np.tril(np.ones((n, n)))
    a = lower * chords[None, :]
    prior = np.diff(gate_arclengths)
    a_real = np.vstack((a.real, a.imag, LENGTH_PRIOR * np.eye(n)))
    b_real = np.concatenate((target.real, target.imag, LENGTH_PRIOR * prior))
    lengths = min_length + nonnegative_least_squares(a_real, b_real - a_real @ np.full(n, min_length))
    return np.maximum(lengths, min_length)
