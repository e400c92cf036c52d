"""A stroke on or near a body's outline becomes a strand clamped to that body.

The stroke must start within :data:`SNAP_RADIUS` of a body's outline (inside or
outside). The clamp point is the outline point nearest to the stroke's start;
the stroke points still inside the body are dropped and the rest is
translated onto the clamp point, so the curve of exactly ``n_arcs`` arcs from
:func:`game.solver.fit_arcs` starts there at the stroke's starting tangent
(smoothed by the fit), which becomes the clamp angle in the body's frame. The
stable rod comes from :func:`game.solver.rest_rod` with the strand's
stiffness margin over the exact threshold: at rest, and with the body at the
pose it had when the strand was drawn, the strand lies exactly on its curve.

A :class:`Strand` keeps the drawn stroke and the body's pose at drawing time,
so a change of its number of arcs refits the same stroke.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from game.solver import SolverInputError
from game.solver.curve import ArcCurve

#: a stroke starting this close to a body's outline (px, either side) clamps to it
SNAP_RADIUS = 18.0
#: shortest strand (px)
MIN_LENGTH = 12.0
#: lineic mass of every strand (mass / px): light, like hair
RHO_S = 0.002
#: stroke points closer than this (px) to the previous kept one are repeats
MIN_SPACING = 0.5
#: stiffness floor, as a fraction of the upright column's buckling stiffness (see :func:`stiffness_for`)
FLOOR_FRACTION = 0.25

ARC_RANGE = (1, 30)
MARGIN_RANGE = (0.05, 5.0)
DAMPING_RANGE = (0.0, 1.0)


class StrandRefused(ValueError):
    """A stroke that cannot become a strand; the message is for the player."""


@dataclass(frozen=True)
class StrandSettings:
    """Per-strand settings.

    Attributes
    ----------
    n_arcs : int
        Arcs of the fitted curve (8 to 10 in the paper's animations).
    margin : float
        Stiffness over the exact stability threshold (the paper's game: 1.5);
        below 1 the drawn rest is an unstable equilibrium (see
        :func:`stiffness_for` for the floor under the threshold).
    damping : float
        Internal friction gamma (s): damping matrix ``gamma EI diag(l)``.
    """

    n_arcs: int = 10
    margin: float = 1.5
    damping: float = 0.2

    def __post_init__(self) -> None:
        if isinstance(self.n_arcs, bool) or not isinstance(self.n_arcs, (int, np.integer)):
            raise StrandRefused("the number of arcs must be a whole number")
        object.__setattr__(self, "n_arcs", int(self.n_arcs))
        object.__setattr__(self, "margin", float(self.margin))
        object.__setattr__(self, "damping", float(self.damping))
        if not ARC_RANGE[0] <= self.n_arcs <= ARC_RANGE[1]:
            raise StrandRefused(f"a strand has {ARC_RANGE[0]} to {ARC_RANGE[1]} arcs, not {self.n_arcs}")
        if not MARGIN_RANGE[0] <= self.margin <= MARGIN_RANGE[1]:
            raise StrandRefused(f"the stiffness margin must be within {MARGIN_RANGE[0]} to {MARGIN_RANGE[1]}")
        if not DAMPING_RANGE[0] <= self.damping <= DAMPING_RANGE[1]:
            raise StrandRefused(f"the damping must be within {DAMPING_RANGE[0]} to {DAMPING_RANGE[1]} s")

    def with_(self, **changes) -> "StrandSettings":
        """A copy with ``changes`` (``n_arcs``, ``margin``, ``damping``), each clamped into its range."""
        values = {"n_arcs": self.n_arcs, "margin": self.margin, "damping": self.damping, **changes}
        return StrandSettings(
            min(max(int(values["n_arcs"]), ARC_RANGE[0]), ARC_RANGE[1]),
            min(max(float(values["margin"]), MARGIN_RANGE[0]), MARGIN_RANGE[1]),
            min(max(float(values["damping"]), DAMPING_RANGE[0]), DAMPING_RANGE[1]),
        )


@dataclass(frozen=True, eq=False)
class Strand:
    """A strand: its drawn stroke and curve, the body it hangs on, its rod.

    Attributes
    ----------
    id : int
    body : int
        Index of the body in the sandbox.
    pose : tuple (x, y, angle)
        The body's pose when the strand was drawn (px, rad).
    stroke : ndarray (k, 2)
        The drawn points (world px, at drawing time), clamp point first.
    curve : ArcCurve
        The fitted rest shape in the world at drawing time.
    settings : StrandSettings
    rod : game.solver.statics.rod.Rod
        From :func:`game.solver.rest_rod`; its natural curvatures hold the curve.
    """

    id: int
    body: int
    pose: tuple[float, float, float]
    stroke: np.ndarray
    curve: ArcCurve
    settings: StrandSettings
    rod: object

    @property
    def local_point(self) -> np.ndarray:
        """The clamp in the body frame (px)."""
        x, y, a = self.pose
        d = self.curve.origin - (x, y)
        c, s = math.cos(a), math.sin(a)
        return np.array((c * d[0] + s * d[1], -s * d[0] + c * d[1]))

    @property
    def local_angle(self) -> float:
        """The clamp angle in the body frame (rad)."""
        return self.curve.theta0 - self.pose[2]

    @property
    def stiffness_ratio(self) -> float:
        """``EI`` over the exact threshold (inf when every stiffness is stable)."""
        threshold = self.rod.ei_min_exact
        return self.rod.ei / threshold if threshold > 0.0 else math.inf


def _clean(points: np.ndarray) -> np.ndarray:
    kept = [points[0]]
    for p in points[1:]:
        if math.dist(p, kept[-1]) >= MIN_SPACING:
            kept.append(p)
    return np.array(kept, dtype=float)


def stiffness_for(curve: ArcCurve, margin: float, gravity) -> float:
    """``EI = margin * max(exact threshold, FLOOR_FRACTION * upright-column stiffness)``.

    The floor matters for strands leaving their body nearly sideways: their
    exact threshold can be tiny, and a rod just above it holds its shape only
    through an enormous natural curl whose basin no motion stays in.
    """
    from game.solver import rest_rod
    from game.solver.statics.stability import default_stiffness_floor

    probe = rest_rod(curve, RHO_S, gravity, margin=1.0)
    floor = default_stiffness_floor(curve.total_length, RHO_S * math.hypot(*gravity), 0.0)
    return margin * max(probe.ei_min_exact, FLOOR_FRACTION * floor)


def rest_of(curve: ArcCurve, settings: StrandSettings, gravity) -> object:
    """The rod resting in ``curve`` with the strand's stiffness (:func:`stiffness_for`)."""
    from game.solver import rest_rod

    try:
        return rest_rod(curve, RHO_S, gravity, ei=stiffness_for(curve, settings.margin, gravity))
    except SolverInputError as error:
        raise StrandRefused(f"cannot make a strand: {error}") from None


def fit_strand(stroke: np.ndarray, settings: StrandSettings) -> ArcCurve:
    """The curve of ``settings.n_arcs`` arcs for a stroke whose first point is the clamp."""
    from game.solver import fit_arcs

    try:
        curve = fit_arcs(stroke, settings.n_arcs)
    except SolverInputError as error:
        raise StrandRefused(f"cannot fit this stroke: {error}") from None
    return curve.transformed(offset=stroke[0] - curve.origin)


def prepare_stroke(points, clamp_point, inside) -> np.ndarray:
    """The stroke moved onto the clamp point: points still inside the body dropped.

    The stroke is translated (not bent) so that its first point outside the
    body lands on ``clamp_point``: its starting tangent is kept as drawn.

    Parameters
    ----------
    points : (k, 2) world px, the stroke as drawn
    clamp_point : (2,) the nearest outline point to the stroke's start
    inside : callable (2,) -> bool, whether a point is inside the body
    """
    p = np.asarray(points, dtype=float)
    outside = [i for i in range(len(p)) if not inside(p[i])]
    if not outside:
        raise StrandRefused("the stroke never leaves the body")
    rest = p[outside[0]:]
    stroke = _clean(rest - rest[0] + np.asarray(clamp_point, dtype=float))
    if len(stroke) < 3 or float(np.sum(np.linalg.norm(np.diff(stroke, axis=0), axis=1))) < MIN_LENGTH:
        raise StrandRefused("the strand is too short")
    return stroke


def make_strand(strand_id: int, body: int, pose, stroke: np.ndarray, settings: StrandSettings, gravity,
                curve: ArcCurve | None = None) -> Strand:
    """A strand from a prepared stroke (clamp point first) on ``body`` at ``pose``.

    ``curve`` skips the fit (a curve known to fit ``stroke``, as loaded from a file).
    """
    stroke = np.asarray(stroke, dtype=float)
    stroke.setflags(write=False)
    if curve is None:
        curve = fit_strand(stroke, settings)
    rod = rest_of(curve, settings, gravity)
    x, y, a = (float(v) for v in pose)
    return Strand(int(strand_id), int(body), (x, y, a), stroke, curve, settings, rod)


def resettled(strand: Strand, settings: StrandSettings, gravity) -> Strand:
    """The same stroke with new settings (refitted only when the number of arcs changed)."""
    curve = strand.curve if settings.n_arcs == strand.settings.n_arcs else None
    return make_strand(strand.id, strand.body, strand.pose, strand.stroke, settings, gravity, curve)
