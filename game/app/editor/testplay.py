"""Test-play: the game's own play scene on the level being edited, recording a solution replay.

:class:`TestPlayScene` is the app's :class:`~game.app.scenes.play.PlayScene`
given a one-level view of the app (so it plays the edited level, not one of
``levels/``, and records no progress). It keeps every tick's input; when the
level is won, the same input is fed again through the world's
:class:`~game.sim.replay.Recorder` on a fresh world, the re-run must end in
the same exact state hash (so the replay reproduces what was played), and the
editor gets the :class:`~game.sim.replay.Replay`. Esc or T goes back to the
editor; a loss says why and R retries, without leaving.
"""

from __future__ import annotations

import pygame

from game.sim.replay import Recorder, Replay
from game.sim.world import World

from ..application import LevelEntry
from ..render import ui
from ..scenes.play import PlayScene

BACK_KEYS = (pygame.K_ESCAPE, pygame.K_t)
#: the hint when the play scene has none
TEST_PLAY_HINT = "Test play: T or Esc back to the editor"


class PlayApp:
    """The app as the play scene sees it during a test-play: one level, no progress kept."""

    def __init__(self, app, entry: LevelEntry) -> None:
        self._app = app
        self.levels = [entry]

    @property
    def level_ids(self) -> list[str]:
        return [entry.id for entry in self.levels]

    def record_win(self, level_id: str, ticks: int) -> bool:
        return False

    def __getattr__(self, name: str):
        return getattr(self._app, name)


def record(level, level_file: str, inputs) -> tuple[Replay, str]:
    """The replay of ``inputs`` (one TickInput per tick from a fresh world) and the final state hash."""
    recorder = Recorder(World(level, seed=0), level_file)
    for tick_input in inputs:
        recorder.step(tick_input)
    return recorder.finish(), recorder.world.state_hash()


class TestPlayScene(PlayScene):
    """The edited level in play; ``on_done(replay or None)`` is called when going back to the editor.

    Parameters
    ----------
    app : App
    level : Level
    level_file : str
        The level's file name (what the replay names).
    on_done : callable
        ``on_done(replay, note)``: the recorded :class:`Replay` after a win (None when the player
        went back without one, or when the re-run did not reproduce the play: then ``note`` says so).
    """

    __test__ = False

    def __init__(self, app, level, level_file: str, on_done) -> None:
        entry = LevelEntry(level_file.removesuffix(".json"), None, level)
        super().__init__(PlayApp(app, entry), 0)
        self.level_file = level_file
        self.on_done = on_done
        self.inputs: list = []
        self.done = False

    def step_with(self, tick_input) -> None:
        self.inputs.append(tick_input)
        super().step_with(tick_input)

    def key_down(self, key: int) -> None:
        if key in BACK_KEYS:
            self.leave(None)
        else:
            super().key_down(key)

    def on_event(self, event) -> None:
        if event.kind == "won":
            self.app.assets.play("win")
            replay = self.solution()
            self.leave(replay, "" if replay else "the play could not be recorded: its re-run ended elsewhere")
        elif event.kind == "lost":
            self.app.assets.play("lose")
            self.say(f"missed: {event.detail}   R retries, T or Esc goes back", ui.BAD)
        else:
            super().on_event(event)

    def solution(self) -> Replay | None:
        """The replay of this play when a fresh re-run of its input ends in exactly the state just reached."""
        replay, final_hash = record(self.level, self.level_file, self.inputs)
        if final_hash != self.world.state_hash() or replay.outcome != "won":
            return None
        return replay

    def leave(self, replay: Replay | None, note: str = "") -> None:
        if self.done:
            return
        self.done = True
        self.app.scenes.pop()
        self.on_done(replay, note)

    def hint(self) -> str:
        text = super().hint()
        return text or TEST_PLAY_HINT
