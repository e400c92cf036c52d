"""The game's text font: pygame's bundled face, rendered large and scaled down.

At HUD sizes SDL_ttf (``pygame.font``) hints every glyph and rounds each
advance to a whole pixel on its own; with the bundled face that widens the
narrow "t" by up to a pixel, which reads as a space ("ghost s", "fit ted",
"st raight", "short :"). ``pygame.freetype`` rounds the same way at these
sizes (both were compared in saved PNGs). Rendering at :data:`OVERSAMPLE`
times the size makes each rounding a third of a pixel on screen, and
smoothscaling down keeps the edges antialiased: the gaps go. Text is cached
by :func:`game.app.render.ui.rendered`, so the larger render costs once.
"""

from __future__ import annotations

import math

import pygame

#: text is rendered this many times larger, then scaled down
OVERSAMPLE = 3


class Font:
    """The bundled face at ``size`` px (the metrics of ``pygame.font.Font(None, size)``); ``bold`` emboldens.

    Offers the two calls the game makes of a font: :meth:`size` and :meth:`render`.
    """

    def __init__(self, size: int, bold: bool = False) -> None:
        if not pygame.font.get_init():
            pygame.font.init()
        self._large = pygame.font.Font(None, int(size) * OVERSAMPLE)
        self._large.set_bold(bold)
        self._height = math.ceil(self._large.get_height() / OVERSAMPLE)

    def size(self, text: str) -> tuple[int, int]:
        """Width and height (px) of ``text`` rendered in one line."""
        return max(1, math.ceil(self._large.size(text)[0] / OVERSAMPLE)), self._height

    def render(self, text: str, colour) -> pygame.Surface:
        """``text`` in ``colour``, antialiased, on a transparent surface of :meth:`size`."""
        return pygame.transform.smoothscale(self._large.render(text, True, colour), self.size(text))
