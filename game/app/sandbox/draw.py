"""Drawing the sandbox: never changes it; every strand group is mapped to the screen in one array operation.

Strands are tapered strips (:func:`game.app.render.strip.draw_strip`); on the
head they are hair, thin and dark, elsewhere ropes, thicker. A strand whose
bounding box misses the screen is not drawn at all.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pygame

from game.sim.contact_query import HAIR_RADII, STRAND_RADII
from game.sim.sandbox.sandbox import FLOOR_Y

from ..camera import Camera
from ..render import ui
from ..render.strip import draw_dashed, draw_strip

HAIR = (70, 44, 30)
# each strand is drawn as wide as its contact capsule
HAIR_WIDTH = (2.0 * HAIR_RADII[0], 2.0 * HAIR_RADII[1])
ROPE = (52, 36, 40)
ROPE_WIDTH = (2.0 * STRAND_RADII[0], 2.0 * STRAND_RADII[1])
SELECTED = ui.ACCENT
GHOST = (255, 255, 255)
SKIN = (250, 206, 170)
SKIN_SHADE = (226, 170, 136)
BOX = ((120, 170, 220), (240, 170, 90), (150, 200, 120))
TRACK = (170, 120, 200)
METAL = (90, 90, 110)
FLOOR = (96, 150, 80)
#: points per arc drawn (3 per arc keeps 10-arc strands smooth on screen)
PER_ARC = 3


def visible(points: np.ndarray, size, pad: float = 8.0) -> np.ndarray:
    """(B,) bool: strands (B, k, 2) in screen px whose bounding box meets the screen."""
    low, high = points.min(axis=1), points.max(axis=1)
    w, h = size
    return (high[:, 0] >= -pad) & (low[:, 0] <= w + pad) & (high[:, 1] >= -pad) & (low[:, 1] <= h + pad)


def strip_polygons(points: np.ndarray, width_start: float, width_end: float) -> np.ndarray:
    """Outlines (B, 2k, 2) of B tapered strips along centre lines (B, k, 2), all at once.

    The same strip as :func:`game.app.render.strip.strip_outline`, batched:
    left edge forward, right edge back.
    """
    tangent = np.gradient(points, axis=1)
    norm = np.hypot(tangent[..., 0], tangent[..., 1])
    norm[norm == 0.0] = 1.0
    normal = np.stack((-tangent[..., 1], tangent[..., 0]), axis=-1) / norm[..., None]
    half = np.linspace(width_start, width_end, points.shape[1])[None, :, None] / 2.0
    return np.concatenate((points + half * normal, (points - half * normal)[:, ::-1]), axis=1)


def draw_strands(surface, camera: Camera, sandbox, *, ghosts: bool = False, selected: int | None = None) -> int:
    """Every strand (and its rest ghost); returns how many were drawn."""
    size = surface.get_size()
    scale = camera.scale
    heads = [i for i in range(len(sandbox.bodies)) if sandbox.is_hair(i)]
    drawn = 0
    if ghosts:
        for view in sandbox.strand_views(PER_ARC, rest=True):
            screen = camera.to_screen(view.points)
            for k in np.flatnonzero(visible(screen, size)):
                draw_dashed(surface, GHOST, screen[k], max(1, int(round(1.5 * scale))), 2)
    for view in sandbox.strand_views(PER_ARC):
        screen = camera.to_screen(view.points)
        shown = visible(screen, size)
        hair = np.isin(view.bodies, heads)
        # hair: one polygon per strand (a thin strand seldom crosses itself);
        # ropes: chunked strips, whose loops stay filled
        outlines = strip_polygons(screen, HAIR_WIDTH[0] * scale, HAIR_WIDTH[1] * scale)
        for k in np.flatnonzero(shown):
            colour = SELECTED if view.ids[k] == selected else (HAIR if hair[k] else ROPE)
            if hair[k]:
                pygame.draw.polygon(surface, colour, outlines[k].tolist())
            else:
                draw_strip(surface, colour, screen[k], ROPE_WIDTH[0] * scale, ROPE_WIDTH[1] * scale)
        drawn += int(np.count_nonzero(shown))
    return drawn


@lru_cache(maxsize=16)
def _track_path(motion) -> np.ndarray:
    return motion.path()[:, :2]


def _polygon(shape, body) -> list[tuple[float, float]]:
    return [tuple(body.local_to_world(v)) for v in shape.get_vertices()]


def body_rects(camera: Camera, sandbox) -> list[pygame.Rect]:
    """Screen rectangles of every body's shapes (what the help bar keeps clear of)."""
    rects = []
    for built in sandbox.bodies:
        for shape in built.shapes:
            bb = shape.bb
            (left, top), (right, bottom) = camera.to_screen(np.array(((bb.left, bb.top), (bb.right, bb.bottom))))
            rects.append(pygame.Rect(int(left), int(top), int(np.ceil(right - left)), int(np.ceil(bottom - top))))
    return rects


