"""The stroke the player is drawing, and its fit preview before it becomes a rope.

States: empty, drawing (the mouse is down, points are collected), preview
(the stroke is fitted with ``n_arcs`` arcs, which the player may change
with the mouse wheel or +/- and see at once). Confirming (Enter or a right
click) hands a :class:`game.sim.input.Stroke` to the world; a new left
press or Backspace discards the preview. Fits are cached per N, so going
back and forth over N costs nothing. With a ``ready`` check (the play scene
passes one that fits in a worker process) a fit that is not ready yet gives
a pending preview; confirming it makes the fit at once.

Points are world pixels (y up); the camera converts the mouse before they
arrive here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from game.sim.input import Stroke
from game.solver import SolverInputError
from game.solver.curve import ArcCurve

MIN_SPACING = 1.5
ERROR_SAMPLES = 200


@dataclass(frozen=True)
class Preview:
    """A fitted stroke ready to confirm.

    Attributes
    ----------
    curve : ArcCurve or None
        The fit with ``n_arcs`` arcs; None when the stroke cannot be fitted.
    n_arcs : int
    error : float
        Largest distance from a stroke point to the fitted curve (world px),
        the stroke moved onto the curve's start (the anchor).
    suggested : int
        The smallest N the solver suggests for this stroke.
    problem : str or None
        Why the stroke cannot become a rope, for the screen.
    rod : object or None
        The stable rod the world would make (``ei``, ``ei_min_exact``), when known.
    attached : bool or None
        Whether the rope would end in the character's hand, when known.
    pending : bool
        The fit is still being made (no curve yet, nothing wrong).
    """

    curve: ArcCurve | None
    n_arcs: int
    error: float
    suggested: int
    problem: str | None = None
    rod: object = None
    attached: bool | None = None
    pending: bool = False


#: ``fitter(points (k, 2), n_arcs) -> (curve, rod or None, attached or None)``; raises
#: ValueError with a message for the player when the stroke cannot become a rope
Fitter = Callable[[np.ndarray, int], tuple]


def plain_fitter(points: np.ndarray, n_arcs: int) -> tuple:
    """Only the geometric fit (:func:`game.solver.fit_arcs`), no rope."""
    from game.solver import fit_arcs

    return fit_arcs(points, n_arcs), None, None


def fit_error(curve: ArcCurve, points: np.ndarray) -> float:
    """Largest distance (world px) from any of ``points`` (k, 2) to the curve.

    The curve is sampled densely into a polyline and the distance of each
    point to its nearest segment is exact; the sampling error is below
    ``L^2 max|kappa| / (8 (ERROR_SAMPLES - 1)^2)`` (the sagitta of one segment), far under a
    pixel for game ropes (0.003 px for a half circle of radius 100 px).
    """
    polyline = curve.sample(ERROR_SAMPLES)
    vertices = polyline[:, 0] + 1j * polyline[:, 1]
    a = vertices[:-1]
    ab = vertices[1:] - a
    ab2 = np.maximum(ab.real * ab.real + ab.imag * ab.imag, 1e-300)
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    # (points, segments) in complex arithmetic: the foot on each segment, clipped to it
    offset = (p[:, 0] + 1j * p[:, 1])[:, None] - a
    t = np.clip((offset * np.conj(ab)).real / ab2, 0.0, 1.0)
    return float(np.abs(offset - t * ab).min(axis=1).max())


class StrokeDraft:
    """The player's stroke from the first press to the confirmation.

    Parameters
    ----------
    min_arcs, max_arcs, default_arcs : int
        The level's allowed range of N and the starting value.
    fitter : Fitter
        Turns points and N into the curve to preview (the world's rope maker in play).
    ready : callable (points (P, 2), N) -> bool, optional
        Whether ``fitter`` would answer at once; while it says no, the
        preview at that N is pending (asked again every time it is read).
    """

    def __init__(self, min_arcs: int, max_arcs: int, default_arcs: int, fitter: Fitter = plain_fitter,
                 ready: Callable[[np.ndarray, int], bool] | None = None) -> None:
        self.fitter = fitter
        self.ready = ready
        self.min_arcs = int(min_arcs)
        self.max_arcs = int(max_arcs)
        self.n_arcs = min(max(int(default_arcs), self.min_arcs), self.max_arcs)
        self.points: list[tuple[float, float]] = []
        self.state = "empty"
        self._fits: dict[int, Preview] = {}
        self._suggested: int | None = None

    # ----------------------------------------------------------- drawing
    def begin(self, point) -> None:
        """Start a new stroke at ``point`` (discards any preview)."""
        self.points = [(float(point[0]), float(point[1]))]
        self.state = "drawing"
        self._fits.clear()
        self._suggested = None

    def extend(self, point) -> None:
        """Add a point while drawing; points closer than MIN_SPACING to the last are skipped."""
        if self.state != "drawing":
            return
        x, y = float(point[0]), float(point[1])
        if not (math.isfinite(x) and math.isfinite(y)):
            return
        last = self.points[-1]
        if math.hypot(x - last[0], y - last[1]) >= MIN_SPACING:
            self.points.append((x, y))

    def finish(self) -> Preview | None:
        """The mouse was released: fit the stroke (preview state); None for a click without drag."""
        if self.state != "drawing":
            return None
        if len(self.points) < 3:
            self.discard()
            return None
        self.state = "preview"
        return self.preview

    def discard(self) -> None:
        """Forget the stroke."""
        self.points = []
        self.state = "empty"
        self._fits.clear()
        self._suggested = None

    # ----------------------------------------------------------- preview
    def change_arcs(self, delta: int) -> None:
        """Change N by ``delta`` within the level's range (the preview refits at once)."""
        self.n_arcs = min(max(self.n_arcs + int(delta), self.min_arcs), self.max_arcs)

    @property
    def suggested(self) -> int:
        """The solver's suggested minimum N, clamped to the level's range."""
        if self._suggested is None:
            from game.solver.fitting.fit import suggest_min_arcs

            try:
                value = int(suggest_min_arcs(np.asarray(self.points)))
            except SolverInputError:
                value = self.min_arcs
            self._suggested = min(max(value, self.min_arcs), self.max_arcs)
        return self._suggested

    @property
    def preview(self) -> Preview | None:
        """The fit at the current N (cached); None unless in the preview state."""
        if self.state != "preview":
            return None
        if self.n_arcs not in self._fits:
            if self.ready is not None and not self.ready(np.asarray(self.points, dtype=float), self.n_arcs):
                return Preview(None, self.n_arcs, math.inf, self.suggested, pending=True)
            self._fits[self.n_arcs] = self._fit(self.n_arcs)
        return self._fits[self.n_arcs]

    def _fit(self, n_arcs: int) -> Preview:
        points = np.asarray(self.points, dtype=float)
        try:
            curve, rod, attached = self.fitter(points, n_arcs)
        except ValueError as error:
            return Preview(None, n_arcs, math.inf, self.suggested, str(error))
        # the world moves the fit onto the anchor; measure the fit itself, not that shift
        error = fit_error(curve, points + (curve.origin - points[0]))
        if not math.isfinite(error):
            return Preview(None, n_arcs, math.inf, self.suggested, "the fit came out invalid; draw again")
        return Preview(curve, n_arcs, error, self.suggested, None, rod, attached)

    def confirm(self) -> Stroke | None:
        """The stroke for the world (and back to empty), or None when there is nothing to confirm.

        A pending preview is fitted here and now: the player asked for the
        rope, so the answer is worth one slow frame (never a lost key press).
        """
        if self.state == "preview" and self.n_arcs not in self._fits:
            self._fits[self.n_arcs] = self._fit(self.n_arcs)
        preview = self.preview
        if preview is None or preview.curve is None:
            return None
        stroke = Stroke(tuple(self.points), self.n_arcs)
        self.discard()
        return stroke
