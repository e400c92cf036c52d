"""``python -m game edit``: argument handling, one-line errors, and the menu hook ``open_editor``."""

import pygame
import pytest

from game.sim.level import default_levels_dir
from game.app.editor import main as editor_main, open_editor
from game.app.editor.scene import EditorScene, new_level
from game.app.scenes.title import TitleScene


def test_a_level_that_does_not_load_is_one_line_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "springline-level", "version": "1.0"}')
    assert editor_main.main([str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: bad.json: ") and "\n" not in err


def test_a_folder_is_refused(tmp_path, capsys):
    assert editor_main.main([str(tmp_path)]) == 2
    assert "is a folder" in capsys.readouterr().err


def test_names_resolve_into_levels(tmp_path):
    assert editor_main.find_level_path("zz_new") == default_levels_dir() / "zz_new.json"
    assert editor_main.find_level_path("zz_new.json") == default_levels_dir() / "zz_new.json"
    given = tmp_path / "x.json"
    assert editor_main.find_level_path(str(given)) == given
    assert editor_main.load_for_editing(str(given)) == (given, None), "a new file is created on save"
    given.write_text(new_level().to_json())
    path, level = editor_main.load_for_editing(str(given))
    assert level.to_dict() == new_level().to_dict()


def test_main_opens_the_editor_and_leaving_it_quits(monkeypatch, tmp_path):
    monkeypatch.setenv("SPRINGLINE_DATA_DIR", str(tmp_path))
    seen = []

    def fake_run(app):
        seen.append(type(app.scenes.top))
        app.frame([pygame.event.Event(pygame.KEYDOWN, key=pygame.K_ESCAPE, mod=0, unicode="")], 1 / 60)
        seen.append(app.running)

    monkeypatch.setattr(editor_main, "run", fake_run)
    monkeypatch.setattr(pygame, "quit", lambda: None)  # the session's display stays up for later tests
    assert editor_main.main([str(tmp_path / "new.json")]) == 0
    assert seen == [EditorScene, False]


def test_open_editor_pushes_over_the_menus_and_esc_comes_back(make_app, tmp_path):
    app = make_app(False, levels=[])
    app.reset(TitleScene(app))
    scene = open_editor(app, str(tmp_path / "fresh.json"))
    assert app.scenes.top is scene and scene.path == tmp_path / "fresh.json"
    app.frame([pygame.event.Event(pygame.KEYDOWN, key=pygame.K_ESCAPE, mod=0, unicode="")], 1 / 60)
    assert isinstance(app.scenes.top, TitleScene) and app.running


def test_leaving_with_unsaved_edits_asks_for_a_second_esc(make_app, tmp_path):
    app = make_app(False, levels=[])
    app.reset(TitleScene(app))
    scene = open_editor(app, str(tmp_path / "fresh.json"))
    esc = pygame.event.Event(pygame.KEYDOWN, key=pygame.K_ESCAPE, mod=0, unicode="")
    app.frame([pygame.event.Event(pygame.KEYDOWN, key=pygame.K_a, mod=0, unicode="a"),
               pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(500, 300), button=1),
               pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(500, 300), button=1)], 1 / 60)
    assert scene.history.dirty and scene.selection
    app.frame([esc], 1 / 60)
    assert app.scenes.top is scene and not scene.selection, "the first Esc drops the selection"
    app.frame([esc], 1 / 60)
    assert app.scenes.top is scene and "Esc again" in scene.status[0]
    app.frame([esc], 1 / 60)
    assert isinstance(app.scenes.top, TitleScene)


def test_open_editor_on_a_broken_file_notifies(make_app, tmp_path):
    app = make_app(False, levels=[])
    app.reset(TitleScene(app))
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    assert open_editor(app, str(broken)) is None
    assert isinstance(app.scenes.top, TitleScene)
    assert any("not valid JSON" in text for text, _ in app._toasts)


def test_window_size_argument(capsys):
    assert editor_main.parse(["--size", "1600x900"]).size == (1600, 900)
    for bad in ("big", "300x200"):
        with pytest.raises(SystemExit) as stop:
            editor_main.parse(["--size", bad])
        assert stop.value.code == 2
    assert "at least 960x540" in capsys.readouterr().err
