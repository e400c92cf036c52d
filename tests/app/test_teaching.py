"""Level 1 teaches itself: a scripted player traces its ghost stroke, walks to the mark, presses at the cue, and wins.

The player sees only what the screen shows: the ghost (``level.teaching.ghost``),
the walk mark (``walk_to``) and the cue ring (:meth:`PlayScene.cue_due`). Its
drawing goes through the mouse at whole screen pixels, as a person's does, so
the rope is the one the fit makes of the traced points, not the recorded stroke.
"""

import pygame

from game.app.scenes.play import HINTS, PlayScene
from game.app.scenes.result import ResultScene
from game.app.screenshots import mouse_events

from .conftest import FRAME, key

FIRST = "01_first_swing"


def _teaching_scene(make_app):
    app = make_app(drawn=True)
    index = app.level_ids.index(FIRST)
    scene = app.reset(PlayScene(app, index))
    return app, scene


def test_level_1_shows_a_ghost_a_walk_mark_and_a_cue(make_app):
    app, scene = _teaching_scene(make_app)
    teaching = scene.level.teaching
    assert len(teaching.ghost) >= 2 and teaching.walk_to is not None and teaching.release_cue is not None
    app.frame([], FRAME)
    assert scene.hint() == HINTS["trace"]


def test_a_player_tracing_the_ghost_and_pressing_at_the_cue_wins(make_app):
    app, scene = _teaching_scene(make_app)
    teaching = scene.level.teaching
    drag = mouse_events(scene.camera.to_screen(teaching.ghost))
    for start in range(0, len(drag), 5):
        app.frame(drag[start : start + 5], FRAME)
    app.frame([key(pygame.K_RETURN)], FRAME)
    app.frame([], FRAME)
    assert any(rope.held for rope in scene.world.ropes.values()), "the traced rope does not reach the hand"
    leftwards = teaching.walk_to < scene.world.character.position.x
    walk_key = pygame.K_LEFT if leftwards else pygame.K_RIGHT
    app.frame([key(walk_key)], FRAME)
    for _ in range(600):
        if scene.walked_to_mark():
            break
        assert scene.hint() == HINTS["walk"]
        app.frame([], FRAME)
    assert scene.hint() == HINTS["pull now"]
    app.frame([key(walk_key, down=False), key(pygame.K_SPACE)], FRAME)
    app.frame([key(pygame.K_SPACE, down=False)], FRAME)
    assert scene.world.phase == "pulled"
    for _ in range(600):
        if scene.cue_due():
            break
        assert scene.hint() == HINTS["wait"]
        app.frame([], FRAME)
    app.frame([key(pygame.K_SPACE)], FRAME)
    app.frame([key(pygame.K_SPACE, down=False)], FRAME)
    assert scene.world.phase == "flying"
    for _ in range(900):
        if isinstance(app.scenes.top, ResultScene):
            break
        app.frame([], FRAME)
    assert scene.world.outcome == "won", [e.detail for e in scene.world.events]
    assert app.progress.solved(FIRST)
