"""Save PNGs of real game frames (dummy video driver) for the README.

``python -m game.app.screenshots [--out DIR] [--levels DIR]`` writes, into
``assets/screenshots/`` by default:

- ``title.png``: the title screen;
- ``levels.png``: level select (with the first level solved);
- ``drawing.png``: level 1 with a looping stroke drawn with synthetic mouse
  events and its fitted arcs previewed (gates, error, suggested N);
- ``flight.png``: level 1 replayed from its solution in ``tests/replays/``,
  caught while the rope flings the climber;
- ``help.png``: the help overlay over the play screen.

Every frame goes through :meth:`App.frame`, the same path as the game.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import numpy as np  # noqa: E402
import pygame  # noqa: E402

from .application import App, load_entries  # noqa: E402
from .assets import ASSET_DIR, Assets  # noqa: E402

FRAME = 1.0 / 60.0
SIZE = (1280, 720)
#: ticks after letting go at which flight.png is taken
FLYING_TICKS = 12


def loop_stroke(start, end, loops: int = 1, radius: float = 60.0, n: int = 120) -> np.ndarray:
    """World points from ``start`` to ``end`` with ``loops`` loops on the way (a drawn rope).

    The path sags below the straight line, like a hanging rope, and the
    loops are circles of ``radius`` traversed in the middle third.
    """
    t = np.linspace(0.0, 1.0, n)[:, None]
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    sag = np.hstack((np.zeros_like(t), -0.35 * np.linalg.norm(b - a) * np.sin(math.pi * t)))
    u = np.clip((t - 1.0 / 3.0) * 3.0, 0.0, 1.0)
    phase = 2.0 * math.pi * loops * u
    circle = radius * np.hstack((np.sin(phase), 1.0 - np.cos(phase)))
    return a + t * (b - a) + sag + circle


def mouse_events(points_screen) -> list[pygame.event.Event]:
    """A left-button drag through ``points_screen`` (press, moves, release)."""
    pts = [tuple(int(round(v)) for v in p) for p in points_screen]
    events = [pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=pts[0], button=1)]
    events += [pygame.event.Event(pygame.MOUSEMOTION, pos=p, rel=(0, 0), buttons=(1, 0, 0)) for p in pts[1:]]
    events.append(pygame.event.Event(pygame.MOUSEBUTTONUP, pos=pts[-1], button=1))
    return events


def draw_on(app, scene, points_world) -> None:
    """Feed a drag through world points to the play scene, one frame per few points."""
    screen_points = scene.camera.to_screen(np.asarray(points_world))
    events = mouse_events(screen_points)
    for start in range(0, len(events), 6):
        app.frame(events[start : start + 6], FRAME)


def make_app(screen, levels_dir: Path | None, data_dir: Path) -> App:
    assets = Assets(audio=False).load_all()
    return App(assets, load_entries(levels_dir), SIZE, screen=screen, progress_path=data_dir / "progress.json")


def take(out: Path, levels_dir: Path | None = None) -> list[Path]:
    """Render every screenshot into ``out``; returns the written files."""
    from .scenes.help import HelpScene
    from .scenes.level_select import LevelSelectScene
    from .scenes.play import PlayScene
    from .scenes.title import TitleScene

    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode(SIZE)
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def save(name: str) -> None:
        path = out / name
        pygame.image.save(screen, str(path))
        written.append(path)

    with tempfile.TemporaryDirectory() as data:
        app = make_app(screen, levels_dir, Path(data))
        app.reset(TitleScene(app))
        for _ in range(40):
            app.frame([], FRAME)
        save("title.png")
        if app.levels:
            app.progress.record_win(app.levels[0].id, 754)
        app.push(LevelSelectScene(app))
        app.frame([], FRAME)
        save("levels.png")
        app.progress.best_ticks.clear()

        scene = app.reset(PlayScene(app, 0))
        app.frame([], FRAME)
        level = scene.level
        stroke = loop_stroke(level.anchors[0].position, scene.world.hand, loops=1)
        draw_on(app, scene, stroke)
        app.frame([], FRAME)
        save("drawing.png")

        app.push(HelpScene(app))
        app.frame([], FRAME)
        save("help.png")
        app.scenes.pop()

        flight = fly(app, scene)
        if flight:
            save("flight.png")
    return written


def fly(app, scene) -> bool:
    """Replay level 1's solution into the play scene until the climber is in the air; True when caught."""
    from game.sim.replay import solution_replays

    replays, problems = solution_replays(scene.entry.path.name)
    for problem in problems:
        print(f"replay skipped: {problem}", file=sys.stderr)
    if not replays:
        print(f"flight.png skipped: no replay of {scene.entry.path.name} in tests/replays/", file=sys.stderr)
        return False
    replay = replays[0]
    scene.draft.discard()
    scene.restart(seed=replay.seed)
    input_at = replay.tick_inputs()
    flying = 0
    for tick in range(replay.ticks):
        scene.step_with(input_at(tick))
        if scene.world.phase == "flying":
            flying += 1
            if flying == FLYING_TICKS:
                app.draw(app.screen, 0.0)
                return True
        if scene.world.rules.finished:
            break
    print("flight.png skipped: the replay never let go of the rope", file=sys.stderr)
    return False


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.screenshots", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ASSET_DIR / "screenshots")
    parser.add_argument("--levels", type=Path, default=None, help="levels folder (default: levels/)")
    args = parser.parse_args(argv)
    for path in take(args.out, args.levels):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
