"""A stroke becomes a rope, or gets a reason the game can show.

Steps: the stroke must start within :data:`SNAP_RADIUS` of an anchor, and its
first point snaps onto it; for an anchor with a clamp angle the stroke must
leave along it (within :data:`MAX_CLAMP_DEVIATION`), a short lead-in along the
clamp direction is fitted with it, and the fitted curve's first arc is bent so
that the curve starts exactly at the clamp angle (the later arcs keep their
tangents). The stroke is fitted with
the chosen number of arcs (the level's default unless the player chose one,
always within the level's range) by :func:`game.solver.fit_arcs` (or, for a
stroke that carries its fit, as a replay's do, taken from those arcs), checked
against the level's longest rope, and turned into a stable rope by
:func:`game.solver.rest_rod` (the level's threshold and margin, 1.5 and the
exact threshold unless it says otherwise). The tip is held by the character
when it ends within :data:`GRAB_RADIUS` of the character's hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from game.solver import SolverInputError
from game.solver.curve import ArcCurve

from .contact_query import ROPE_RADII
from .input import ArcFit, Stroke
from .level import Level

#: a stroke starting this close to an anchor (px) snaps to it
SNAP_RADIUS = 30.0
#: a rope ending this close to the hand (px) is held
GRAB_RADIUS = 36.0
#: shortest rope (px)
MIN_LENGTH = 20.0
#: largest angle (rad) between a fixed clamp's direction and the stroke's start
MAX_CLAMP_DEVIATION = math.radians(75.0)
#: points closer than this (px) to the previous kept point are dropped as repeats
MIN_SPACING = 0.5
#: the lead-in along a fixed clamp direction: points at these distances (px)
LEAD_IN = (2.0, 4.0, 6.0)


class RopeRefused(ValueError):
    """A stroke that cannot become a rope; the message is for the player."""


@dataclass(frozen=True)
class MadeRope:
    """A stroke turned into a rope.

    Attributes
    ----------
    anchor : int
        Index of the level's anchor it starts from.
    rod : object
        The stable rod from :func:`game.solver.rest_rod`.
    attached : bool
        Whether its tip ends near the character's hand.
    fit : ArcFit
        The arcs the stroke was fitted with, before the clamp angle bent the
        first one: what a replay records so as to make this rope again.
    """

    anchor: int
    rod: object
    attached: bool
    fit: ArcFit


def _clean(points) -> np.ndarray:
    kept = [points[0]]
    for p in points[1:]:
        if math.dist(p, kept[-1]) >= MIN_SPACING:
            kept.append(p)
    return np.array(kept, dtype=float)


def _direction_at_start(points: np.ndarray, reach: float = 15.0) -> float:
    distance = np.linalg.norm(points - points[0], axis=1)
    far = np.nonzero(distance >= min(reach, distance.max()))[0][0]
    d = points[far] - points[0]
    return math.atan2(d[1], d[0])


@dataclass(frozen=True)
class RopePoints:
    """What a stroke gives the fit, once snapped and checked (:func:`rope_points`).

    Attributes
    ----------
    anchor : int
        Index of the level's anchor the stroke starts from.
    points : ndarray (P, 2)
        The points to fit (px): the anchor, then the stroke (with the lead-in for a clamp angle).
    n_arcs : int
    anchor_point : ndarray (2,)
    clamp_angle : float or None
    """

    anchor: int
    points: np.ndarray
    n_arcs: int
    anchor_point: np.ndarray
    clamp_angle: float | None


def rope_points(stroke: Stroke, level: Level, anchors) -> RopePoints:
    """The points and N that ``stroke`` would be fitted with on ``level`` (cheap: no fit).

    Parameters are those of :func:`make_rope` (without the hand).

    Raises
    ------
    RopeRefused
        With a reason the game can show.
    """
    if len(stroke.points) < 2:
        raise RopeRefused("draw a line from an anchor")
    if not anchors:
        raise RopeRefused("this level has no anchor")
    start = np.array(stroke.points[0])
    distances = [float(np.linalg.norm(start - np.asarray(p, dtype=float))) for p, _ in anchors]
    index = int(np.argmin(distances))
    if distances[index] > SNAP_RADIUS:
        raise RopeRefused("start the rope on an anchor")
    n_arcs = level.default_arcs if stroke.n_arcs is None else stroke.n_arcs
    if not level.min_arcs <= n_arcs <= level.max_arcs:
        raise RopeRefused(f"this level allows {level.min_arcs} to {level.max_arcs} arcs, not {n_arcs}")
    anchor_point = np.asarray(anchors[index][0], dtype=float)
    clamp_angle = anchors[index][1]
    points = _clean([tuple(anchor_point)] + [p for p in stroke.points[1:] if math.dist(p, anchor_point) > MIN_SPACING])
    if len(points) < 2 or float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1))) < MIN_LENGTH:
        raise RopeRefused("the rope is too short")
    if clamp_angle is not None:
        deviation = abs((_direction_at_start(points) - clamp_angle + math.pi) % (2.0 * math.pi) - math.pi)
        if deviation > MAX_CLAMP_DEVIATION:
            raise RopeRefused("leave the anchor in the direction of its arrow")
        direction = np.array((math.cos(clamp_angle), math.sin(clamp_angle)))
        lead = anchor_point + np.outer(LEAD_IN, direction)
        later = points[np.linalg.norm(points - anchor_point, axis=1) > LEAD_IN[-1]]
        points = np.vstack((anchor_point, lead, later))
    return RopePoints(index, points, int(n_arcs), anchor_point, clamp_angle)


def make_rope(stroke: Stroke, level: Level, anchors, hand, *, blocks=None, radius=ROPE_RADII) -> MadeRope:
    """Turn ``stroke`` into a stable rope on ``level``.

    The fit comes from :func:`game.sim.fit_memory.fit`: a stroke the game
    already previewed (with the same anchor position) is not fitted again.
    A stroke that carries its fit (:class:`~game.sim.input.ArcFit`, a
    replay's) is made from those arcs and never fitted.

    Parameters
    ----------
    stroke : Stroke
    level : Level
    anchors : sequence of (position (2,), angle or None)
        Current anchor positions (px) and clamp angles (rad).
    hand : ndarray (2,)
        The character's hand now (px).
    blocks : game.solver.dynamics.contact.Obstacles or None
        With rope contact, the blocks a rope's drawn (rest) shape may touch but not pass through.
    radius : float or (2,)
        The ropes' capsule radius against ``blocks`` (px): one, or at the clamp and at the tip.

    Raises
    ------
    RopeRefused
        With a reason the game can show.
    """
    wanted = rope_points(stroke, level, anchors)
    anchor_point, clamp_angle = wanted.anchor_point, wanted.clamp_angle
    # The fitting and the statics load with the first stroke, not with the world.
    from game.solver import rest_rod

    from . import fit_memory

    if stroke.fit is not None and stroke.fit.n_arcs != wanted.n_arcs:
        raise RopeRefused(f"the stroke's recorded fit has {stroke.fit.n_arcs} arcs, not {wanted.n_arcs}")
    try:
        if stroke.fit is None:
            fitted = fit_memory.fit(wanted.points, wanted.n_arcs)
            fit = ArcFit.of(fitted)
        else:
            fit = stroke.fit
        curve = fit.curve()
        curve = curve.transformed(offset=anchor_point - curve.origin)
        if clamp_angle is not None:
            # Start exactly at the clamp angle by bending the first arc only:
            # every later gate keeps its tangent, and the rest of the curve
            # moves by no more than the first arc's shift.
            miss = (curve.theta0 - clamp_angle + math.pi) % (2.0 * math.pi) - math.pi
            curvatures = curve.curvatures.copy()
            curvatures[0] += miss / curve.lengths[0]
            curve = ArcCurve(anchor_point, clamp_angle, curvatures, curve.lengths)
        if level.rope.max_length is not None and curve.total_length > level.rope.max_length:
            raise RopeRefused(
                f"the rope is too long ({curve.total_length:.0f} px; at most {level.rope.max_length:.0f})"
            )
        rod = rest_rod(
            curve, level.rope.rho_s, level.gravity, margin=level.rope.margin, bound=level.rope.bound
        )
    except SolverInputError as error:
        raise RopeRefused(f"cannot make a rope: {error}") from None
    if blocks is not None:
        from game.solver.dynamics.contact import passes_through

        if passes_through(curve.lengths, curve.curvatures, curve.origin, curve.theta0, radius, blocks):
            raise RopeRefused("the rope would pass through a block")
    attached = float(np.linalg.norm(curve.tip - np.asarray(hand, dtype=float))) <= GRAB_RADIUS
    return MadeRope(wanted.anchor, rod, attached, fit)
