"""Text is laid out without per-glyph rounding (the gaps after "t": "ghost s", "fit ted")."""

import pygame
import pytest

from game.app.render.font import Font

LINE = "ghosts straight fitted short: retry"


def scale_free_width(size: int) -> float:
    """The line's width at ``size`` px as the face's design gives it (laid out 10x larger, scaled back)."""
    return pygame.font.Font(None, size * 10).size(LINE)[0] / 10.0


@pytest.mark.parametrize("size", [16, 20, 22, 24, 28])
def test_width_follows_the_face_not_rounded_glyphs(display, size):
    # pygame.font alone is 3 % to 10 % wider here: each hinted "t" rounds up
    assert abs(Font(size).size(LINE)[0] - scale_free_width(size)) <= 0.015 * scale_free_width(size)


def test_render_is_the_measured_size_and_keeps_the_colour(display):
    font = Font(24, bold=True)
    image = font.render(LINE, (200, 10, 10))
    assert image.get_size() == font.size(LINE)
    rect = image.get_bounding_rect()
    assert rect.width > 0.9 * image.get_width()
    inked = [image.get_at((x, rect.centery)) for x in range(rect.left, rect.right)]
    darkest = max(inked, key=lambda c: c.a)
    assert darkest.a > 200 and darkest.r > 150 and darkest.g < 60
