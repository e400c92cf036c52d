"""Stroke fits, remembered: the rope maker asks here before it fits a stroke again.

:func:`game.solver.fit_arcs` is a pure function of the exact values of its
points and of N, so a remembered fit is the fit: a rope made from one is, bit
for bit, the rope made from a fresh fit, and a replay cannot tell. The game
previews every stroke before the player confirms it (fitted in a worker
process by :mod:`game.app.background_fit`, which hands its results to
:func:`remember`), so the tick that makes the rope finds the fit here instead
of spending 5 to 15 ms on it. Keys are the points' shape and bytes and N;
the last :data:`MEMORY` fits are kept.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from game.solver.curve import ArcCurve

MEMORY = 32
"""Fits kept (the least recently used goes first)."""

_FITS: OrderedDict = OrderedDict()


def key(points, n_arcs: int) -> tuple:
    """What a fit is remembered by: the points' shape and exact bytes, and N."""
    points = np.ascontiguousarray(points, dtype=float)
    return points.shape, points.tobytes(), int(n_arcs)


def known(points, n_arcs: int) -> bool:
    """Whether the fit of ``points`` (P, 2) with ``n_arcs`` arcs is remembered."""
    return key(points, n_arcs) in _FITS


def _store(fit_key: tuple, curve: ArcCurve) -> None:
    _FITS[fit_key] = curve
    _FITS.move_to_end(fit_key)
    while len(_FITS) > MEMORY:
        _FITS.popitem(last=False)


def remember(points, n_arcs: int, curve: ArcCurve) -> None:
    """Keep ``curve`` as the fit of ``points`` with ``n_arcs`` arcs.

    Only for what :func:`game.solver.fit_arcs` itself returned for exactly
    these inputs (in this process or in a worker running the same code).
    """
    _store(key(points, n_arcs), curve)


def fit(points, n_arcs: int) -> ArcCurve:
    """:func:`game.solver.fit_arcs` of ``points`` (P, 2), remembered.

    Raises
    ------
    SolverInputError
        As ``fit_arcs`` (a refused fit is not remembered).
    """
    fit_key = key(points, n_arcs)
    curve = _FITS.get(fit_key)
    if curve is None:
        from game.solver import fit_arcs

        curve = fit_arcs(points, n_arcs)
    _store(fit_key, curve)
    return curve


def forget() -> None:
    """Drop every remembered fit (for tests that time or count fits)."""
    _FITS.clear()
