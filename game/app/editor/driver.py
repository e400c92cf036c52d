"""Drive the editor with synthetic pygame events, one :meth:`App.frame` per gesture.

Used by the tests and by :mod:`.make_level` (which builds a level of
``levels/`` through the editor only): every action goes through the same
event path as a person at the mouse and keyboard.
"""

from __future__ import annotations

import numpy as np
import pygame

FRAME = 1.0 / 60.0


def key_event(key: int, down: bool = True, mod: int = 0, text: str = "") -> pygame.event.Event:
    kind = pygame.KEYDOWN if down else pygame.KEYUP
    return pygame.event.Event(kind, key=key, mod=mod, unicode=text if down else "")


def button_event(pos, button: int = 1, down: bool = True) -> pygame.event.Event:
    kind = pygame.MOUSEBUTTONDOWN if down else pygame.MOUSEBUTTONUP
    return pygame.event.Event(kind, pos=tuple(int(v) for v in pos), button=button)


def motion_event(pos, buttons=(1, 0, 0)) -> pygame.event.Event:
    return pygame.event.Event(pygame.MOUSEMOTION, pos=tuple(int(v) for v in pos), rel=(0, 0), buttons=buttons)


class Driver:
    """Synthetic input for ``app`` whose top scene is (or goes back to) the editor ``scene``."""

    def __init__(self, app, scene) -> None:
        self.app = app
        self.scene = scene

    def frame(self, events=(), ticks: int = 1) -> None:
        self.app.frame(list(events), FRAME)
        for _ in range(ticks - 1):
            self.app.frame([], FRAME)

    def screen(self, world) -> tuple[int, int]:
        """Screen pixel of a world point in the editor's current view."""
        x, y = self.scene.camera().point(world)
        rect = self.scene.canvas_rect()
        return x + rect.left, y + rect.top

    def press(self, key: int, mod: int = 0, text: str = "") -> None:
        self.frame([key_event(key, mod=mod, text=text), key_event(key, down=False, mod=mod)])

    def ctrl(self, key: int, shift: bool = False) -> None:
        mod = pygame.KMOD_LCTRL | (pygame.KMOD_LSHIFT if shift else 0)
        self.press(key, mod)

    def type(self, text: str) -> None:
        """Type ``text`` then Enter."""
        events = []
        for char in text:
            code = pygame.key.key_code(char) if char.isalnum() else ord(char)
            events += [key_event(code, text=char), key_event(code, down=False)]
        self.frame(events)
        self.press(pygame.K_RETURN)

    def click(self, world, button: int = 1) -> None:
        """Click at a world point."""
        self.click_screen(self.screen(world), button)

    def click_screen(self, pos, button: int = 1) -> None:
        self.frame([motion_event(pos, (0, 0, 0)), button_event(pos, button), button_event(pos, button, down=False)])

    def drag(self, start, end, steps: int = 6, shift: bool = False) -> None:
        """A left-button drag between two world points (Shift held when ``shift``)."""
        a, b = np.array(self.screen(start), float), np.array(self.screen(end), float)
        events = [key_event(pygame.K_LSHIFT)] if shift else []
        events.append(button_event(a))
        events += [motion_event(a + (b - a) * t) for t in np.linspace(0.0, 1.0, steps)[1:]]
        events.append(button_event(b, down=False))
        if shift:
            events.append(key_event(pygame.K_LSHIFT, down=False))
        self.frame(events)

    def stroke(self, world_points, per_frame: int = 6) -> None:
        """A left-button drag through world points spread over frames (drawing a rope in test-play)."""
        scene = self.app.scenes.top
        points = scene.camera.to_screen(np.asarray(world_points, dtype=float))
        events = [button_event(points[0])] + [motion_event(p) for p in points[1:]] + [button_event(points[-1], down=False)]
        for start in range(0, len(events), per_frame):
            self.frame(events[start:start + per_frame])
