"""Scenes by name: a scene asks for another by its name, so no scene module imports another.

``app.push_scene("pause", play)`` makes the scene named ``"pause"`` with
``(app, play)`` and pushes it. The modules are imported when a scene is first
made, so the scene and editor modules form no import cycle (a test checks the
import graph of :mod:`game.app`).
"""

from __future__ import annotations

from importlib import import_module

#: name -> (module, class); every scene another scene may open
SCENES = {
    "title": ("game.app.scenes.title", "TitleScene"),
    "levels": ("game.app.scenes.level_select", "LevelSelectScene"),
    "play": ("game.app.scenes.play", "PlayScene"),
    "pause": ("game.app.scenes.pause", "PauseScene"),
    "help": ("game.app.scenes.help", "HelpScene"),
    "result": ("game.app.scenes.result", "ResultScene"),
}


def make(name: str, app, *args, **kwargs):
    """The scene named ``name`` (a key of :data:`SCENES`), made with ``(app, *args, **kwargs)``."""
    module, cls = SCENES[name]
    return getattr(import_module(module), cls)(app, *args, **kwargs)
