"""The level select opens the editor, and shows what the editor saved on the way back."""

import shutil

import pygame

from game.app.application import load_entries
from game.app.editor.scene import EditorScene
from game.app.scenes.level_select import LevelSelectScene
from game.sim.level import list_levels

from .conftest import FRAME, key


def test_e_edits_the_selected_level_and_the_list_is_reloaded_after(make_app, tmp_path):
    folder = tmp_path / "levels"
    folder.mkdir()
    for path in list_levels()[:2]:
        shutil.copy(path, folder / path.name)
    app = make_app(True, load_entries(folder))
    app.reset(LevelSelectScene(app))
    select = app.scenes.top
    app.frame([key(pygame.K_RIGHT), key(pygame.K_e)], FRAME)
    editor = app.scenes.top
    assert isinstance(editor, EditorScene)
    assert editor.path == app.levels[1].path
    shutil.copy(folder / app.levels[0].path.name, folder / "99_saved_in_editor.json")
    app.scenes.pop()
    assert app.scenes.top is select
    assert [entry.id for entry in app.levels][-1] == "99_saved_in_editor"


def test_n_opens_the_editor_on_a_new_level(make_app):
    app = make_app(False)
    app.reset(LevelSelectScene(app))
    app.frame([key(pygame.K_n)], FRAME)
    assert isinstance(app.scenes.top, EditorScene)
    assert app.scenes.top.path is None
