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
