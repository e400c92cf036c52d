"""The HUD never covers a level object, on every level, at 1280x720 and at the smallest window."""

import types

import pygame
import pytest

from game.app.application import MIN_WINDOW, WINDOW_SIZE, load_entries
from game.app.camera import Camera
from game.app.render.hud_layout import level_rects, place, play_hud
from game.app.render.stroke_view import preview_lines
from game.app.editor.testplay import TEST_PLAY_HINT
from game.app.scenes.play import HINTS, KEYS, ROPE_LINES
from game.app.stroke import Preview

ENTRIES = [entry for entry in load_entries() if entry.level is not None]
#: the longest texts the panels show: a test-play loss, a rope refused
MESSAGES = ("missed: came to rest short of the goal   R retries, T or Esc goes back",
            "no rope: the stroke must start on a ring (press inside one)")
ROPE = "rope 1: EI = 123.45 x threshold  held"


def longest_preview() -> list[str]:
    """The preview panel's lines at their longest (a fitted rope whose tip misses the hand)."""
    rod = types.SimpleNamespace(ei=7.5, ei_min_exact=1.0)
    preview = Preview(curve=types.SimpleNamespace(total_length=1234.0), n_arcs=24, error=12.3, suggested=10,
                      problem=None, rod=rod, attached=False)
    draft = types.SimpleNamespace(preview=preview, min_arcs=1, max_arcs=24)
    return [text for text, _ in preview_lines(draft)]


def overlaps(a: pygame.Rect, rects) -> list[pygame.Rect]:
    return [r for r in rects if a.colliderect(r)]


@pytest.mark.parametrize("size", [WINDOW_SIZE, MIN_WINDOW], ids=["1280x720", "smallest"])
@pytest.mark.parametrize("entry", ENTRIES, ids=[e.id for e in ENTRIES])
def test_no_panel_covers_the_level(assets, entry, size):
    level = entry.level
    camera = Camera(level.bounds, size)
    objects = level_rects(level, camera)
    title = f"{len(ENTRIES)}. {level.name}"
    lines = ["0:12.34    best 0:09.87"] + [ROPE] * ROPE_LINES
    for message in MESSAGES:
        for hint in (*HINTS.values(), TEST_PLAY_HINT):
            hud = play_hud(assets, size, objects, title=title, lines=lines, keys=KEYS, message=message, hint=hint)
            drawing = play_hud(assets, size, objects, title=title, lines=lines, message=message,
                               preview=longest_preview())
            for rect in hud.rects() + drawing.rects():
                assert not overlaps(rect, objects), f"{entry.id}: a panel {rect} covers {overlaps(rect, objects)}"
                assert pygame.Rect((0, 0), size).contains(rect), f"{entry.id}: a panel {rect} leaves the window"
            panels = hud.rects()
            for i, a in enumerate(panels):
                assert not overlaps(a, panels[i + 1:]), f"{entry.id}: panels overlap each other"


def test_place_moves_off_what_it_must_not_cover():
    blocker = pygame.Rect(0, 0, 100, 100)
    rect = place((200, 50), (12, 12), (1280, 720), [blocker])
    assert not rect.colliderect(blocker)
    assert rect.top == 12, "a top panel slides along the top edge first"
    assert place((200, 50), (12, 12), (1280, 720)) == pygame.Rect(12, 12, 200, 50)


def test_the_drawn_frame_uses_the_layout(make_app):
    """The play scene draws its title panel where the layout says (checked on the pixels)."""
    from game.app.scenes.play import PlayScene

    app = make_app()
    scene = app.push(PlayScene(app, 1))
    surface = pygame.Surface(app.size)
    scene.draw(surface, 0.0)
    hud = scene.hud(scene.current, app.size)
    border = surface.get_at((hud.title.centerx, hud.title.top + 1))[:3]
    assert max(abs(a - b) for a, b in zip(border, (38, 30, 44))) < 40
