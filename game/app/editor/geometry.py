"""Plane geometry for the editor: picking things, box selection, convex hulls, grid snapping.

World pixels, y up, as everywhere in the game; no pygame here.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

from game.sim.level import Level

from .model import ANCHOR, BLOCK, CHARACTER_REF, GOAL_REF, Point, Ref

#: a click this close (px) to an anchor picks it
ANCHOR_PICK_RADIUS = 20.0


def snap(value: float, step: float) -> float:
    """``value`` rounded to the nearest multiple of ``step`` (``step`` <= 0: unchanged)."""
    if step <= 0.0:
        return float(value)
    return float(round(value / step) * step)


def snap_point(point: Sequence[float], step: float) -> Point:
    return (snap(point[0], step), snap(point[1], step))


def character_box(level: Level) -> tuple[Point, Point]:
    """The character's box at its start: (min corner, max corner), px."""
    (x, y), (w, h) = level.character.start, level.character.size
    return (x - w / 2.0, y - h / 2.0), (x + w / 2.0, y + h / 2.0)


def box_vertices(low: Point, high: Point) -> tuple[Point, ...]:
    """Counter-clockwise corners of the axis-aligned box ``low``..``high``."""
    return (low, (high[0], low[1]), high, (low[0], high[1]))


def _inside_rect(point: Point, low: Point, high: Point, pad: float = 0.0) -> bool:
    return low[0] - pad <= point[0] <= high[0] + pad and low[1] - pad <= point[1] <= high[1] + pad


def point_in_polygon(point: Point, vertices: Sequence[Point]) -> bool:
    """Whether ``point`` is inside the convex polygon (either winding, boundary included)."""
    n = len(vertices)
    signs = set()
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        cross = (b[0] - a[0]) * (point[1] - a[1]) - (b[1] - a[1]) * (point[0] - a[0])
        if cross != 0.0:
            signs.add(cross > 0.0)
    return len(signs) <= 1


def thing_vertices(level: Level, ref: Ref) -> tuple[Point, ...]:
    """Outline of a thing (a single point for an anchor)."""
    if ref.kind == BLOCK:
        return level.blocks[ref.index].vertices
    if ref.kind == ANCHOR:
        return (level.anchors[ref.index].position,)
    if ref == CHARACTER_REF:
        return box_vertices(*character_box(level))
    return box_vertices(level.goal.min, level.goal.max)


def pick(level: Level, point: Point, radius: float = ANCHOR_PICK_RADIUS) -> Ref | None:
    """The thing under ``point``: anchors first, then the character, the goal, blocks last drawn first."""
    best, best_distance = None, radius
    for i, anchor in enumerate(level.anchors):
        distance = math.dist(anchor.position, point)
        if distance <= best_distance:
            best, best_distance = Ref(ANCHOR, i), distance
    if best is not None:
        return best
    if _inside_rect(point, *character_box(level), pad=2.0):
        return CHARACTER_REF
    for i in range(len(level.blocks) - 1, -1, -1):
        if point_in_polygon(point, level.blocks[i].vertices):
            return Ref(BLOCK, i)
    if _inside_rect(point, level.goal.min, level.goal.max):
        return GOAL_REF
    return None


def refs_in_rect(level: Level, a: Point, b: Point) -> tuple[Ref, ...]:
    """Everything wholly inside the rectangle with corners ``a`` and ``b`` (a box selection)."""
    low = (min(a[0], b[0]), min(a[1], b[1]))
    high = (max(a[0], b[0]), max(a[1], b[1]))
    refs = [Ref(BLOCK, i) for i in range(len(level.blocks))] + [Ref(ANCHOR, i) for i in range(len(level.anchors))]
    refs += [CHARACTER_REF, GOAL_REF]
    return tuple(r for r in refs if all(_inside_rect(p, low, high) for p in thing_vertices(level, r)))


def bounds_of(level: Level, refs: Iterable[Ref]) -> tuple[Point, Point] | None:
    """Bounding box (min, max) of the things ``refs`` (None when empty)."""
    points = [p for r in refs for p in thing_vertices(level, r)]
    if not points:
        return None
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return (min(xs), min(ys)), (max(xs), max(ys))


def centre_of(level: Level, refs: Iterable[Ref]) -> Point | None:
    """Centre of the bounding box of ``refs``: the pivot for rotating and scaling a selection."""
    box = bounds_of(level, refs)
    if box is None:
        return None
    (x0, y0), (x1, y1) = box
    return ((x0 + x1) / 2.0, (y0 + y1) / 2.0)


def convex_hull(points: Iterable[Sequence[float]]) -> tuple[Point, ...]:
    """Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped."""
    unique = sorted({(float(p[0]), float(p[1])) for p in points})
    if len(unique) < 3:
        return tuple(unique)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in unique:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0.0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(unique):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0.0:
            upper.pop()
        upper.append(p)
    return tuple(lower[:-1] + upper[:-1])


def polygon_area(points: Sequence[Point]) -> float:
    """Signed area (px^2), positive counter-clockwise."""
    n = len(points)
    return 0.5 * sum(points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1] for i in range(n))


def box_local(center: Point, angle: float, point: Point) -> Point:
    """``point`` in the frame of a box at ``center`` turned by ``angle``."""
    c, s = math.cos(angle), math.sin(angle)
    x, y = point[0] - center[0], point[1] - center[1]
    return (c * x + s * y, -s * x + c * y)


def box_world(center: Point, angle: float, local: Point) -> Point:
    """Inverse of :func:`box_local`."""
    c, s = math.cos(angle), math.sin(angle)
    return (center[0] + c * local[0] - s * local[1], center[1] + s * local[0] + c * local[1])


def resize_box(center: Point, size: Point, angle: float, corner: int, target: Point,
               min_size: float = 4.0) -> tuple[Point, Point]:
    """New (centre, size) of a box when its corner ``corner`` (0..3, counter-clockwise from
    bottom-left in the box's frame) is dragged to ``target`` and the opposite corner stays put."""
    signs = ((-1, -1), (1, -1), (1, 1), (-1, 1))[corner]
    fixed_local = (-signs[0] * size[0] / 2.0, -signs[1] * size[1] / 2.0)
    fixed = box_world(center, angle, fixed_local)
    moved = box_local(fixed, angle, target)
    width = max(min_size, signs[0] * moved[0])
    height = max(min_size, signs[1] * moved[1])
    new_centre = box_world(fixed, angle, (signs[0] * width / 2.0, signs[1] * height / 2.0))
    return new_centre, (width, height)
