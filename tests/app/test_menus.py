"""Menu scenes driven by synthetic events, headless and drawn: title, levels, help, quitting."""

import numpy as np
import pygame
import pytest

from game.app.application import LevelEntry
from game.app.scenes.base import Scene, SceneStack
from game.app.scenes.help import HelpScene
from game.app.scenes.level_select import LevelSelectScene
from game.app.scenes.title import TitleScene
from game.sim.level import Level

from .conftest import FRAME, click, key, motion


def fake_levels(n=3):
    return [LevelEntry(f"{i:02d}", None, Level(name=f"Level {i}")) for i in range(n)]


class Probe(Scene):
    def __init__(self, app, log, opaque=True):
        super().__init__(app)
        self.log, self.opaque = log, opaque

    def pause(self):
        self.log.append("pause")

    def resume(self):
        self.log.append("resume")


def test_stack_pauses_resumes_and_draws_from_the_top_opaque_scene():
    log = []
    stack = SceneStack()
    bottom = stack.push(Probe(None, log))
    middle = stack.push(Probe(None, log))
    overlay = stack.push(Probe(None, log, opaque=False))
    assert stack.visible() == [middle, overlay]
    stack.pop()
    assert stack.top is middle and log == ["pause", "pause", "pause", "resume"]
    stack.reset(Probe(None, log))
    assert len(stack) == 1 and stack.top not in (bottom, middle)


@pytest.mark.parametrize("drawn", [False, True])
def test_title_menu_opens_levels_and_help_and_quits(make_app, drawn):
    app = make_app(drawn, fake_levels())
    app.reset(TitleScene(app))
    app.frame([key(pygame.K_l)], FRAME)
    assert isinstance(app.scenes.top, LevelSelectScene)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    app.frame([key(pygame.K_h)], FRAME)
    assert isinstance(app.scenes.top, HelpScene)
    app.frame([key(pygame.K_SPACE)], FRAME)
    assert isinstance(app.scenes.top, TitleScene)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert not app.running


def test_title_buttons_respond_to_the_mouse(make_app):
    app = make_app(True, fake_levels())
    app.reset(TitleScene(app))
    rect = app.scenes.top.menu.rects()[2]
    app.frame([motion(rect.center), click(rect.center)], FRAME)
    assert isinstance(app.scenes.top, HelpScene)


def test_locked_levels_do_not_open_and_say_why(make_app):
    app = make_app(True, fake_levels())
    app.reset(LevelSelectScene(app))
    scene = app.scenes.top
    assert [scene.playable(i) for i in range(3)] == [True, False, False]
    app.frame([click(scene.card_rects()[2].center)], FRAME)
    assert app.scenes.top is scene
    assert any("locked" in text for text, _ in app._toasts)
    app.progress.record_win("00", 300)
    assert scene.playable(1) and not scene.playable(2)


def test_broken_level_file_is_shown_not_fatal(make_app):
    levels = fake_levels(2) + [LevelEntry("99", None, None, "99.json: not valid JSON")]
    app = make_app(True, levels)
    app.progress.record_win("01", 100)
    app.reset(LevelSelectScene(app))
    app.frame([key(pygame.K_RIGHT), key(pygame.K_RIGHT), key(pygame.K_RETURN)], FRAME)
    assert any("not valid JSON" in text for text, _ in app._toasts)


def test_resize_reframes_every_scene(make_app):
    app = make_app(False, fake_levels())
    app.reset(TitleScene(app))
    app.frame([pygame.event.Event(pygame.VIDEORESIZE, w=1000, h=600, size=(1000, 600))], FRAME)
    assert app.size == (1000, 600)
    assert app.scenes.top.menu.center[0] == 500


def test_title_frame_is_drawn(make_app, display):
    app = make_app(True, fake_levels())
    app.reset(TitleScene(app))
    app.frame([], FRAME)
    pixels = pygame.surfarray.array3d(display)
    assert pixels.std() > 20, "the title frame is blank"
    assert np.isfinite(pixels).all()


def test_every_level_card_fits_in_a_small_window(make_app):
    app = make_app(False, fake_levels(20))
    scene = LevelSelectScene(app)
    scene.resize((800, 600))
    window = pygame.Rect(0, 0, 800, 600)
    assert all(window.contains(rect) for rect in scene.card_rects())
