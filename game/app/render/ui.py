"""Text, panels and buttons in the game's look (dark ink on warm paper)."""

from __future__ import annotations

import pygame

INK = (38, 30, 44)
PAPER = (255, 248, 236)
ACCENT = (255, 150, 64)
MUTED = (120, 112, 130)
GOOD = (70, 160, 90)
BAD = (210, 70, 80)
SHADOW = (0, 0, 0, 70)


def text(surface, assets, message: str, pos, size: int = 24, colour=INK, *, anchor: str = "topleft",
         bold: bool = False, shadow: bool = False) -> pygame.Rect:
    """Draw one line of text with its ``anchor`` (a pygame.Rect attribute) at ``pos``."""
    image = rendered(assets, message, size, colour, bold)
    rect = image.get_rect(**{anchor: (int(pos[0]), int(pos[1]))})
    if shadow:
        back = rendered(assets, message, size, (0, 0, 0), bold, 90)
        surface.blit(back, rect.move(2, 2))
    surface.blit(image, rect)
    return rect


_TEXT_CACHE: dict[tuple, pygame.Surface] = {}


def rendered(assets, message: str, size: int, colour, bold: bool = False, alpha: int = 255) -> pygame.Surface:
    """The text rendered once and kept (HUD lines repeat every frame)."""
    key = (id(assets), message, size, tuple(colour), bold, alpha)
    image = _TEXT_CACHE.get(key)
    if image is None:
        if len(_TEXT_CACHE) > 512:
            _TEXT_CACHE.clear()
        image = assets.font(size, bold).render(message, colour)
        if alpha != 255:
            image.set_alpha(alpha)
        _TEXT_CACHE[key] = image
    return image


_PANELS: dict[tuple, pygame.Surface] = {}


def panel(surface, rect, colour=PAPER, alpha: int = 235, border=INK, radius: int = 14) -> pygame.Rect:
    """A rounded translucent panel with a soft shadow.

    Each look and size is drawn once and kept: the HUD's panels are the same
    frame after frame, and making a 300 x 110 one costs 45 us, its blit alone 16
    (timeit, best of 5 x 2000).
    """
    rect = pygame.Rect(rect)
    key = (rect.size, tuple(colour), alpha, None if border is None else tuple(border), radius)
    layer = _PANELS.get(key)
    if layer is None:
        if len(_PANELS) > 64:
            _PANELS.clear()
        layer = pygame.Surface((rect.width + 8, rect.height + 8), pygame.SRCALPHA)
        pygame.draw.rect(layer, SHADOW, pygame.Rect(6, 6, rect.width, rect.height), border_radius=radius)
        pygame.draw.rect(layer, (*colour, alpha), pygame.Rect(0, 0, rect.width, rect.height), border_radius=radius)
        if border is not None:
            pygame.draw.rect(layer, border, pygame.Rect(0, 0, rect.width, rect.height), 3, border_radius=radius)
        _PANELS[key] = layer
    surface.blit(layer, rect.topleft)
    return rect


_VEILS: dict[tuple, pygame.Surface] = {}


def shade(surface, alpha: int = 120) -> None:
    """Darken the whole surface (behind an overlay).

    The veil is made once per window size and alpha: a full-window surface
    made and filled every frame costs about 2 ms at 1280x720, its blit 0.3.
    """
    key = (surface.get_size(), alpha)
    veil = _VEILS.get(key)
    if veil is None:
        if len(_VEILS) > 8:
            _VEILS.clear()
        veil = pygame.Surface(key[0], pygame.SRCALPHA)
        veil.fill((20, 16, 30, alpha))
        _VEILS[key] = veil
    surface.blit(veil, (0, 0))


def button(surface, assets, rect, label: str, *, hot: bool = False, enabled: bool = True) -> pygame.Rect:
    """A menu button; ``hot`` when selected or under the mouse."""
    rect = pygame.Rect(rect)
    fill = ACCENT if hot and enabled else (PAPER if enabled else (220, 214, 208))
    pygame.draw.rect(surface, (0, 0, 0, 60), rect.move(0, 4), border_radius=12)
    pygame.draw.rect(surface, fill, rect, border_radius=12)
    pygame.draw.rect(surface, INK, rect, 3, border_radius=12)
    text(surface, assets, label, rect.center, 30, INK if enabled else MUTED, anchor="center", bold=hot)
    return rect


def key_cap(surface, assets, label: str, pos, size: int = 20) -> pygame.Rect:
    """A keyboard key drawn as a small cap, its left-centre at ``pos``; returns its rect."""
    image = rendered(assets, label, size, INK, True)
    rect = pygame.Rect(0, 0, max(image.get_width() + 14, 28), image.get_height() + 8)
    rect.midleft = (int(pos[0]), int(pos[1]))
    pygame.draw.rect(surface, (200, 192, 186), rect.move(0, 3), border_radius=6)
    pygame.draw.rect(surface, (250, 246, 240), rect, border_radius=6)
    pygame.draw.rect(surface, INK, rect, 2, border_radius=6)
    surface.blit(image, image.get_rect(center=rect.center))
    return rect


def format_ticks(ticks: int, tick_seconds: float) -> str:
    """World ticks as ``m:ss.cc``."""
    seconds = ticks * tick_seconds
    minutes, rest = divmod(seconds, 60.0)
    return f"{int(minutes)}:{rest:05.2f}"
