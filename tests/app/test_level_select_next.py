"""Level select opens on the next level to play, not on the one just solved."""

import pygame

from game.app.scenes.level_select import LevelSelectScene
from game.app.scenes.play import PlayScene
from game.app.scenes.result import ResultScene

from .conftest import FRAME, key


def test_after_a_win_levels_highlights_the_next_level(make_app):
    app = make_app(False)
    play = app.push(PlayScene(app, 0))
    app.record_win(app.levels[0].id, 300)
    result = app.push(ResultScene(app, play, won=True, ticks=300))
    result.levels()
    select = app.scenes.top
    assert isinstance(select, LevelSelectScene)
    assert select.selected == 1
    app.frame([key(pygame.K_RETURN)], FRAME)
    assert isinstance(app.scenes.top, PlayScene) and app.scenes.top.index == 1


def test_with_nothing_solved_the_first_level_is_highlighted(make_app):
    app = make_app(False)
    assert app.push(LevelSelectScene(app)).selected == 0
