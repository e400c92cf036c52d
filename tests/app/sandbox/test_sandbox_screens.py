"""The sandbox's help bar keeps off the floor and the bodies; Esc asks before dropping unsaved strands."""

import pygame

from game.app.sandbox.draw import body_rects
from game.app.sandbox.scene import SandboxScene
from game.sim.sandbox.sandbox import FLOOR_Y

from ..conftest import FRAME, key
from .test_sandbox_scene import hair_on, open_scene, stroke_events


def test_the_help_bar_covers_neither_floor_nor_bodies(make_app, tmp_path):
    for size in ((1280, 720), (960, 540)):
        app = make_app(levels=[])
        app.resize(size)
        scene = app.reset(SandboxScene(app, tmp_path / "scene.json"))
        info = pygame.Rect(12, 12, 400, 90)
        bar = scene.help_rect(size, info)
        floor = scene.camera.point((0.0, FLOOR_Y))[1]
        assert bar.bottom < floor
        assert not [r for r in body_rects(scene.camera, scene.sandbox) if r.colliderect(bar)]
        assert not bar.colliderect(info)
        assert pygame.Rect((0, 0), size).contains(bar)


def test_escape_asks_before_dropping_unsaved_strands(make_app, tmp_path):
    app, scene = open_scene(make_app, tmp_path)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert not app.running, "nothing drawn yet: Esc quits at once"
    app, scene = open_scene(make_app, tmp_path)
    app.frame(stroke_events(scene, hair_on(scene)), FRAME)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert app.running and "unsaved" in scene.message[0]
    app.frame([key(pygame.K_g), key(pygame.K_ESCAPE)], FRAME)
    assert app.running, "another key in between: Esc asks again"
    app.frame([key(pygame.K_s)], FRAME)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert not app.running, "saved: Esc quits"


def test_escape_twice_quits_without_saving(make_app, tmp_path):
    app, scene = open_scene(make_app, tmp_path)
    app.frame(stroke_events(scene, hair_on(scene)), FRAME)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert not app.running and not (tmp_path / "scene.json").exists()
