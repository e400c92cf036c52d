"""A sketched stroke to a G1 curve of exactly N circular arcs.

Read in pipeline order: :mod:`.stroke` (smoothing, tangents, curvatures),
:mod:`.segment` (dynamic programming on the curvature), :mod:`.reconstruct`
(floating tangents), :mod:`.refine` (Levenberg-Marquardt against the whole
stroke) and :mod:`.fit` (the entry points :func:`~.fit.fit_arcs`,
:func:`~.fit.fit_stroke`, :func:`~.fit.suggest_min_arcs`). The paper's own
method, the stroke corpus and the Frechet distance are benchmark tools and
live in :mod:`game.bench`.
"""
