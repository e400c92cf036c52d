"""Fixtures: a dummy-driver display, the loaded assets, and Apps fed synthetic events."""

import os

import pygame
import pytest

from game.app.application import App, load_entries
from game.app.assets import Assets

FRAME = 1.0 / 60.0


@pytest.fixture(scope="session")
def display():
    assert os.environ["SDL_VIDEODRIVER"] == "dummy"
    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode((1280, 720))
    yield screen


@pytest.fixture(scope="session")
def assets(display):
    return Assets(audio=False).load_all()


@pytest.fixture
def make_app(assets, display, tmp_path, monkeypatch):
    """``make_app(drawn=True, levels=None, background_fits=False)``: an App on its own progress file."""
    monkeypatch.setenv("SPRINGLINE_DATA_DIR", str(tmp_path / "data"))

    apps = []

    def make(drawn: bool = True, levels=None, background_fits: bool = False):
        entries = load_entries() if levels is None else levels
        app = App(assets, entries, (1280, 720), screen=display if drawn else None,
                  progress_path=tmp_path / "data" / "progress.json", background_fits=background_fits)
        apps.append(app)
        return app

    yield make
    for app in apps:
        app.fits.close()


def key(k, down=True, mod=0):
    return pygame.event.Event(pygame.KEYDOWN if down else pygame.KEYUP, key=k, mod=mod, unicode="")


def click(pos, button=1, down=True):
    kind = pygame.MOUSEBUTTONDOWN if down else pygame.MOUSEBUTTONUP
    return pygame.event.Event(kind, pos=pos, button=button)


def motion(pos):
    return pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(0, 0), buttons=(1, 0, 0))


def wheel(y):
    return pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=y, flipped=False)
