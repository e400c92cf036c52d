"""The sky and hills behind every scene, built once per window size."""

from __future__ import annotations

import numpy as np
import pygame

SKY_TOP = np.array([120, 180, 235], dtype=float)
SKY_BOTTOM = np.array([255, 226, 190], dtype=float)


class Backdrop:
    """A cached background surface of the window's size."""

    def __init__(self, assets) -> None:
        self.assets = assets
        self._surface: pygame.Surface | None = None

    def surface(self, size: tuple[int, int]) -> pygame.Surface:
        """The backdrop for a window of ``size`` (rebuilt only when the size changes)."""
        if self._surface is None or self._surface.get_size() != tuple(size):
            self._surface = self._build(size)
        return self._surface

    def draw(self, target: pygame.Surface) -> None:
        target.blit(self.surface(target.get_size()), (0, 0))

    def _build(self, size: tuple[int, int]) -> pygame.Surface:
        width, height = max(1, size[0]), max(1, size[1])
        t = np.linspace(0.0, 1.0, height)[:, None]
        column = (SKY_TOP * (1.0 - t) + SKY_BOTTOM * t).astype(np.uint8)
        pixels = np.repeat(column[None, :, :], width, axis=0)
        surface = pygame.surfarray.make_surface(pixels)
        hills = self.assets.image("hills")
        scale = max(1.0, height / 720.0)
        band = self.assets.image("hills", (int(hills.get_width() * scale), int(hills.get_height() * scale)))
        for x in range(0, width, band.get_width()):
            surface.blit(band, (x, height - band.get_height()))
        if pygame.display.get_surface() is not None:
            surface = surface.convert()
        return surface
