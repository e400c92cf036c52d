"""``python -m game.app.editor.screenshot [--out FILE]``: a real frame of the editor as a PNG.

The editor opens on ``levels/90_editor_made.json`` (built on the spot with
:func:`.make_level.build` if the file is missing), the climber's ledge is
selected (its handles and properties showing) and a polygon is half placed,
then one frame goes through :meth:`App.frame` with the dummy video driver and
is saved (default ``assets/screenshots/editor.png``).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import pygame  # noqa: E402

from game.sim.level import LevelError, default_levels_dir, load_level  # noqa: E402

from ..application import App  # noqa: E402
from ..assets import ASSET_DIR, Assets  # noqa: E402
from .driver import Driver, motion_event  # noqa: E402
from .make_level import LEVEL_FILE, build  # noqa: E402
from .scene import EditorScene  # noqa: E402

SIZE = (1280, 720)


def take(out: Path) -> Path:
    """Render the editor frame into ``out``."""
    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode(SIZE)
    with tempfile.TemporaryDirectory() as data:
        os.environ["SPRINGLINE_DATA_DIR"] = data
        app = App(Assets(audio=False).load_all(), [], SIZE, screen=screen, progress_path=Path(data) / "p.json")
        path = default_levels_dir() / LEVEL_FILE
        try:
            level = load_level(path)
        except LevelError:
            level = None
        d = Driver(app, app.reset(EditorScene(app, path, level)))
        if level is None:
            build(d)
        d.click((1010, 400))
        d.press(pygame.K_p)
        for corner in ((180, 300), (300, 280)):
            d.click(corner)
        d.frame([motion_event(d.screen((260, 400)), (0, 0, 0))])
        d.frame()
        out.parent.mkdir(parents=True, exist_ok=True)
        pygame.image.save(screen, str(out))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.editor.screenshot", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ASSET_DIR / "screenshots" / "editor.png")
    args = parser.parse_args(argv)
    print(take(args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
