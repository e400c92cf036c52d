"""The pause overlay: resume, retry, help, levels, title."""

from __future__ import annotations

import pygame

from ..render import ui
from .base import Scene
from .menu import Menu, MenuItem


class PauseScene(Scene):
    """Drawn over the frozen level; Esc resumes."""

    opaque = False

    def __init__(self, app, play) -> None:
        super().__init__(app)
        self.play = play
        self.menu = Menu([
            MenuItem("Resume", self.resume_play, pygame.K_ESCAPE),
            MenuItem("Retry", self.retry, pygame.K_r),
            MenuItem("Help", self.help, pygame.K_h),
            MenuItem("Levels", self.levels, pygame.K_l),
            MenuItem("Title", self.title, pygame.K_q),
        ], app.assets)

    def resize(self, size) -> None:
        self.menu.center = (size[0] // 2, size[1] // 2 + 30)

    def resume_play(self) -> None:
        self.app.scenes.pop()

    def retry(self) -> None:
        self.app.scenes.pop()
        self.play.retry()

    def help(self) -> None:
        self.app.push_scene("help")

    def levels(self) -> None:
        self.app.reset_scene("title")
        self.app.push_scene("levels")

    def title(self) -> None:
        self.app.reset_scene("title")

    def process_event(self, event) -> None:
        self.menu.process_event(event)

    def draw(self, surface, alpha: float) -> None:
        ui.shade(surface, 120)
        width, height = surface.get_size()
        top = self.menu.rects()[0].top
        ui.text(surface, self.app.assets, "Paused", (width // 2, top - 30), 72, ui.PAPER, anchor="midbottom",
                bold=True, shadow=True)
        self.menu.draw(surface, self.app.assets)