def draw_floor(surface, camera: Camera) -> None:
    w, h = surface.get_size()
    top = camera.point((0.0, FLOOR_Y))[1]
    pygame.draw.rect(surface, FLOOR, pygame.Rect(0, top, w, max(0, h - top)))
    pygame.draw.line(surface, ui.INK, (0, top), (w, top), 3)


def draw_bodies(surface, camera: Camera, sandbox) -> None:
    """Heads (with faces), boxes, pendulums (rod and pivot), tracks (their path)."""
    scale = camera.scale
    boxes = 0
    for built in sandbox.bodies:
        spec, body = built.spec, built.body
        if spec.kind == "head":
            draw_head(surface, camera, body, spec.radius)
        elif spec.kind in ("box", "track"):
            if spec.kind == "track" and spec.motion is not None:
                path = _track_path(spec.motion) + spec.position
                draw_dashed(surface, TRACK, camera.to_screen(path), max(1, int(2 * scale)), 2)
            colour = TRACK if spec.kind == "track" else BOX[boxes % len(BOX)]
            boxes += spec.kind == "box"
            points = camera.to_screen(np.array(_polygon(built.shapes[0], body))).tolist()
            pygame.draw.polygon(surface, colour, points)
            pygame.draw.polygon(surface, ui.INK, points, max(2, int(3 * scale)))
        elif spec.kind == "pendulum":
            pivot = camera.point(spec.pivot)
            bob = camera.point((body.position.x, body.position.y))
            pygame.draw.line(surface, METAL, pivot, bob, max(2, int(4 * scale)))
            pygame.draw.circle(surface, ui.INK, pivot, max(4, int(7 * scale)))
            radius = int(camera.length(spec.radius))
            pygame.draw.circle(surface, (230, 90, 90), bob, radius)
            pygame.draw.circle(surface, ui.INK, bob, radius, max(2, int(3 * scale)))


def draw_head(surface, camera: Camera, body, radius: float) -> None:
    """A round head with a face that turns with the body."""
    centre = np.array((body.position.x, body.position.y))
    angle = body.angle
    c, s = math.cos(angle), math.sin(angle)

    def at(dx, dy):
        return camera.point(centre + (c * dx - s * dy, s * dx + c * dy))

    r = int(camera.length(radius))
    line = max(2, int(3 * camera.scale))
    pygame.draw.circle(surface, SKIN_SHADE, at(radius * 0.06, -radius * 0.06), r)
    pygame.draw.circle(surface, SKIN, at(0, 0), int(r * 0.96))
    pygame.draw.circle(surface, ui.INK, at(0, 0), r, line)
    for side in (-1, 1):
        eye = at(side * radius * 0.34, radius * 0.05)
        pygame.draw.circle(surface, (255, 255, 255), eye, int(r * 0.15))
        pygame.draw.circle(surface, ui.INK, eye, int(r * 0.15), max(1, line - 1))
        pygame.draw.circle(surface, ui.INK, at(side * radius * 0.34 + radius * 0.03, radius * 0.02), int(r * 0.07))
        pygame.draw.circle(surface, (245, 160, 150), at(side * radius * 0.52, -radius * 0.25), int(r * 0.11))
    mouth = [at(radius * 0.28 * math.cos(t), -radius * 0.28 - radius * 0.16 * math.sin(t))
             for t in np.linspace(0.25, math.pi - 0.25, 12)]
    pygame.draw.lines(surface, ui.INK, False, mouth, line)
    nose = [at(-radius * 0.04, radius * -0.02), at(radius * 0.06, -radius * 0.14), at(-radius * 0.05, -radius * 0.15)]
    pygame.draw.lines(surface, SKIN_SHADE, False, nose, line)
