"""The level editor: build, test-play and save levels without touching JSON.

Modules: :mod:`.model` (commands on an immutable level, undo/redo),
:mod:`.geometry` (picking, hulls, snapping), :mod:`.tools` (the pointer
gestures), :mod:`.fields` (the property panel), :mod:`.validation` (checks
before saving), :mod:`.autosave` (side files), :mod:`.testplay` (the play
scene on the edited level, recording a solution replay), :mod:`.scene` and
:mod:`.view` (the pygame scene and its drawing), :mod:`.main`
(``python -m game edit [LEVEL]``).

:func:`open_editor` is the hook for the game's menus (level select).
"""

from __future__ import annotations


def open_editor(app, path=None):
    """Push the editor onto ``app``'s scene stack, on the level file ``path`` (None: a new level).

    Returns the :class:`~.scene.EditorScene`. A file that does not load
    opens nothing: the app shows the one-line reason and None is returned.
    """
    from .main import load_for_editing
    from .scene import EditorScene

    try:
        path, level = load_for_editing(path)
    except ValueError as error:
        app.notify(str(error))
        return None
    return app.push(EditorScene(app, path, level))
