"""Tapered strips: the paper draws each rope as a strip whose width falls linearly to the tip.

The strip is cut into overlapping chunks, each filled as one polygon:
pygame fills polygons even-odd, so one polygon for a looping rope would
leave a hole where the rope crosses itself. Within a chunk the direction of
travel spans at most three eighths of a turn, so the chunk moves steadily along one
direction and cannot cross itself; a gently curved or wavy rope is one or two
chunks (a few draw calls), a loop a handful. Each chunk is filled as a few
short polygons (:data:`FILL_SEGMENTS`): pygame fills a polygon scanline by
scanline and tests every edge on every line, so a strip cut into short pieces
fills in a fraction of the time (a 96-point strip about three times faster).
"""

from __future__ import annotations

import math

import numpy as np
import pygame

#: the directions of a chunk's segments span at most this (rad): a chunk whose directions span less
#: than a half turn advances along their bisector all the way (here at least cos(3 pi / 8), 0.38
#: of its length), so it cannot cross itself
CHUNK_TURN = 0.75 * math.pi
#: the core line is the strip's colour this far towards white, drawn where the strip is this wide (px)
CORE_LIGHTEN, CORE_MIN_WIDTH = 0.3, 5.0
#: most segments of one filled polygon (its pieces share their cut edges, so they fill the chunk without a gap)
FILL_SEGMENTS = 12


def strip_outline(points: np.ndarray, width_start: float, width_end: float) -> tuple[np.ndarray, np.ndarray]:
    """Left and right edges of strips along ``points``.

    Parameters
    ----------
    points : ndarray, shape (..., k, 2)
        Centre lines in screen pixels, k >= 2 (several strips at once when batched).
    width_start, width_end : float
        Full width at the first and the last point (screen px).

    Returns
    -------
    left, right : ndarray, shape (..., k, 2)
    """
    p = np.asarray(points, dtype=float)
    tangent = np.gradient(p, axis=-2)
    norm = np.hypot(tangent[..., 0], tangent[..., 1])
    norm[norm == 0.0] = 1.0
    normal = np.stack((-tangent[..., 1], tangent[..., 0]), axis=-1) / norm[..., None]
    half = np.linspace(width_start, width_end, p.shape[-2])[:, None] / 2.0
    return p + half * normal, p - half * normal


def chunks(points: np.ndarray) -> list[tuple[int, int]]:
    """Point slices ``(start, stop)`` of the chunks of a strip along ``points`` (k, 2), k >= 2.

    Consecutive chunks share their end point; the directions of each chunk's
    segments span at most :data:`CHUNK_TURN` (a single segment is a chunk of its own).
    """
    p = np.asarray(points, dtype=float)
    direction = _directions(p[None])[0]
    if direction.max() - direction.min() <= CHUNK_TURN:
        return [(0, len(p))]  # the loop below would find the same single chunk (most ropes)
    slices, start, segments = [], 0, len(direction)
    while start < segments:
        ahead = direction[start:]
        # the span of the directions from this segment on, never decreasing
        span = np.maximum.accumulate(ahead) - np.minimum.accumulate(ahead)
        end = start + max(1, int(np.searchsorted(span, CHUNK_TURN, side="right")))
        end = min(end, segments)
        slices.append((start, end + 1))
        start = end
    return slices


def strip_chunks(points: np.ndarray) -> list[list[tuple[int, int]]]:
    """:func:`chunks` of R strips along ``points`` (R, k, 2), k >= 2.

    The directions of all the strips are found in one pass; only a strip whose
    directions span more than :data:`CHUNK_TURN` (a loop) is cut by :func:`chunks`.
    """
    p = np.asarray(points, dtype=float)
    direction = _directions(p)
    spans = (direction.max(axis=1) - direction.min(axis=1)).tolist()
    return [[(0, p.shape[1])] if span <= CHUNK_TURN else chunks(row) for row, span in zip(p, spans)]


def _directions(points: np.ndarray) -> np.ndarray:
    """(R, k - 1): each segment's direction of strips (R, k, 2), unwrapped (signed turning from the first segment)."""
    step = np.diff(points[..., 0] + 1j * points[..., 1], axis=1)
    turning = np.angle(step[:, 1:] * np.conj(step[:, :-1]))
    return np.concatenate((np.zeros((len(points), 1)), np.cumsum(turning, axis=1)), axis=1)


def wide_runs(left: np.ndarray, right: np.ndarray, min_width: float) -> list[list[tuple[int, int]]]:
    """Per strip, the point slices ``(start, stop)`` where strips of edges (R, k, 2) are at least ``min_width`` wide.

    The runs are listed in order, so their points are the wide points in order.
    A tapered strip is wide along one run from its start (or nowhere): only a
    strip that is not has its runs looked for.
    """
    gap = left - right
    wide = np.hypot(gap[..., 0], gap[..., 1]) >= min_width
    counts = np.count_nonzero(wide, axis=1).tolist()
    return [_runs(row, count) for row, count in zip(wide.tolist(), counts)]


def _runs(wide: list[bool], count: int) -> list[tuple[int, int]]:
    """The slices ``(start, stop)`` of the runs of True in ``wide``, which holds ``count`` of them, in order."""
    if all(wide[:count]):
        return [(0, count)] if count else []
    edges = np.flatnonzero(np.diff(np.array(wide, dtype=np.int8), prepend=0, append=0))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist()))


