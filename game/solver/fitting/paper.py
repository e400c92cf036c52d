"""The paper's reconstruction (section 5): a start the fit always tries, and the benchmark's baseline.

Section 5 of "Stable Inverse Dynamic Curves" (Derouet-Jourdan, Bertails-Descoubes,
Thollot, ACM TOG 2010):

1. segmentation by the dynamic program ``M(i, m) = min_k M(k, m-1) + E_fit(k, i)``
   with ``E_fit`` the least-squares misfit of a constant to the sample
   curvatures and the short-piece term ``exp(-l / L)``
   (:func:`~game.solver.fitting.segment.paper_costs`);
2. floating tangents by Lemma 5.1: ``p'_{k+1} = p'_k + alpha_k d_k`` with
   ``d_k = rot90(t_{k+1}) - rot90(t_k)``, and ``(p'_0, alpha)`` minimizing
   ``sum_i |p'_i - p_i|^2`` over all N+1 gates, unconstrained (eq. 4);
3. each arc is the circle arc from ``p'_k`` with tangent ``t_k`` through
   ``p'_{k+1}``. Where ``alpha_k`` has the wrong sign the chord points
   backwards and that arc goes the long way round: the loops of the paper's
   Figure 5, reproduced on purpose.

Only what the paper leaves open is decided here: it gets the same prepared
stroke as ours (its Potrace spline is not available), its curvatures are made
dimensionless by the total length (see :func:`paper_costs`), ``alpha`` is the
minimum-norm solution when a ``d_k`` vanishes (a straight piece, where the
paper's system is singular), and an arc with a zero chord gets a length of
``1e-9 L`` so that it is still a valid curve. Its start floats (``p'_0``).

The fit refines this curve, moved to the stroke's first point, as one of its
starts: a refinement only lowers the fit's objective, so the fit is never
worse than the paper's answer by that objective.
"""

from __future__ import annotations

import math

import numpy as np

from ..curve import ArcCurve
from .segment import paper_costs, segment
from .stroke import PreparedStroke

#: Length given to an arc whose chord vanished (fraction of L).
DEGENERATE_LENGTH = 1e-9


def lemma_tangents(gate_points: np.ndarray, gate_angles: np.ndarray) -> tuple[complex, np.ndarray]:
    """Least-squares floating tangents of eq. (4): ``p'_0`` and the gate positions ``p'``.

    Parameters
    ----------
    gate_points : ndarray, shape (N+1, 2)
    gate_angles : ndarray, shape (N+1,)

    Returns
    -------
    (complex start ``p'_0``, complex ndarray (N+1,) of the new gates ``p'_i``)
    """
    t = np.exp(1j * gate_angles)
    d = 1j * t[1:] - 1j * t[:-1]
    n = len(d)
    p = gate_points[:, 0] + 1j * gate_points[:, 1]
    # unknowns (p'_0x, p'_0y, alpha_0..alpha_{N-1}); row i is gate i
    design = np.zeros((n + 1, n + 2), dtype=complex)
    design[:, 0] = 1.0
    design[:, 1] = 1j
    design[:, 2:] = np.tril(np.ones((n + 1, n)), k=-1) * d[None, :]
    real = np.vstack((design.real, design.imag))
    solution = np.linalg.lstsq(real, np.concatenate((p.real, p.imag)), rcond=None)[0]
    start = complex(solution[0], solution[1])
    return start, start + np.concatenate(([0.0], np.cumsum(solution[2:] * d)))


def arcs_through(new_gates: np.ndarray, gate_angles: np.ndarray, total_length: float) -> ArcCurve:
    """The G1 chain of arcs, each leaving ``p'_k`` along ``t_k`` and passing through ``p'_{k+1}``.

    The arc's turning is twice the angle from the tangent to the chord, wrapped
    to (-pi, pi]: a backward chord gives a turning near +-2 pi, a loop.
    """
    chord = np.diff(new_gates)
    size = np.abs(chord)
    direction = np.angle(chord)
    degenerate = size <= DEGENERATE_LENGTH * total_length
    curvatures, lengths = np.zeros(len(chord)), np.full(len(chord), DEGENERATE_LENGTH * total_length)
    # the tangent at each gate is the previous one turned by twice the tangent-chord angle: a
    # running sum, but the wrap of each angle depends on the tangent before it (a loop on floats)
    angle = float(gate_angles[0])
    for k in np.flatnonzero(~degenerate).tolist():
        beta = (float(direction[k]) - angle + math.pi) % (2.0 * math.pi) - math.pi
        # an exactly backward chord would be a full circle of infinite radius
        beta = min(max(beta, -math.pi + 1e-9), math.pi - 1e-9)
        length = float(size[k]) if beta == 0.0 else float(size[k]) * beta / math.sin(beta)
        lengths[k] = length
        curvatures[k] = 2.0 * beta / length
        angle += 2.0 * beta
    origin = np.array([new_gates[0].real, new_gates[0].imag])
    return ArcCurve(origin, float(gate_angles[0]), curvatures, lengths)


def paper_reconstruction(prepared: PreparedStroke, n_arcs: int, samples: int) -> ArcCurve:
    """The paper's DP segmentation plus Lemma 5.1 floating tangents, without refinement.

    Parameters
    ----------
    prepared : PreparedStroke
    n_arcs : int, already checked against the stroke's capacity
    samples : int
        Samples of the curvature profile for the dynamic program (at least ``3 N + 1``).

    Returns
    -------
    ArcCurve of N arcs; its origin is the floating ``p'_0``, not the stroke's start.
    """
    s, smooth, angles, curvatures = prepared.resampled(samples)
    return paper_curve(smooth, angles, segment(paper_costs(curvatures, s), n_arcs), prepared.length)


def paper_curve(points: np.ndarray, angles: np.ndarray, gates: np.ndarray, total_length: float) -> ArcCurve:
    """Steps 2 and 3 on given gates: Lemma 5.1 floating tangents, then the arcs through them.

    Parameters
    ----------
    points : ndarray, shape (m, 2), and angles : ndarray, shape (m,)
        The smooth stroke's samples and their unwrapped tangent angles.
    gates : ndarray of int, shape (N+1,)
        The paper's segmentation of those samples.
    total_length : float
        The stroke's length (unit), for degenerate arcs.
    """
    _, new_gates = lemma_tangents(points[gates], angles[gates])
    return arcs_through(new_gates, angles[gates], total_length)
