"""``python -m game edit [LEVEL] [--replay PATH] [--size WxH]``: the level editor.

``LEVEL`` is a level file, or the name of one in ``levels/`` (``03_arch`` or
``03_arch.json``); a file that does not exist yet is created on the first
save. Without ``LEVEL`` the editor starts a new, unsaved level. Errors
before the window opens (a level that does not load, no display, missing
assets) print one line and exit 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame  # noqa: E402

from game.sim.level import Level, LevelError, default_levels_dir, load_level  # noqa: E402

from ..application import WINDOW_SIZE, App, load_entries  # noqa: E402
from ..assets import AssetError, Assets  # noqa: E402
from ..loop import run  # noqa: E402


def window_size(text: str) -> tuple[int, int]:
    """``WxH`` (at least 640x400: the tool bar and panel need room)."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1280x720, not {text!r}") from None
    if width < 640 or height < 400:
        raise argparse.ArgumentTypeError("the editor window must be at least 640x400")
    return width, height


def find_level_path(name: str) -> Path:
    """The file meant by ``name``: a path as given, else a level of ``levels/`` (``.json`` optional)."""
    path = Path(name).expanduser()
    if path.exists() or len(path.parts) > 1:
        return path
    folder = default_levels_dir()
    for candidate in (folder / name, folder / f"{name}.json"):
        if candidate.exists():
            return candidate
    return folder / (name if name.endswith(".json") else f"{name}.json")


def load_for_editing(name) -> tuple[Path | None, Level | None]:
    """(path, level) to open: ``level`` None for a file still to be created; raises ValueError with one line."""
    if name is None:
        return None, None
    path = find_level_path(str(name))
    if not path.exists():
        return path, None
    if path.is_dir():
        raise ValueError(f"{path} is a folder, not a level file")
    try:
        return path, load_level(path)
    except LevelError as error:
        raise ValueError(str(error)) from None


def parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m game edit", description="Springline's level editor.")
    parser.add_argument("level", nargs="?", default=None, help="level file or name in levels/ (default: a new level)")
    parser.add_argument("--replay", type=Path, default=None,
                        help="where test-play solutions are saved (default tests/replays/<level>.replay.json)")
    parser.add_argument("--size", type=window_size, default=WINDOW_SIZE, help="window size, e.g. 1280x720")
    return parser.parse_args(argv)


def build_app(args: argparse.Namespace, screen, path: Path | None, level: Level | None) -> App:
    """The App with the editor as its only scene (leaving the editor quits)."""
    from .scene import EditorScene

    assets = Assets(audio=False).load_all()
    size = screen.get_size() if screen is not None else args.size
    app = App(assets, load_entries(), size, screen=screen)
    app.reset(EditorScene(app, path, level, replay_path=args.replay))
    return app


def main(argv: list[str] | None = None) -> int:
    """Open the editor window; returns the exit status."""
    args = parse(list(sys.argv[1:] if argv is None else argv))
    try:
        path, level = load_for_editing(args.level)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    try:
        pygame.display.init()
        pygame.font.init()
        pygame.display.set_caption("Springline editor")
        screen = pygame.display.set_mode(args.size, pygame.RESIZABLE)
    except pygame.error as error:
        print(f"error: cannot open a window ({error})", file=sys.stderr)
        return 2
    try:
        app = build_app(args, screen, path, level)
    except (pygame.error, FileNotFoundError):
        print("error: assets are missing; run `python -m game.app.make_assets`", file=sys.stderr)
        return 2
    except AssetError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    try:
        run(app)
    finally:
        pygame.quit()
    return 0