def fill_strips(surface: pygame.Surface, colour, points: np.ndarray, left: np.ndarray, right: np.ndarray,
                width_start: float, *, core: bool = True) -> None:
    """:func:`fill_strip` of R strips of k points each (``points``, ``left``, ``right`` (R, k, 2)), in order.

    The chunks, the core's extent and the conversion to pygame's lists are made
    for all the strips at once; a non-finite strip is left out, as one alone is.
    """
    finite = np.isfinite(left).all(axis=(1, 2)) & np.isfinite(right).all(axis=(1, 2))
    if not finite.all():
        points, left, right = points[finite], left[finite], right[finite]
    if len(points) == 0:
        return
    lighter = tuple(int(c + (255 - c) * CORE_LIGHTEN) for c in colour[:3])
    runs = wide_runs(left, right, CORE_MIN_WIDTH if core else np.inf)
    # pygame takes sequences of pairs: each strip's arrays made into lists once, then sliced; a
    # strip at a time, so that the lists are freed before the next strip's are made (all of them
    # alive at once would be thousands of objects for the garbage collector to go through)
    for centre, lefts, rights, slices, wide in zip(points, left, right, strip_chunks(points), runs):
        _fill_chunks(surface, colour, lighter, centre.tolist(), lefts.tolist(), rights.tolist(), slices, wide,
                     width_start)


def fill_strip(surface: pygame.Surface, colour, points: np.ndarray, left: np.ndarray, right: np.ndarray,
               width_start: float, *, core: bool = True) -> None:
    """Fill one strip from its edges (see :func:`strip_outline`), with a round cap at the start.

    Chunk by chunk from the start: the fill, its edges again antialiased (the
    fill alone is stair-stepped) and a lighter core line where the strip is
    wide. A later chunk covers the earlier ones, core included, so where a
    loop crosses itself one strand passes cleanly over the other instead of
    the two merging into one dark blob. ``core`` False leaves the core out
    (flat bands such as the stroke preview's arcs).
    """
    fill_strips(surface, colour, points[None], left[None], right[None], width_start, core=core)


def _fill_chunks(surface: pygame.Surface, colour, lighter, centre: list, lefts: list, rights: list,
                 slices: list[tuple[int, int]], wide: list[tuple[int, int]], width_start: float) -> None:
    """One strip's cap, chunks (see :func:`fill_strip`) and tip, from its points as lists of pairs."""
    pygame.draw.aacircle(surface, colour, centre[0], max(1.0, width_start / 2.0))
    for start, stop in slices:
        for first in range(start, stop - 1, FILL_SEGMENTS):
            last = min(first + FILL_SEGMENTS, stop - 1) + 1
            pygame.draw.polygon(surface, colour, lefts[first:last] + rights[first:last][::-1])
        pygame.draw.aalines(surface, colour, False, lefts[start:stop])
        pygame.draw.aalines(surface, colour, False, rights[start:stop])
        # from one point back: the chunk's fill covered the end of the previous core, which this redraws
        shown = _wide_points(centre, wide, max(0, start - 1), stop)
        if len(shown) >= 2:
            pygame.draw.aalines(surface, lighter, False, shown)
    pygame.draw.aaline(surface, colour, lefts[-1], rights[-1])


def _wide_points(centre: list, wide: list[tuple[int, int]], start: int, stop: int) -> list:
    """The points of ``centre[start:stop]`` in the runs ``wide`` (see :func:`wide_runs`), in order."""
    parts = [centre[max(a, start) : min(b, stop)] for a, b in wide]
    return parts[0] if len(parts) == 1 else [point for part in parts for point in part]


def draw_strip(surface: pygame.Surface, colour, points: np.ndarray, width_start: float, width_end: float, *,
               core: bool = True) -> None:
    """Fill a tapered strip along ``points`` (k, 2) (screen px), with a round cap at the start.

    See :func:`fill_strip` for the antialiased edges and the ``core`` line.
    """
    p = np.asarray(points, dtype=float)
    if len(p) < 2 or not np.all(np.isfinite(p)):
        return
    left, right = strip_outline(p, width_start, width_end)
    fill_strip(surface, colour, p, left, right, width_start, core=core)


def draw_dashed(surface: pygame.Surface, colour, points: np.ndarray, width: int = 2, dash: int = 3) -> None:
    """A dashed polyline: every other run of ``dash`` segments (for ghosts)."""
    p = np.asarray(points, dtype=float).tolist()
    for start in range(0, len(p) - 1, 2 * dash):
        pygame.draw.lines(surface, colour, False, p[start : start + dash + 1], width)


def draw_dashes(surface: pygame.Surface, colour, lines: np.ndarray, width: int = 2, dash: int = 3) -> None:
    """:func:`draw_dashed` of R polylines of k points each (``lines`` (R, k, 2)), in order.

    Only the dashes' points are made into pygame's lists (a third less to
    convert for ``dash`` 3), picked from all the lines at once.
    """
    lines = np.asarray(lines, dtype=float)
    count = lines.shape[-2]
    starts = np.arange(0, count - 1, 2 * dash)
    # every run but perhaps the last has dash + 1 points; the last has at least two
    full = starts[starts + dash + 1 <= count]
    runs = lines[:, full[:, None] + np.arange(dash + 1)]
    tail = starts[-1] if len(full) < len(starts) else None
    # a line at a time into lists, freed before the next line's are made (see fill_strips)
    for line, line_runs in zip(lines, runs):
        for run in line_runs.tolist():
            pygame.draw.lines(surface, colour, False, run, width)
        if tail is not None:
            pygame.draw.lines(surface, colour, False, line[tail:].tolist(), width)
