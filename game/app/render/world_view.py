"""What a frame shows of the world, captured after each tick, and its drawing.

:func:`capture` reads the world (never changes it) into a :class:`View`:
plain arrays of the character, anchors and rope centre lines. The play
scene keeps the views of the last two ticks; drawing interpolates them
with ``alpha``, so motion is smooth at any frame rate while the world only
ever steps at its fixed tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from game.sim.contact_query import ROPE_RADII
from game.solver.curve import padded_rows, sample_curve_arrays

from ..camera import Camera
from . import ui
from .level_view import draw_anchor, draw_character
from .strip import draw_dashes, fill_strips, strip_outline

ROPE_SAMPLES = 96
ROPE_COLOUR = (52, 36, 40)
#: px at the clamp and at the tip: the capsule the blocks hold off, so a rope on a block is drawn on it
ROPE_WIDTH = (2.0 * ROPE_RADII[0], 2.0 * ROPE_RADII[1])
GHOST_COLOUR = (255, 255, 255)


@dataclass(frozen=True)
class RopeView:
    """One rope: centre line now, its rest shape, whether the hand holds it, its stiffness ratio."""

    anchor: int
    rod: object
    points: np.ndarray
    rest: np.ndarray
    held: bool
    stiffness: float


@dataclass(frozen=True)
class View:
    """The drawable state after one tick (world px, y up)."""

    character: np.ndarray
    facing: int
    anchors: np.ndarray
    ropes: tuple[RopeView, ...]
    phase: str
    attempt_tick: int


def capture(world, previous: View | None = None) -> View:
    """Read ``world`` into a :class:`View` (``previous`` keeps the facing when standing still)."""
    body = world.character
    vx = body.velocity.x
    facing = 1 if vx > 5.0 else -1 if vx < -5.0 else (previous.facing if previous is not None else 1)
    anchors = np.array([world.anchor_point(i) for i in range(len(world.level.anchors))], dtype=float).reshape(-1, 2)
    before = {r.anchor: r for r in previous.ropes} if previous is not None else {}
    ropes = []
    for (index, rope), points in zip(world.ropes.items(), centre_lines(list(world.ropes.values()))):
        rod = rope.rod
        old = before.get(index)
        rest = old.rest if old is not None and old.rod is rod else rod.curve.sample(ROPE_SAMPLES)
        ratio = rod.ei / rod.ei_min_exact if rod.ei_min_exact > 0 else float("inf")
        ropes.append(RopeView(index, rod, points, rest, index in world.links, ratio))
    return View(np.array((body.position.x, body.position.y)), facing, anchors, tuple(ropes), world.phase,
                world.attempt_tick)


def centre_lines(ropes: list) -> np.ndarray:
    """(R, ROPE_SAMPLES, 2) centre lines of ``ropes`` now (world px): each one's :meth:`Rope.shape`, sampled.

    One batched evaluation from the ropes' arrays (clamp pose, curvatures, lengths),
    without making a curve per rope; a rope in a non-finite state gets
    non-finite points (drawing skips them) instead of an error.
    """
    motions = [rope.motion for rope in ropes]
    origin = np.array([(motion.x, motion.y) for motion in motions], dtype=float).reshape(-1, 2)
    theta0 = np.array([motion.angle for motion in motions], dtype=float)
    curvatures = padded_rows([rope.curvatures for rope in ropes])
    lengths = padded_rows([rope.rod.curve.lengths for rope in ropes])
    return sample_curve_arrays(origin, theta0, curvatures, lengths, ROPE_SAMPLES)


def blend(a: View, b: View, alpha: float) -> View:
    """``a`` moved ``alpha`` of the way to ``b``; ropes that differ in number or anchor are taken from ``b``."""
    if a.attempt_tick > b.attempt_tick or a.character.shape != b.character.shape:
        return b

    def mix(p, q):
        return p + (q - p) * alpha if p.shape == q.shape else q

    ropes_a = {r.anchor: r for r in a.ropes}
    ropes = tuple(
        RopeView(r.anchor, r.rod, mix(ropes_a[r.anchor].points, r.points), r.rest, r.held, r.stiffness)
        if r.anchor in ropes_a and ropes_a[r.anchor].rod is r.rod else r
        for r in b.ropes
    )
    return View(mix(a.character, b.character), b.facing, mix(a.anchors, b.anchors), ropes, b.phase,
                b.attempt_tick)


def draw_view(surface, assets, camera: Camera, level, view: View, *, ghosts: bool = True) -> None:
    """Ropes (with their rest ghosts), anchors and the character."""
    scale = camera.scale
    if view.ropes:
        # every rope has ROPE_SAMPLES points: one camera transform, one outline
        # computation and one fill pass for all of them
        centres = camera.to_screen(np.stack([rope.points for rope in view.ropes]))
        if ghosts:
            rests = camera.to_screen(np.stack([rope.rest for rope in view.ropes]))
            draw_dashes(surface, GHOST_COLOUR, rests, max(1, int(2 * scale)))
        width_start, width_end = ROPE_WIDTH[0] * scale, ROPE_WIDTH[1] * scale
        lefts, rights = strip_outline(centres, width_start, width_end)
        fill_strips(surface, ROPE_COLOUR, centres, lefts, rights, width_start)
    for anchor, position in zip(level.anchors, view.anchors):
        draw_anchor(surface, assets, camera, position)
        if anchor.angle is not None:
            draw_clamp_arrow(surface, camera, position, anchor.angle)
    draw_character(surface, assets, camera, view.character, level.character.size, view.facing,
                   view.phase == "standing")


def draw_clamp_arrow(surface, camera: Camera, position, angle: float) -> None:
    """A short arrow showing the direction a rope must leave a fixed clamp."""
    import pygame

    # a few points of one anchor: plain floats (numpy's per-call cost is most of a frame's arrows)
    c, s = math.cos(angle), math.sin(angle)
    x, y = float(position[0]), float(position[1])

    def along(distance: float, side: float = 0.0) -> tuple[float, float]:
        return x + c * distance - s * side, y + s * distance + c * side

    pygame.draw.line(surface, ui.ACCENT, camera.point(along(16.0)), camera.point(along(22.0)), max(2, int(3 * camera.scale)))
    head = [camera.screen_xy(along(34.0)), camera.screen_xy(along(22.0, 6.0)), camera.screen_xy(along(22.0, -6.0))]
    pygame.draw.polygon(surface, ui.ACCENT, head)
