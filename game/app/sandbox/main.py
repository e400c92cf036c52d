"""``python -m game sandbox [--scene FILE] [--size WxH] [--fullscreen]``: strands on anything.

Opens the sandbox on the starting scene (a head, two boxes, a pendulum and a
body on a looping track); ``--scene FILE`` loads that scene first and is where
S saves (default: ``sandbox.json`` in the user data folder). Errors a player
can meet before the sandbox opens print one line and exit 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..application import App
from ..assets import Assets
from ..launch import OneLineParser, launch, window_size
from ..loop import run


def parse(argv: list[str]) -> argparse.Namespace:
    parser = OneLineParser(prog="python -m game sandbox", description="Springline sandbox: strands on anything.")
    parser.add_argument("--scene", type=Path, default=None, help="scene file to load and save (JSON)")
    parser.add_argument("--size", type=window_size(), default=(1280, 720), help="window size, e.g. 1280x720")
    parser.add_argument("--fullscreen", action="store_true", help="start fullscreen (F11 toggles)")
    return parser.parse_args(argv)


def default_path() -> Path:
    from ..progress import data_dir

    return data_dir() / "sandbox.json"


def build(args: argparse.Namespace, screen) -> App:
    """The App with the sandbox scene on top (raises SceneFileError for a bad ``--scene``)."""
    from game.sim.sandbox.scene_file import load_scene

    from .scene import SandboxScene

    assets = Assets(audio=False).load_all()
    size = screen.get_size() if screen is not None else args.size
    app = App(assets, [], size, screen=screen)
    path = args.scene or default_path()
    sandbox = load_scene(path) if args.scene is not None and args.scene.exists() else None
    app.reset(SandboxScene(app, path, sandbox))
    return app


def main(argv: list[str] | None = None) -> int:
    """Open the sandbox window; returns the exit status."""
    from game.sim.sandbox.scene_file import SceneFileError

    args = parse(list(sys.argv[1:] if argv is None else argv))
    return launch(lambda screen: build(args, screen), size=args.size, fullscreen=args.fullscreen,
                  caption="Springline sandbox", loop=run, expected=(SceneFileError,))
