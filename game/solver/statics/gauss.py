"""Gauss-Legendre nodes per element: how many a rope's curvatures need, and the unit rule.

The rod's integrals (:mod:`game.solver.statics.rod`) are weighted sums over
Gauss-Legendre nodes placed on every element, exact to round-off once the node
count suits the curvatures (:func:`nodes_needed`). The node-level kinematics
that the tests check the closed forms against live in
``tests/solver/node_kinematics.py``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


# Gauss-Legendre nodes per element against the largest half turn
# omega = |kappa| l / 2 of an element: calibrated so that the mass matrix and
# the gravity gradient and Hessian agree with a 90-node reference to the
# round-off floor of their entries (about 1e-14 relative; one more node than
# the measured need). tests/solver/test_kinematics.py checks the table.
_NODES_BY_HALF_TURN = (
    (0.5, 7), (1.0, 8), (2.0, 10), (3.2, 12), (4.8, 13), (6.4, 14), (9.5, 17), (12.6, 19), (16.0, 22), (20.0, 24),
)
_MAX_NODES = 64


def nodes_needed(curvatures: np.ndarray, lengths: np.ndarray) -> int:
    """Gauss nodes per element for round-off accuracy on these elements.

    Parameters
    ----------
    curvatures, lengths : ndarray, shape (..., N)

    Returns
    -------
    int
        Nodes per element, the same for every element and rope given (so
        ropes batch together); grows with the largest turning of an element.
    """
    omega = float(np.max(np.abs(curvatures) * lengths)) / 2.0
    for limit, nodes in _NODES_BY_HALF_TURN:
        if omega <= limit:
            return nodes
    return min(_MAX_NODES, int(np.ceil(omega + 5.0)))


@lru_cache(maxsize=None)
def gauss_unit(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on ``[0, 1]``, each shape (Q,), read-only."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


