"""Each world's own light over the shared backdrop: world 2 at dusk, world 3 under a moonlit night. Draws only."""

from __future__ import annotations

import pygame

#: RGBA laid over the backdrop, per world (world 1 keeps the plain daylight)
TINTS = {2: (255, 120, 40, 46), 3: (30, 24, 110, 92)}

_CACHE: dict[tuple, pygame.Surface] = {}


def draw_tint(surface: pygame.Surface, world: int) -> None:
    """Lay the world's tint over everything drawn so far (nothing for a world without one)."""
    colour = TINTS.get(world)
    if colour is None:
        return
    key = (surface.get_size(), colour)
    if key not in _CACHE:
        _CACHE.clear()
        veil = pygame.Surface(surface.get_size(), pygame.SRCALPHA)
        veil.fill(colour)
        _CACHE[key] = veil
    surface.blit(_CACHE[key], (0, 0))
