"""A vertical list of buttons driven by mouse and keyboard, shared by menu scenes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import pygame

from ..render import ui


@dataclass
class MenuItem:
    label: str
    action: Callable[[], None]
    key: int | None = None


class Menu:
    """Buttons centred on ``center``; Up/Down/Enter, the mouse, or each item's hot key.

    ``assets``, when given, plays the click sound on every choice.
    """

    WIDTH, HEIGHT, GAP = 300, 56, 14

    def __init__(self, items: list[MenuItem], assets=None) -> None:
        self.assets = assets
        self.items = items
        self.selected = 0
        self.center = (640, 400)

    def rects(self) -> list[pygame.Rect]:
        total = len(self.items) * (self.HEIGHT + self.GAP) - self.GAP
        top = self.center[1] - total // 2
        rects = []
        for index in range(len(self.items)):
            rect = pygame.Rect(0, 0, self.WIDTH, self.HEIGHT)
            rect.midtop = (self.center[0], top + index * (self.HEIGHT + self.GAP))
            rects.append(rect)
        return rects

    def process_event(self, event) -> bool:
        """Handle an event; True when it was the menu's."""
        if event.type == pygame.KEYDOWN:
            if event.key in (pygame.K_UP, pygame.K_w):
                self.selected = (self.selected - 1) % len(self.items)
                return True
            if event.key in (pygame.K_DOWN, pygame.K_s, pygame.K_TAB):
                self.selected = (self.selected + 1) % len(self.items)
                return True
            if event.key in (pygame.K_RETURN, pygame.K_KP_ENTER):
                self.choose(self.items[self.selected])
                return True
            for item in self.items:
                if item.key is not None and event.key == item.key:
                    self.choose(item)
                    return True
        elif event.type == pygame.MOUSEMOTION:
            for index, rect in enumerate(self.rects()):
                if rect.collidepoint(event.pos):
                    self.selected = index
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
            for index, rect in enumerate(self.rects()):
                if rect.collidepoint(event.pos):
                    self.selected = index
                    self.choose(self.items[index])
                    return True
        return False

    def choose(self, item: MenuItem) -> None:
        if self.assets is not None:
            self.assets.play("click")
        item.action()

    def draw(self, surface, assets) -> None:
        for index, (item, rect) in enumerate(zip(self.items, self.rects())):
            ui.button(surface, assets, rect, item.label, hot=index == self.selected)
