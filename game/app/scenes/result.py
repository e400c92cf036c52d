"""The won and lost overlays: the time (and whether it is a best), or why the level was lost."""

from __future__ import annotations

import pygame

from game.sim.level import TICK

from ..render import ui
from .base import Scene
from .menu import Menu, MenuItem


class ResultScene(Scene):
    """Won: next level, retry, levels. Lost: retry, levels."""

    opaque = False

    def __init__(self, app, play, *, won: bool, ticks: int = 0, best: bool = False, detail: str = "") -> None:
        super().__init__(app)
        self.play = play
        self.won = won
        self.ticks = ticks
        self.best = best
        self.detail = detail
        items = []
        if won and self.next_index() is not None:
            items.append(MenuItem("Next level", self.next_level, pygame.K_n))
        items += [MenuItem("Retry", self.retry, pygame.K_r), MenuItem("Levels", self.levels, pygame.K_l)]
        self.menu = Menu(items, app.assets)

    def next_index(self) -> int | None:
        for index in range(self.play.index + 1, len(self.app.levels)):
            if self.app.levels[index].level is not None:
                return index
        return None

    def resize(self, size) -> None:
        self.menu.center = (size[0] // 2, size[1] // 2 + 80)

    def next_level(self) -> None:
        self.app.scenes.pop()
        self.app.replace_scene("play", self.next_index())

    def retry(self) -> None:
        self.app.scenes.pop()
        self.play.retry()

    def levels(self) -> None:
        self.app.reset_scene("title")
        self.app.push_scene("levels")

    def process_event(self, event) -> None:
        if event.type == pygame.KEYDOWN and event.key == pygame.K_ESCAPE:
            self.levels()
            return
        self.menu.process_event(event)

    def draw(self, surface, alpha: float) -> None:
        ui.shade(surface, 100)
        assets = self.app.assets
        width, height = surface.get_size()
        short = self.won and self.play.level.par_time is None
        how, *advice = (self.detail or "the climber fell").split("; ")
        rect = pygame.Rect(0, 0, 720 if advice else 520, 150 if short else 160 + 30 * max(1, len(advice)))
        rect.midbottom = (width // 2, self.menu.rects()[0].top - 20)
        ui.panel(surface, rect)
        if self.won:
            ui.text(surface, assets, "You made it!", (rect.centerx, rect.top + 24), 64, ui.GOOD, anchor="midtop",
                    bold=True)
            line = f"time {ui.format_ticks(self.ticks, TICK)}" + ("   new best!" if self.best else "")
            ui.text(surface, assets, line, (rect.centerx, rect.top + 96), 34, anchor="midtop")
            par = self.play.level.par_time
            if par is not None:
                verdict = "under par!" if self.ticks * TICK <= par else f"par is {par:.1f} s"
                ui.text(surface, assets, verdict, (rect.centerx, rect.top + 140), 26, ui.MUTED, anchor="midtop")
        else:
            ui.text(surface, assets, "Missed!", (rect.centerx, rect.top + 24), 64, ui.BAD, anchor="midtop", bold=True)
            ui.text(surface, assets, how, (rect.centerx, rect.top + 96), 30, anchor="midtop")
            # what to change, as the rules found it (the timing, then the rope)
            for k, line in enumerate(advice):
                ui.text(surface, assets, line, (rect.centerx, rect.top + 136 + 30 * k), 24, ui.MUTED, anchor="midtop")
        self.menu.draw(surface, assets)
