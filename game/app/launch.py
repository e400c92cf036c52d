"""What every windowed command shares: one-line argument errors, the window, the run.

``python -m game play``, ``edit`` and ``sandbox`` each parse their own
arguments with :class:`OneLineParser`, then hand :func:`launch` a function
that builds their :class:`~game.app.application.App` on the opened window.
Errors a player can meet before the window shows anything (no display,
missing or broken assets, a bad file named on the command line) print one
line ``error: ...`` and give exit status 2.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from typing import Callable

import pygame

from ..cli_support import OneLineParser as OneLineParser  # the commands' parser, one for the game
from .application import MIN_WINDOW
from .assets import ASSET_DIR, AssetError


def window_size(minimum: tuple[int, int] = MIN_WINDOW) -> Callable[[str], tuple[int, int]]:
    """An argparse type for ``WxH`` window sizes of at least ``minimum`` pixels (default: the game's smallest)."""

    def parse(text: str) -> tuple[int, int]:
        try:
            width, height = (int(v) for v in text.lower().split("x"))
        except ValueError:
            raise argparse.ArgumentTypeError(f"size must look like 1280x720, not {text!r}") from None
        if width < minimum[0] or height < minimum[1]:
            raise argparse.ArgumentTypeError(f"the window must be at least {minimum[0]}x{minimum[1]}")
        return width, height

    return parse


def launch(build, *, size, fullscreen: bool, caption: str, loop, expected: tuple = ()) -> int:
    """Open the window, build the App on it and run ``loop(app)``; returns the exit status.

    Parameters
    ----------
    build : callable ``(screen) -> App``
        May raise :class:`AssetError`, one of ``expected`` or ``SystemExit("error: ...")``.
    size : (int, int)
        Window size (px) unless ``fullscreen``.
    caption : str
        Window title.
    loop : callable ``(app) -> None``
        The frame loop (:func:`game.app.loop.run`; tests pass a short one).
    expected : tuple of exception types
        Errors of ``build`` whose message is already one line for the player.
    """
    try:
        pygame.display.init()
        pygame.font.init()
        pygame.display.set_caption(caption)
        flags = pygame.FULLSCREEN if fullscreen else pygame.RESIZABLE
        screen = pygame.display.set_mode((0, 0) if fullscreen else size, flags)
        # the window cannot be dragged smaller than the HUD layout is made (and tested) for;
        # pygame-ce warns that this handle is not for drawing, which it is not used for
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            pygame.Window.from_display_module().minimum_size = MIN_WINDOW
    except pygame.error as error:
        print(f"error: cannot open a window ({error})", file=sys.stderr)
        return 2
    try:
        pygame.display.set_icon(pygame.image.load(str(ASSET_DIR / "icon.png")))
        app = build(screen)
    except (pygame.error, FileNotFoundError):
        print("error: assets are missing; run `python -m game.app.make_assets`", file=sys.stderr)
        return 2
    except (AssetError, *expected) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except SystemExit as stop:
        print(stop, file=sys.stderr)
        return 2
    try:
        loop(app)
    finally:
        app.fits.close()
        pygame.quit()
    return 0
