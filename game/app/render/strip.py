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
    step = np.diff(p[:, 0] + 1j * p[:, 1])
    # direction[i]: segment i's direction, unwrapped (signed turning from the first segment)
    direction = np.concatenate(([0.0], np.cumsum(np.angle(step[1:] * np.conj(step[:-1])))))
    segments = len(step)
    if direction.max() - direction.min() <= CHUNK_TURN:
        return [(0, len(p))]  # the loop below would find the same single chunk (most ropes)
    slices, start = [], 0
    while start < segments:
        ahead = direction[start:]
        # the span of the directions from this segment on, never decreasing
        span = np.maximum.accumulate(ahead) - np.minimum.accumulate(ahead)
        end = start + max(1, int(np.searchsorted(span, CHUNK_TURN, side="right")))
        end = min(end, segments)
        slices.append((start, end + 1))
        start = end
    return slices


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
    if not (np.all(np.isfinite(left)) and np.all(np.isfinite(right))):
        return
    lighter = tuple(int(c + (255 - c) * CORE_LIGHTEN) for c in colour[:3])
    wide = (np.hypot(*(left - right).T) >= (CORE_MIN_WIDTH if core else np.inf)).tolist()
    # pygame takes sequences of pairs: each array made into lists once, then sliced
    centre, lefts, rights = points.tolist(), left.tolist(), right.tolist()
    pygame.draw.aacircle(surface, colour, centre[0], max(1.0, width_start / 2.0))
    for start, stop in chunks(points):
        for first in range(start, stop - 1, FILL_SEGMENTS):
            last = min(first + FILL_SEGMENTS, stop - 1) + 1
            pygame.draw.polygon(surface, colour, lefts[first:last] + rights[first:last][::-1])
        pygame.draw.aalines(surface, colour, False, lefts[start:stop])
        pygame.draw.aalines(surface, colour, False, rights[start:stop])
        # from one point back: the chunk's fill covered the end of the previous core, which this redraws
        back = max(0, start - 1)
        shown = [point for point, shows in zip(centre[back:stop], wide[back:stop]) if shows]
        if len(shown) >= 2:
            pygame.draw.aalines(surface, lighter, False, shown)
    pygame.draw.aaline(surface, colour, lefts[-1], rights[-1])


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
        run = p[start : start + dash + 1]
        if len(run) >= 2:
            pygame.draw.lines(surface, colour, False, run, width)
