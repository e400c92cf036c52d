"""Rope strips have antialiased edges (pixels blended between the rope and what is under it)."""

import numpy as np
import pygame

from game.app.render.strip import draw_strip

BACK, ROPE = (255, 255, 255), (52, 36, 40)


def test_strip_edges_are_blended(display):
    surface = pygame.Surface((200, 120))
    surface.fill(BACK)
    t = np.linspace(0.0, 1.0, 96)
    points = np.stack((20 + 160 * t, 60 + 30 * np.sin(3.0 * t)), axis=1)  # a gentle slope: stepped without AA
    draw_strip(surface, ROPE, points, 9.0, 3.0)
    pixels = pygame.surfarray.array3d(surface).reshape(-1, 3)
    inked = np.any(pixels != BACK, axis=1)
    blended = inked & np.any(pixels != ROPE, axis=1)
    # the two edges run about 2 x 170 px; without antialiasing none is blended
    assert blended.sum() > 170, f"only {blended.sum()} blended pixels"
    assert (inked & ~blended).sum() > 600, "the strip is still filled"



def segments(*corners, per=24):
    """A polyline through ``corners``, each stretch cut into ``per`` points."""
    runs = [np.linspace(a, b, per, endpoint=False) for a, b in zip(corners[:-1], corners[1:])]
    return np.concatenate(runs + [np.array(corners[-1:], dtype=float)])


def test_where_a_strip_crosses_itself_the_later_strand_passes_over(display):
    surface = pygame.Surface((200, 200))
    surface.fill(BACK)
    # right along y = 100, up, left, then down across the first stretch at x = 100
    path = segments((20, 100), (150, 100), (150, 40), (100, 40), (100, 180))
    draw_strip(surface, ROPE, path, 9.0, 9.0)
    pixels = pygame.surfarray.array3d(surface).astype(int)  # [x, y]
    core = pixels.sum(axis=2) > sum(ROPE) + 60
    assert core[58:63, 99:102].any(), "away from the crossing the first stretch shows its lighter core"
    assert core[99:102, 99:102].any(), "the later strand's core runs on across the crossing"
    assert not core[96, 98:103].any() and not core[104, 98:103].any(), "the first stretch's core is hidden there"


def test_a_strip_filled_in_short_pieces_covers_what_one_polygon_covers(display):
    """The fill is cut into polygons of FILL_SEGMENTS segments (faster in pygame): no gap at the cuts."""
    from game.app.render.strip import FILL_SEGMENTS, strip_outline

    t = np.linspace(0.0, 1.0, 96)
    points = np.stack((30 + 140 * t, 20 + 160 * t + 25 * np.sin(9.0 * t)), axis=1)  # steep, wavy: many scanlines
    left, right = strip_outline(points, 12.0, 4.0)
    assert len(points) > 4 * FILL_SEGMENTS
    whole = pygame.Surface((200, 200))
    whole.fill(BACK)
    pygame.draw.polygon(whole, ROPE, np.concatenate((left, right[::-1])).tolist())
    drawn = pygame.Surface((200, 200))
    drawn.fill(BACK)
    draw_strip(drawn, ROPE, points, 12.0, 4.0, core=False)
    filled = np.all(pygame.surfarray.array3d(whole) == ROPE, axis=2)
    inked = np.any(pygame.surfarray.array3d(drawn) != BACK, axis=2)
    missed = filled & ~inked
    assert filled.sum() > 1000
    assert missed.sum() <= 2, f"{missed.sum()} pixels of the polygon left unfilled, e.g. {np.argwhere(missed)[:5].tolist()}"
