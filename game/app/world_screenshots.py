"""Save one PNG per world (dummy video driver): a level of each world replayed from its solution, mid-flight.

``python -m game.app.world_screenshots [--out DIR]`` writes ``world1.png``,
``world2.png`` ... into ``assets/screenshots/`` by default: for each world,
its first level whose solution replay in ``tests/replays/`` lets go, caught a
few ticks after letting go. Every frame goes through the play scene and
:meth:`App.draw`, the same path as the game.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import pygame  # noqa: E402

from .assets import ASSET_DIR  # noqa: E402
from .screenshots import SIZE, fly, make_app  # noqa: E402


def take(out: Path) -> list[Path]:
    """Render a screenshot of each world into ``out``; returns the written files."""
    from .scenes.play import PlayScene

    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode(SIZE)
    out.mkdir(parents=True, exist_ok=True)
    written, done = [], set()
    with tempfile.TemporaryDirectory() as data:
        app = make_app(screen, None, Path(data))
        for index, entry in enumerate(app.levels):
            world = entry.level.teaching.world if entry.level is not None else None
            if world is None or world in done:
                continue
            scene = app.reset(PlayScene(app, index))
            if fly(app, scene):
                path = out / f"world{world}.png"
                pygame.image.save(screen, str(path))
                written.append(path)
                done.add(world)
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.world_screenshots", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ASSET_DIR / "screenshots")
    args = parser.parse_args(argv)
    for path in take(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
