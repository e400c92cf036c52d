"""``python -m game play [--level N] [--fullscreen] [--size WxH] [--mute] [--frames N]``: the rope-jump game.

With no arguments the window opens on the first level (the title screen
comes back with Esc, then Title). Errors a player can meet before the game
starts (missing assets, no levels, no display) print one line and exit 2.
"""

from __future__ import annotations

import argparse
import functools
import sys

from ..cli_support import bounded_int
from .application import WINDOW_SIZE, App, load_entries
from .assets import Assets
from .launch import OneLineParser, launch, window_size
from .loop import run


def parse(argv: list[str]) -> argparse.Namespace:
    return parser().parse_args(argv)


def parser() -> OneLineParser:
    """The options of ``python -m game play`` (also listed by ``python -m game --help``)."""
    parser = OneLineParser(prog="python -m game play", description="Springline, the rope-jump game.")
    parser.add_argument("--level", type=int, default=None, help="start on level N (1 = first); default: the first")
    parser.add_argument("--title", action="store_true", help="start on the title screen instead of a level")
    parser.add_argument("--fullscreen", action="store_true", help="start fullscreen (F11 toggles)")
    parser.add_argument("--size", type=window_size(), default=WINDOW_SIZE, help="window size, e.g. 1280x720")
    parser.add_argument("--mute", action="store_true", help="no sound")
    parser.add_argument(
        "--frames", type=bounded_int(1, 1_000_000), default=None, help="run N frames, then exit 0 (a smoke test)"
    )
    return parser


def build_app(args: argparse.Namespace, screen) -> App:
    """The App on the chosen first scene (title underneath, so Esc > Title works)."""
    assets = Assets(audio=not args.mute).load_all()
    levels = load_entries()
    size = screen.get_size() if screen is not None else args.size
    app = App(assets, levels, size, screen=screen, background_fits=True)
    app.fullscreen = args.fullscreen
    app.reset_scene("title")
    if not levels:
        raise SystemExit("error: no levels found in levels/")
    if not args.title:
        index = 0 if args.level is None else args.level - 1
        if not 0 <= index < len(levels):
            raise SystemExit(f"error: there is no level {index + 1} (levels 1 to {len(levels)})")
        if levels[index].level is None:
            raise SystemExit(f"error: {levels[index].problem}")
        app.push_scene("play", index)
    return app


def main(argv: list[str] | None = None) -> int:
    """Open the game window and play; returns the exit status."""
    args = parse(list(sys.argv[1:] if argv is None else argv))
    loop = run if args.frames is None else functools.partial(run, frames=args.frames)
    return launch(lambda screen: build_app(args, screen), size=args.size, fullscreen=args.fullscreen,
                  caption="Springline", loop=loop)
