"""Keyboard to per-tick world input.

Keys are tracked from events (never ``pygame.key.get_pressed``), so a run
fed with synthetic events behaves exactly like one at a keyboard. A key that
goes down and up within one tick still counts as pressed once; strokes the
player confirmed wait here until the next tick takes them.
"""

from __future__ import annotations

import pygame

from game.sim.input import Stroke, TickInput

KEY_NAMES = {
    pygame.K_LEFT: "left",
    pygame.K_a: "left",
    pygame.K_RIGHT: "right",
    pygame.K_d: "right",
    pygame.K_SPACE: "action",
}


class TickInputBuilder:
    """Collects events between ticks; :meth:`take` returns one tick's input."""

    def __init__(self) -> None:
        self._held: set[str] = set()
        self._pressed: set[str] = set()
        self._strokes: list[Stroke] = []

    def key_down(self, key: int) -> bool:
        """Note a key press; True when the key is one the world uses."""
        name = KEY_NAMES.get(key)
        if name is None:
            return False
        if name not in self._held:
            self._pressed.add(name)
        self._held.add(name)
        return True

    def key_up(self, key: int) -> bool:
        """Note a key release; True when the key is one the world uses."""
        name = KEY_NAMES.get(key)
        if name is None:
            return False
        self._held.discard(name)
        return True

    def press(self, name: str) -> None:
        """A one-tick press of a world key (e.g. ``retry``)."""
        self._pressed.add(name)

    def add_stroke(self, stroke: Stroke) -> None:
        """Queue a confirmed stroke for the next tick."""
        self._strokes.append(stroke)

    def release_all(self) -> None:
        """Forget held keys (the window lost focus, or a scene covered the play)."""
        self._held.clear()

    def take(self) -> TickInput:
        """This tick's input; pressed keys and strokes are consumed."""
        tick = TickInput(frozenset(self._held), frozenset(self._pressed), tuple(self._strokes))
        self._pressed.clear()
        self._strokes.clear()
        return tick
