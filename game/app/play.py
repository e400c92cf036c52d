"""``python -m game play [--level N] [--fullscreen] [--size WxH] [--mute]``: the rope-jump game.

With no arguments the window opens on the first level (the title screen
comes back with Esc, then Title). Errors a player can meet before the game
starts (missing assets, no levels, no display) print one line and exit 2.
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame  # noqa: E402

from .application import WINDOW_SIZE, App, load_entries  # noqa: E402
from .assets import ASSET_DIR, AssetError, Assets  # noqa: E402
from .loop import run  # noqa: E402


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1280x720, not {text!r}") from None
    if width < 320 or height < 240:
        raise argparse.ArgumentTypeError("the window must be at least 320x240")
    return width, height


class OneLineParser(argparse.ArgumentParser):
    """Argument errors are one line (``error: ...``, exit 2), like every other error of the game."""

    def error(self, message: str):  # noqa: D401 - argparse hook
        self.exit(2, f"error: {self.prog}: {message}\n")


def parse(argv: list[str]) -> argparse.Namespace:
    parser = OneLineParser(prog="python -m game play", description="Springline, the rope-jump game.")
    parser.add_argument("--level", type=int, default=None, help="start on level N (1 = first); default: the first")
    parser.add_argument("--title", action="store_true", help="start on the title screen instead of a level")
    parser.add_argument("--fullscreen", action="store_true", help="start fullscreen (F11 toggles)")
    parser.add_argument("--size", type=_size, default=WINDOW_SIZE, help="window size, e.g. 1280x720")
    parser.add_argument("--mute", action="store_true", help="no sound")
    return parser.parse_args(argv)


def open_window(size, fullscreen: bool) -> pygame.Surface:
    pygame.display.set_caption("Springline")
    flags = pygame.FULLSCREEN if fullscreen else pygame.RESIZABLE
    return pygame.display.set_mode((0, 0) if fullscreen else size, flags)


def build_app(args: argparse.Namespace, screen) -> App:
    """The App on the chosen first scene (title underneath, so Esc > Title works)."""
    from .scenes.play import PlayScene
    from .scenes.title import TitleScene

    assets = Assets(audio=not args.mute).load_all()
    levels = load_entries()
    size = screen.get_size() if screen is not None else args.size
    app = App(assets, levels, size, screen=screen)
    app.fullscreen = args.fullscreen
    app.reset(TitleScene(app))
    if not levels:
        raise SystemExit("error: no levels found in levels/")
    if not args.title:
        index = 0 if args.level is None else args.level - 1
        if not 0 <= index < len(levels):
            raise SystemExit(f"error: there is no level {index + 1} (levels 1 to {len(levels)})")
        if levels[index].level is None:
            raise SystemExit(f"error: {levels[index].problem}")
        app.push(PlayScene(app, index))
    return app


def main(argv: list[str] | None = None) -> int:
    """Open the game window and play; returns the exit status."""
    args = parse(list(sys.argv[1:] if argv is None else argv))
    try:
        pygame.display.init()
        pygame.font.init()
        screen = open_window(args.size, args.fullscreen)
    except pygame.error as error:
        print(f"error: cannot open a window ({error})", file=sys.stderr)
        return 2
    try:
        icon = pygame.image.load(str(ASSET_DIR / "icon.png"))
        pygame.display.set_icon(icon)
        app = build_app(args, screen)
    except (pygame.error, FileNotFoundError):
        print("error: assets are missing; run `python -m game.app.make_assets`", file=sys.stderr)
        return 2
    except AssetError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except SystemExit as stop:
        print(stop, file=sys.stderr)
        return 2
    try:
        run(app)
    finally:
        pygame.quit()
    return 0
