"""The scene contract and the scene stack (after Tuxemon's state stack).

A scene receives events (:meth:`Scene.process_event`), advances at the fixed
tick (:meth:`Scene.update`, ``dt`` s), and draws (:meth:`Scene.draw`, with
``alpha`` the fraction of the next tick already elapsed). Drawing must not
change game state: the same state and ``alpha`` always draw the same frame,
and a headless run (no drawing at all) reaches the same state.

Only the top scene gets events and ticks. An overlay (``opaque = False``)
is drawn over the scenes below it, which stay frozen; :meth:`pause` and
:meth:`resume` tell a scene when it loses and regains the top.
"""

from __future__ import annotations

import pygame


class Scene:
    """Base class: every hook does nothing; subclasses override what they need.

    Parameters
    ----------
    app : game.app.application.App
        The running game (assets, progress, window size, the stack itself).
    """

    opaque = True

    def __init__(self, app) -> None:
        self.app = app

    def process_event(self, event: pygame.event.Event) -> None:
        """React to one input event (screen coordinates)."""

    def update(self, dt: float) -> None:
        """Advance one fixed tick of ``dt`` seconds."""

    def draw(self, surface: pygame.Surface, alpha: float) -> None:
        """Draw the scene; must not change its state."""

    def pause(self) -> None:
        """Another scene was pushed on top of this one."""

    def resume(self) -> None:
        """This scene is on top again."""

    def resize(self, size: tuple[int, int]) -> None:
        """The window is now ``size`` (width, height) pixels."""


class SceneStack:
    """Scenes, last pushed on top."""

    def __init__(self) -> None:
        self._scenes: list[Scene] = []

    def __len__(self) -> int:
        return len(self._scenes)

    def __iter__(self):
        return iter(list(self._scenes))

    @property
    def top(self) -> Scene | None:
        """The scene receiving input, or None when empty."""
        return self._scenes[-1] if self._scenes else None

    def push(self, scene: Scene) -> Scene:
        """Put ``scene`` on top (the old top is paused)."""
        if self._scenes:
            self._scenes[-1].pause()
        self._scenes.append(scene)
        return scene

    def pop(self) -> Scene | None:
        """Remove the top scene; the one below resumes. Returns the removed scene."""
        if not self._scenes:
            return None
        scene = self._scenes.pop()
        scene.pause()
        if self._scenes:
            self._scenes[-1].resume()
        return scene

    def replace(self, scene: Scene) -> Scene:
        """Swap the top scene for ``scene``."""
        if self._scenes:
            self._scenes.pop().pause()
        self._scenes.append(scene)
        return scene

    def reset(self, scene: Scene) -> Scene:
        """Drop every scene and start again from ``scene``."""
        while self._scenes:
            self._scenes.pop().pause()
        self._scenes.append(scene)
        return scene

    def visible(self) -> list[Scene]:
        """Scenes to draw, bottom first: the top down to the first opaque one."""
        start = 0
        for index in range(len(self._scenes) - 1, -1, -1):
            if self._scenes[index].opaque:
                start = index
                break
        return self._scenes[start:]

    def draw(self, surface: pygame.Surface, alpha: float) -> None:
        """Draw the visible scenes, bottom first."""
        for scene in self.visible():
            scene.draw(surface, alpha)
