"""``python -m game edit [LEVEL] [--replay PATH] [--size WxH]``: the level editor.

``LEVEL`` is a level file, or the name of one in ``levels/`` (``03_arch`` or
``03_arch.json``); a file that does not exist yet is created on the first
save. Without ``LEVEL`` the editor starts a new, unsaved level. Errors
before the window opens (a level that does not load, no display, missing
assets) print one line and exit 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from game.sim.level import Level, LevelError, default_levels_dir, load_level

from ..application import MIN_WINDOW, WINDOW_SIZE, App, load_entries
from ..assets import Assets
from ..launch import OneLineParser, launch, window_size
from ..loop import run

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
    parser = OneLineParser(prog="python -m game edit", description="Springline's level editor.")
    parser.add_argument("level", nargs="?", default=None, help="level file or name in levels/ (default: a new level)")
    parser.add_argument("--replay", type=Path, default=None,
                        help="where test-play solutions are saved (default tests/replays/<level>.replay.json)")
    parser.add_argument("--size", type=window_size(MIN_WINDOW), default=WINDOW_SIZE, help="window size, e.g. 1280x720")
    return parser.parse_args(argv)


def build_app(args: argparse.Namespace, screen, path: Path | None, level: Level | None) -> App:
    """The App with the editor as its only scene (leaving the editor quits)."""
    from .scene import EditorScene

    assets = Assets(audio=False).load_all()
    size = screen.get_size() if screen is not None else args.size
    app = App(assets, load_entries(), size, screen=screen, background_fits=True)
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
    return launch(lambda screen: build_app(args, screen, path, level), size=args.size, fullscreen=False,
                  caption="Springline editor", loop=run)
