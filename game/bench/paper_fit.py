"""The paper's fitting method exactly as published: the baseline to beat.

The method itself (DP segmentation, Lemma 5.1 floating tangents, arcs
through the new gates) is :mod:`game.solver.fitting.paper`, since the fit
refines it as one of its starts; here it is called from raw points as the
benchmark and the tests compare against it.
"""

from __future__ import annotations

from game.solver.curve import ArcCurve
from game.solver.fitting.fit import DP_SAMPLES, as_prepared, check_arcs
from game.solver.fitting.paper import paper_reconstruction


def paper_fit(points, n_arcs: int) -> ArcCurve:
    """The paper's DP segmentation plus Lemma 5.1 floating tangents, without refinement.

    Parameters
    ----------
    points : array-like, shape (n, 2), or PreparedStroke
    n_arcs : int, ``1 <= N <= fit.max_arcs(points)``

    Returns
    -------
    ArcCurve of N arcs; its origin is the floating ``p'_0``, not the stroke's start.
    """
    prepared = as_prepared(points)
    n = check_arcs(n_arcs, prepared)
    return paper_reconstruction(prepared, n, max(DP_SAMPLES, 3 * n + 1))
