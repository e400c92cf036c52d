"""The help overlay: every control of the game, closed by any key or click."""

from __future__ import annotations

import pygame

from ..render import ui
from .base import Scene

CONTROLS = (
    ("Mouse drag", "draw a rope: start at a ring, end on the climber"),
    ("Wheel  + / -", "more or fewer arcs in the fitted rope"),
    ("Enter  Right click", "make the rope from the fitted curve"),
    ("Backspace", "throw the drawn curve away"),
    ("Left  Right", "walk (the rope is pulled taut and loaded)"),
    ("Space", "let the rope pull you; Space again lets go"),
    ("R", "retry the level"),
    ("G", "show or hide the ghost of each rope's rest shape"),
    ("Esc", "pause (resume, retry, levels, title)"),
    ("H  F1", "this help"),
    ("F11", "fullscreen"),
)

GOAL = "Reach the red flag. A straight rope is too short: loops store length and spring."


class HelpScene(Scene):
    """Drawn over the scene below it, which stays frozen."""

    opaque = False

    def process_event(self, event) -> None:
        if event.type in (pygame.KEYDOWN, pygame.MOUSEBUTTONDOWN):
            self.app.scenes.pop()

    def draw(self, surface, alpha: float) -> None:
        if len(self.app.scenes.visible()) == 1:
            self.app.backdrop.draw(surface)
        ui.shade(surface, 110)
        width, height = surface.get_size()
        rect = pygame.Rect(0, 0, min(860, width - 40), min(590, height - 40))
        rect.center = (width // 2, height // 2)
        ui.panel(surface, rect, alpha=252)
        assets = self.app.assets
        ui.text(surface, assets, "How to play", (rect.centerx, rect.top + 22), 48, anchor="midtop", bold=True)
        ui.text(surface, assets, GOAL, (rect.centerx, rect.top + 70), 24, ui.MUTED, anchor="midtop")
        y = rect.top + 116
        for keys, what in CONTROLS:
            x = rect.left + 36
            for label in keys.split("  "):
                x = ui.key_cap(surface, assets, label, (x, y), 20).right + 8
            ui.text(surface, assets, what, (rect.left + 330, y), 26, anchor="midleft")
            y += 38
        ui.text(surface, assets, "press any key", (rect.centerx, rect.bottom - 14), 22, ui.MUTED, anchor="midbottom")
