"""The running game: window size, assets, levels, progress, the scene stack.

:meth:`App.frame` is one frame: events go to the top scene (after the
window's own: quit, resize, fullscreen), the fixed clock releases whole
ticks for the top scene, then the visible scenes draw with the fraction of
the next tick. Headless (``screen=None``) runs the same code without any
drawing, so a headless run and a drawn run of the same events reach the
same state.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pygame

from game.sim.level import TICK, Level, LevelError, list_levels, load_level

from . import progress as progress_store
from .background_fit import BackgroundFits
from .loop import FixedClock
from .render.backdrop import Backdrop
from .scenes import registry
from .scenes.base import Scene, SceneStack

TOAST_TICKS = 240


@dataclass(frozen=True)
class LevelEntry:
    """One level file: its id (the file's stem), its path, and the level or why it failed to load."""

    id: str
    path: Path
    level: Level | None
    problem: str | None = None


def load_entries(folder: Path | None = None) -> list[LevelEntry]:
    """Every level file of ``folder`` (default ``levels/``), broken ones kept with their error."""
    entries = []
    for path in list_levels(folder):
        try:
            entries.append(LevelEntry(path.stem, path, load_level(path)))
        except LevelError as error:
            entries.append(LevelEntry(path.stem, path, None, str(error)))
    # play order: world by world (a stable sort keeps the file order inside a world)
    entries.sort(key=lambda entry: entry.level.teaching.world if entry.level is not None else 0)
    return entries


class App:
    """The game session.

    Parameters
    ----------
    assets : game.app.assets.Assets
        Loaded assets (:meth:`Assets.load_all` already called).
    levels : list of LevelEntry
        The levels in play order.
    size : tuple of 2 ints
        Window size in pixels (also used headless, for mouse-to-world mapping).
    screen : pygame.Surface or None
        The display surface; None runs headless (nothing is drawn).
    progress_path : Path or None
        Where progress lives; None uses the user's data folder.
    background_fits : bool
        Fit previewed strokes in a worker process (:mod:`game.app.background_fit`);
        the game and the editor do, tests and tools need not.
    """

    def __init__(self, assets, levels: list[LevelEntry], size=(1280, 720), *, screen=None,
                 progress_path: Path | None = None, background_fits: bool = False) -> None:
        self.assets = assets
        self.fits = BackgroundFits(enabled=background_fits)
        self.levels = levels
        self.size = (int(size[0]), int(size[1]))
        self.screen = screen
        self.progress_path = progress_path
        loaded = progress_store.load(progress_path)
        self.progress = loaded.progress
        self.assets.muted, self.assets.volume = self.progress.muted, self.progress.volume
        self.scenes = SceneStack()
        self.clock = FixedClock(TICK)
        self.backdrop = Backdrop(assets)
        self.running = True
        self.fullscreen = False
        self.ticks = 0
        self._toasts: list[tuple[str, int]] = []
        if loaded.message:
            self.notify(loaded.message)

    @property
    def headless(self) -> bool:
        return self.screen is None

    @property
    def level_ids(self) -> list[str]:
        return [entry.id for entry in self.levels]

    def next_to_play(self) -> int | None:
        """Index of the level to play next: the first unlocked, unsolved, loadable one (else the first loadable).

        None when no level loads.
        """
        ids = self.level_ids
        playable = [i for i, entry in enumerate(self.levels) if entry.level is not None]
        unsolved = [i for i in playable if not self.progress.solved(ids[i]) and self.progress.unlocked(ids, i)]
        return unsolved[0] if unsolved else playable[0] if playable else None

    # --------------------------------------------------------------- frame
    def frame(self, events, elapsed: float) -> int:
        """Handle ``events``, run the ticks ``elapsed`` seconds are worth, draw; return the ticks run."""
        for event in events:
            if not self._window_event(event) and self.scenes.top is not None:
                self.scenes.top.process_event(event)
        ticks = self.clock.advance(elapsed)
        for _ in range(ticks):
            self.tick()
        if self.screen is not None:
            self.draw(self.screen, self.clock.alpha)
        return ticks

    def tick(self) -> None:
        """One fixed tick of the top scene (and of the message timers)."""
        self.ticks += 1
        self._toasts = [(text, until) for text, until in self._toasts if until > self.ticks]
        if self.scenes.top is not None:
            self.scenes.top.update(TICK)
        if not self.scenes:
            self.running = False

    def draw(self, surface: pygame.Surface, alpha: float) -> None:
        """Draw the visible scenes and any messages; changes no game state."""
        self.scenes.draw(surface, alpha)
        self._draw_toasts(surface)

    def _window_event(self, event) -> bool:
        if event.type == pygame.QUIT:
            self.running = False
            return True
        if event.type in (pygame.VIDEORESIZE, pygame.WINDOWSIZECHANGED):
            size = (event.w, event.h) if event.type == pygame.VIDEORESIZE else (event.x, event.y)
            self.resize(size)
            return True
        if event.type == pygame.KEYDOWN and (
            event.key == pygame.K_F11 or (event.key == pygame.K_RETURN and event.mod & pygame.KMOD_ALT)
        ):
            self.toggle_fullscreen()
            return True
        return False

    # ------------------------------------------------------------- window
    def resize(self, size) -> None:
        """The window is now ``size``: every scene re-frames its camera."""
        size = (max(MIN_WINDOW[0], int(size[0])), max(MIN_WINDOW[1], int(size[1])))
        if self.screen is not None:
            current = pygame.display.get_surface()
            if current is not None:
                self.screen = current
                size = current.get_size()
        self.size = size
        for scene in self.scenes:
            scene.resize(size)

    def toggle_fullscreen(self) -> None:
        """Switch between a window and fullscreen (desktop resolution)."""
        if self.screen is None:
            return
        self.fullscreen = not self.fullscreen
        if self.fullscreen:
            self.screen = pygame.display.set_mode((0, 0), pygame.FULLSCREEN)
        else:
            self.screen = pygame.display.set_mode(WINDOW_SIZE, pygame.RESIZABLE)
        self.resize(self.screen.get_size())

    # -------------------------------------------------------------- state
    def push(self, scene: Scene) -> Scene:
        scene.resize(self.size)
        return self.scenes.push(scene)

    def push_scene(self, name: str, *args, **kwargs) -> Scene:
        """Make the scene ``name`` (see :mod:`game.app.scenes.registry`) with these arguments and push it."""
        return self.push(registry.make(name, self, *args, **kwargs))

    def replace_scene(self, name: str, *args, **kwargs) -> Scene:
        """Make the scene ``name`` and swap it for the top scene."""
        return self.replace(registry.make(name, self, *args, **kwargs))

    def reset_scene(self, name: str, *args, **kwargs) -> Scene:
        """Drop every scene and start again from a new scene ``name``."""
        return self.reset(registry.make(name, self, *args, **kwargs))

    def replace(self, scene: Scene) -> Scene:
        scene.resize(self.size)
        return self.scenes.replace(scene)

    def reset(self, scene: Scene) -> Scene:
        scene.resize(self.size)
        return self.scenes.reset(scene)

    def quit(self) -> None:
        self.running = False

    def notify(self, message: str) -> None:
        """Show a one-line message at the top of the screen for a few seconds."""
        self._toasts.append((message, self.ticks + TOAST_TICKS))

    def record_win(self, level_id: str, ticks: int, stars: frozenset = frozenset({"won"})) -> bool:
        """Note a win and its stars and save progress (a failed save is a message, not an error)."""
        best = self.progress.record_win(level_id, ticks, stars)
        try:
            progress_store.save(self.progress, self.progress_path)
        except OSError as error:
            self.notify(f"progress not saved: {error.strerror or error}")
        return best

    def _draw_toasts(self, surface) -> None:
        from .render import ui

        y = 12
        for message, _ in self._toasts[-3:]:
            font = self.assets.font(24)
            width = font.size(message)[0] + 32
            rect = pygame.Rect(0, y, width, 36)
            rect.centerx = surface.get_width() // 2
            ui.panel(surface, rect, radius=10)
            ui.text(surface, self.assets, message, rect.center, 24, anchor="center")
            y += 44


WINDOW_SIZE = (1280, 720)
#: the smallest window the game supports: its HUD still leaves every level object clear (tested)
MIN_WINDOW = (960, 540)
