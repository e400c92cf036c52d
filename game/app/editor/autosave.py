"""Autosave: every edit is written to a side file, so a crash never loses work.

The side file of ``levels/foo.json`` is ``levels/foo.json.autosave`` (the
game lists only ``*.json``, so it never shows up as a level). A level with
no file yet autosaves to ``untitled.json.autosave`` in the user's data folder
(:func:`game.app.progress.data_dir`). Writes are atomic (the world's
:func:`~game.sim.atomic_io.write_text_atomic`). On start the editor asks
:func:`pending` whether an autosave is newer than the level and differs
from it, and offers to restore it; saving the level removes the side file.
"""

from __future__ import annotations

import os
from pathlib import Path

from game.sim.atomic_io import write_text_atomic
from game.sim.level import Level, LevelError, load_level

from ..progress import data_dir

SUFFIX = ".autosave"


def side_path(level_path: Path | None) -> Path:
    """The autosave file of ``level_path`` (None: the untitled level's, in the data folder)."""
    if level_path is None:
        return data_dir() / ("untitled.json" + SUFFIX)
    level_path = Path(level_path)
    return level_path.with_name(level_path.name + SUFFIX)


def write(level: Level, level_path: Path | None) -> Path:
    """Write ``level`` to its side file; raises AtomicWriteError (one line) when it cannot."""
    path = side_path(level_path)
    if level_path is None:
        path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, level.to_json())
    return path


def pending(level_path: Path | None) -> Level | None:
    """The autosaved level when it is newer than the level file and differs from it, else None.

    An autosave that cannot be read is ignored (it is only a copy).
    """
    side = side_path(level_path)
    if not side.is_file():
        return None
    try:
        saved = load_level(side)
    except LevelError:
        return None
    if level_path is None or not Path(level_path).is_file():
        return saved
    if os.stat(side).st_mtime_ns < os.stat(level_path).st_mtime_ns:
        return None
    try:
        current = load_level(level_path)
    except LevelError:
        return saved
    return None if current.content_hash == saved.content_hash else saved


def discard(level_path: Path | None) -> None:
    """Remove the side file (after a save, or when the user declines to restore it)."""
    try:
        side_path(level_path).unlink()
    except OSError:
        # a side file left behind is harmless: pending() offers it only when it differs from the level
        pass
