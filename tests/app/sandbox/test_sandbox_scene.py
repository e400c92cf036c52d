"""The sandbox scene driven by synthetic events: strands, selection, settings, drag, save/load, drawing."""

import numpy as np
import pygame
import pytest

from game.app.sandbox import main as sandbox_main
from game.app.sandbox.draw import draw_strands, visible
from game.app.sandbox.scene import SandboxScene
from game.app.camera import Camera
from game.sim.sandbox.hairdo import hair_stroke

from ..conftest import FRAME, click, key, motion


def open_scene(make_app, tmp_path, drawn=True):
    app = make_app(drawn=drawn, levels=[])
    scene = app.reset(SandboxScene(app, tmp_path / "scene.json"))
    return app, scene


def stroke_events(scene, points_world, button=1):
    screen = scene.camera.to_screen(np.asarray(points_world))
    pts = [tuple(int(round(v)) for v in p) for p in screen]
    events = [click(pts[0], button)] + [motion(p) for p in pts[1:]] + [click(pts[-1], button, down=False)]
    return events


def hair_on(scene, angle=1.6, length=120.0):
    head = scene.sandbox.bodies[0].spec
    return hair_stroke(head.position, head.radius + 2.0, angle, length)


def test_a_drawn_stroke_becomes_a_strand_that_can_be_selected_changed_and_deleted(make_app, tmp_path):
    app, scene = open_scene(make_app, tmp_path)
    app.frame(stroke_events(scene, hair_on(scene)), FRAME)
    assert len(scene.sandbox.strands) == 1
    (strand,) = scene.sandbox.strands.values()
    assert strand.body == 0 and strand.rod.n_arcs == 10
    middle = scene.sandbox.strand_views(4)[0].points[0, 20]
    where = tuple(int(v) for v in scene.camera.to_screen(middle))
    app.frame([click(where), click(where, down=False)], FRAME)
    assert scene.selected == strand.id
    app.frame([key(pygame.K_RIGHTBRACKET), key(pygame.K_EQUALS)], FRAME)
    changed = scene.sandbox.strands[strand.id]
    assert changed.rod.n_arcs == 11 and changed.settings.margin == pytest.approx(1.75)
    app.frame([key(pygame.K_DELETE)], FRAME)
    assert not scene.sandbox.strands and scene.selected is None


def test_a_stroke_in_the_air_is_refused_with_a_message(make_app, tmp_path):
    app, scene = open_scene(make_app, tmp_path)
    app.frame(stroke_events(scene, [(640.0, 650.0), (660.0, 640.0), (690.0, 600.0), (700.0, 560.0)]), FRAME)
    assert not scene.sandbox.strands
    assert scene.message[0].startswith("no strand")


def test_right_drag_moves_and_throws_the_box(make_app, tmp_path):
    app, scene = open_scene(make_app, tmp_path)
    for _ in range(30):
        app.frame([], FRAME)
    box = scene.sandbox.bodies[1].body
    start = np.array(box.position)
    path = start + np.stack((np.linspace(0, -200, 25), np.linspace(0, 250, 25)), axis=1)
    events = stroke_events(scene, path, button=3)
    for event in events:
        app.frame([event], FRAME)
    assert np.linalg.norm(np.array(box.position) - start) > 150.0
    assert box.velocity.length > 100.0


def test_headless_and_drawn_runs_reach_the_same_state(make_app, tmp_path):
    results = []
    for drawn in (True, False):
        app, scene = open_scene(make_app, tmp_path, drawn)
        app.frame(stroke_events(scene, hair_on(scene, 1.2)) + [key(pygame.K_m), key(pygame.K_g)], FRAME)
        for _ in range(40):
            app.frame([], FRAME)
        results.append([scene.sandbox.bank.curvatures(i) for i in scene.sandbox.strands])
    assert len(results[0]) == 1
    assert all(np.array_equal(a, b) for a, b in zip(*results))


def test_hair_clear_save_and_load_by_keys(make_app, tmp_path):
    app, scene = open_scene(make_app, tmp_path)
    app.frame([key(pygame.K_h)], FRAME)
    count = len(scene.sandbox.strands)
    assert count >= 30
    app.frame([key(pygame.K_s)], FRAME)
    assert (tmp_path / "scene.json").exists()
    app.frame([key(pygame.K_c)], FRAME)
    assert not scene.sandbox.strands
    app.frame([key(pygame.K_l)], FRAME)
    assert len(scene.sandbox.strands) == count
    (tmp_path / "scene.json").write_text("{")
    app.frame([key(pygame.K_l)], FRAME)
    assert "not valid JSON" in scene.message[0]


def test_off_screen_strands_are_not_drawn(make_app, tmp_path, display):
    app, scene = open_scene(make_app, tmp_path)
    scene.sandbox.add_stroke(hair_on(scene))
    surface = pygame.Surface((1280, 720))
    assert draw_strands(surface, scene.camera, scene.sandbox) == 1
    away = Camera((2000.0, 2000.0, 2640.0, 2360.0), (1280, 720))
    assert draw_strands(surface, away, scene.sandbox) == 0
    points = np.array([[[-50.0, 10.0], [-20.0, 30.0]], [[-50.0, 10.0], [30.0, 30.0]]])
    assert visible(points, (1280, 720)).tolist() == [False, True]


def test_main_opens_the_sandbox_and_returns_0(tmp_path, display, monkeypatch):
    monkeypatch.setenv("SPRINGLINE_DATA_DIR", str(tmp_path))
    monkeypatch.setattr(pygame.display, "set_mode", lambda *a, **k: display)
    monkeypatch.setattr(pygame, "quit", lambda: None)
    seen = []

    def one_frame(app):
        app.frame([key(pygame.K_h)], FRAME)
        seen.append(app.scenes.top)

    monkeypatch.setattr(sandbox_main, "run", one_frame)
    scene_path = tmp_path / "mine.json"
    assert sandbox_main.main(["--scene", str(scene_path)]) == 0
    assert isinstance(seen[0], SandboxScene) and seen[0].path == scene_path
    assert len(seen[0].sandbox.strands) > 0


def test_main_refuses_a_bad_scene_in_one_line(tmp_path, capsys, display, monkeypatch):
    monkeypatch.setattr(pygame.display, "set_mode", lambda *a, **k: display)
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "springline-sandbox", "version": [9, 0]}')
    assert sandbox_main.main(["--scene", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and "not supported" in err and "\n" not in err
    with pytest.raises(SystemExit):
        sandbox_main.main(["--size", "10x10"])


def test_the_benchmark_smoke_run_prints_its_table(capsys, display):
    from game.bench import sandbox as bench

    assert bench.main(["--quick"]) == 0
    out = capsys.readouterr().out
    assert "| strands | head" in out and "moving" in out
    assert bench.main(["--frames", "0"]) == 2
