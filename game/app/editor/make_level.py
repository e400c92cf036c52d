"""``python -m game.app.editor.make_level``: build ``levels/90_editor_made.json`` in the editor only.

Every step goes through the editor as a person would use it, with synthetic
mouse and key events (:class:`~.driver.Driver`): tools chosen by key, blocks
dragged out, polygon vertices clicked, the anchor, climber and goal placed,
settings typed into the property panel, saved with Ctrl+Shift+S. Then the
level is test-played with T: a rope is drawn from the anchor to the hand,
confirmed with Enter, the climber walks left to load it, Space lets the rope
pull, Space again lets go. The first win among a few let-go timings is the
solution; the editor records its replay into ``tests/replays/`` beside the level.

``--levels DIR`` and ``--replays DIR`` write elsewhere (the tests rebuild the
level into a temporary folder and compare it with the committed one).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pygame  # noqa: E402

from game.sim.level import default_levels_dir  # noqa: E402

from ..application import App  # noqa: E402
from ..assets import Assets  # noqa: E402
from .driver import Driver, key_event  # noqa: E402
from .scene import EditorScene  # noqa: E402
from .testplay import TestPlayScene  # noqa: E402

LEVEL_FILE = "90_editor_made.json"
#: (ticks walking left, ticks between the pull and letting go) tried in order
ATTEMPTS = tuple((walk, letgo) for walk in (40, 36, 44) for letgo in (70, 68, 72, 74, 66, 76, 78))
#: ticks a test-play may run after letting go before it counts as a miss
FLIGHT_TICKS = 240


def build(d: Driver) -> None:
    """The level, gesture by gesture, from the editor's empty start."""
    d.press(pygame.K_b)
    d.drag((820, 380), (1200, 420))          # the climber's ledge
    d.drag((380, 100), (660, 140))           # the landing ledge
    d.press(pygame.K_p)
    for corner in ((700, 0), (860, 0), (840, 120), (760, 200)):
        d.click(corner)                      # a rock between the ledges
    d.press(pygame.K_RETURN)
    d.press(pygame.K_a)
    d.click((960, 640))
    d.press(pygame.K_c)
    d.click((1100, 440))
    d.press(pygame.K_o)
    d.drag((400, 140), (640, 320))
    d.press(pygame.K_v)
    for key, text in (("name", "Editor's Leap"), ("par_time", "4"), ("arcs.1", "12"), ("arcs.0", "2"),
                      ("arcs.2", "10"), ("max_length", "380")):
        d.click_screen(field_position(d, key))
        d.type(text)


def field_position(d: Driver, key: str) -> tuple[int, int]:
    for rect, field, _ in d.scene.field_rows():
        if field is not None and field.key == key:
            return rect.right - 20, rect.centery
    raise KeyError(key)


def save_as(d: Driver, path: Path) -> None:
    d.ctrl(pygame.K_s, shift=True)
    d.type(str(path))
    if d.scene.path != path or d.scene.history.dirty:
        raise RuntimeError(f"the editor did not save {path}: {d.scene.status[0]}")


def rope_points(level, hand) -> np.ndarray:
    """A hanging rope from the anchor to the hand (world px)."""
    a, b = np.asarray(level.anchors[0].position, float), np.asarray(hand, float)
    t = np.linspace(0.0, 1.0, 60)[:, None]
    sag = np.hstack((np.zeros_like(t), -0.35 * np.linalg.norm(b - a) * np.sin(np.pi * t)))
    return a + t * (b - a) + sag


def test_play(d: Driver, walk: int, letgo: int):
    """One test-play: the rope, the walk, the pull, letting go; the replay when it was won."""
    d.press(pygame.K_t)
    play = d.app.scenes.top
    if not isinstance(play, TestPlayScene):
        raise RuntimeError(f"test-play did not start: {d.scene.status[0]}")
    d.stroke(rope_points(play.level, play.world.hand))
    d.press(pygame.K_RETURN)
    d.frame([key_event(pygame.K_LEFT)], walk)
    d.frame([key_event(pygame.K_LEFT, False)])
    d.press(pygame.K_SPACE)
    d.frame(ticks=letgo)
    d.press(pygame.K_SPACE)
    for _ in range(FLIGHT_TICKS):
        if d.app.scenes.top is not play:
            break
        d.frame()
    if d.app.scenes.top is play:
        d.press(pygame.K_ESCAPE)
    return d.scene.replay if d.scene.replay_saved is not None else None


def make(levels: Path, replays: Path, data: Path) -> tuple[Path, Path | None]:
    """Build, save and solve the level; returns (level path, replay path or None)."""
    os.environ["SPRINGLINE_DATA_DIR"] = str(data)
    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode((1280, 720))
    assets = Assets(audio=False).load_all()
    app = App(assets, [], (1280, 720), screen=screen, progress_path=data / "progress.json")
    levels.mkdir(parents=True, exist_ok=True)
    level_path = levels / LEVEL_FILE
    replay_path = replays / LEVEL_FILE.replace(".json", ".replay.json")
    d = Driver(app, app.reset(EditorScene(app, None, replay_path=replay_path)))
    build(d)
    save_as(d, level_path)
    for walk, letgo in ATTEMPTS:
        replay = test_play(d, walk, letgo)
        print(f"walk {walk} ticks, let go after {letgo}: {'won' if replay else 'missed'}", file=sys.stderr)
        if replay is not None:
            return level_path, replay_path
    return level_path, None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.editor.make_level", description=__doc__.splitlines()[0])
    parser.add_argument("--levels", type=Path, default=default_levels_dir())
    parser.add_argument("--replays", type=Path, default=default_levels_dir().parent / "tests" / "replays")
    args = parser.parse_args(argv)
    import tempfile

    with tempfile.TemporaryDirectory() as data:
        level_path, replay_path = make(args.levels, args.replays, Path(data))
    print(level_path)
    if replay_path is None:
        print("error: no attempt won; the level has no solution replay", file=sys.stderr)
        return 1
    print(replay_path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
