"""The title screen: the name, a swinging rope with the climber, and the main menu."""

from __future__ import annotations

import math

import numpy as np
import pygame

from game.solver.curve import ArcCurve

from ..render import ui
from ..render.strip import draw_strip
from .base import Scene
from .menu import Menu, MenuItem


class TitleScene(Scene):
    """Play (the first unsolved level), Levels, Help, Quit."""

    def __init__(self, app) -> None:
        super().__init__(app)
        self.time = 0.0
        self.menu = Menu([
            MenuItem("Play", self.play, pygame.K_p),
            MenuItem("Levels", self.levels, pygame.K_l),
            MenuItem("Help", self.help, pygame.K_h),
            MenuItem("Quit", app.quit, pygame.K_q),
        ], app.assets)

    def play(self) -> None:
        index = self.app.next_to_play()
        if index is None:
            self.app.notify("no playable level found in levels/")
            return
        self.app.push_scene("play", index)

    def levels(self) -> None:
        self.app.push_scene("levels")

    def help(self) -> None:
        self.app.push_scene("help")

    def process_event(self, event) -> None:
        if event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE:
            self.app.quit()
            return
        self.menu.process_event(event)

    def update(self, dt: float) -> None:
        self.time += dt

    def resize(self, size) -> None:
        self.menu.center = (size[0] // 2, int(size[1] * 0.62))

    def rope(self, time: float) -> ArcCurve:
        """The decorative rope at ``time`` s: a loop that breathes (drawing only, no physics)."""
        n = 8
        phase = 0.6 * math.sin(time * 1.6)
        curvatures = np.array([0.004, 0.01, 0.02 + 0.004 * phase, 0.03, 0.03, 0.02, 0.006, -0.004]) * (1.0 + 0.15 * phase)
        return ArcCurve((0.0, 0.0), -1.2 + 0.1 * phase, curvatures, np.full(n, 48.0))

    def draw(self, surface, alpha: float) -> None:
        self.app.backdrop.draw(surface)
        width, height = surface.get_size()
        scale = min(width / 1280.0, height / 720.0)
        time = self.time + alpha * (1.0 / 60.0)
        anchor = np.array([width * 0.16, height * 0.12])
        curve = self.rope(time)
        points = curve.sample(120) * scale
        screen_points = anchor + points * np.array([1.0, -1.0])
        draw_strip(surface, ui.INK, screen_points, 14 * scale, 4 * scale)
        plate = self.app.assets.image("anchor", (int(40 * scale), int(40 * scale)))
        surface.blit(plate, plate.get_rect(center=anchor.astype(int)))
        hero = self.app.assets.image("character", (int(64 * scale), int(72 * scale)))
        tip = screen_points[-1]
        surface.blit(hero, hero.get_rect(midtop=(int(tip[0]), int(tip[1] - 34 * scale))))
        ui.text(surface, self.app.assets, "Springline", (width // 2, int(height * 0.2)), int(128 * scale),
                ui.INK, anchor="center", bold=True, shadow=True)
        ui.text(surface, self.app.assets, "draw a rope, let it spring, land on the flag",
                (width // 2, int(height * 0.2 + 70 * scale)), int(32 * scale), ui.INK, anchor="center")
        self.menu.draw(surface, self.app.assets)
        ui.text(surface, self.app.assets, "F11 fullscreen   Esc quit", (width - 16, height - 12), 20,
                ui.INK, anchor="bottomright")
