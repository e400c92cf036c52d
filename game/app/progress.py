"""The player's progress: which levels are solved and the best time of each.

Stored as JSON in the user's data folder (see :func:`data_dir`), written
atomically (a temporary file in the same folder, flushed, then renamed over
the old one), so a crash mid-save never leaves half a file. A file that
cannot be read back (not JSON, wrong shape) is renamed aside with a
timestamp and the game starts fresh with a message; it is never fatal.

Format (version 1)::

    {"version": 1, "levels": {"<level id>": {"best_ticks": 812}}}

``best_ticks`` counts world ticks from the level's start to the win, so
times do not depend on the frame rate.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from game.sim.atomic_io import write_text_atomic

VERSION = 1
FILE_NAME = "progress.json"
ENV_DIR = "SPRINGLINE_DATA_DIR"


def data_dir() -> Path:
    """The folder for per-user data: ``$SPRINGLINE_DATA_DIR`` if set, else the platform's.

    Linux and others: ``$XDG_DATA_HOME/springline`` (default
    ``~/.local/share/springline``); macOS: ``~/Library/Application Support/Springline``;
    Windows: ``%APPDATA%\\Springline``.
    """
    override = os.environ.get(ENV_DIR)
    if override:
        return Path(override)
    home = Path.home()
    if sys.platform.startswith("win"):
        return Path(os.environ.get("APPDATA", home / "AppData" / "Roaming")) / "Springline"
    if sys.platform == "darwin":
        return home / "Library" / "Application Support" / "Springline"
    return Path(os.environ.get("XDG_DATA_HOME") or home / ".local" / "share") / "springline"


@dataclass
class Progress:
    """Best win time per level id, in world ticks (a level is solved when it has one)."""

    best_ticks: dict[str, int] = field(default_factory=dict)

    def solved(self, level_id: str) -> bool:
        """Whether the level was ever won."""
        return level_id in self.best_ticks

    def record_win(self, level_id: str, ticks: int) -> bool:
        """Note a win after ``ticks`` world ticks; return True when it is a new best."""
        ticks = int(ticks)
        best = self.best_ticks.get(level_id)
        if best is None or ticks < best:
            self.best_ticks[level_id] = ticks
            return True
        return False

    def unlocked(self, level_ids: list[str], index: int) -> bool:
        """Levels open in order: the first always, each next one once the one before is solved."""
        return index == 0 or any(self.solved(level_id) for level_id in level_ids[index - 1 : index])

    def to_dict(self) -> dict:
        return {
            "version": VERSION,
            "levels": {key: {"best_ticks": value} for key, value in sorted(self.best_ticks.items())},
        }

    @classmethod
    def from_dict(cls, data) -> "Progress":
        """Parse :meth:`to_dict` output; raises ValueError naming what is wrong."""
        if not isinstance(data, dict) or not isinstance(data.get("levels"), dict):
            raise ValueError("not a progress object with a 'levels' table")
        if not isinstance(data.get("version"), int) or data["version"] > VERSION:
            raise ValueError(f"unknown progress version {data.get('version')!r}")
        best = {}
        for key, entry in data["levels"].items():
            ticks = entry.get("best_ticks") if isinstance(entry, dict) else None
            if not isinstance(ticks, int) or isinstance(ticks, bool) or ticks < 0:
                raise ValueError(f"level {key!r} has no valid best_ticks")
            best[str(key)] = ticks
        return cls(best)


@dataclass(frozen=True)
class LoadResult:
    """What :func:`load` found: the progress and, when the file was set aside, why."""

    progress: Progress
    message: str | None = None


def load(path: Path | None = None) -> LoadResult:
    """Read the progress file; a missing file is empty progress, a broken one is set aside."""
    path = Path(path) if path is not None else data_dir() / FILE_NAME
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return LoadResult(Progress())
    except OSError as error:
        return LoadResult(Progress(), f"progress not read ({error.strerror}); starting fresh")
    try:
        return LoadResult(Progress.from_dict(json.loads(text)))
    except (ValueError, AttributeError) as error:
        reason = error.msg if isinstance(error, json.JSONDecodeError) else str(error)
        aside = path.with_name(f"{path.name}.broken-{time.strftime('%Y%m%d-%H%M%S')}")
        try:
            os.replace(path, aside)
        except OSError:
            return LoadResult(Progress(), f"progress file is broken ({reason}); starting fresh")
        return LoadResult(Progress(), f"progress file was broken ({reason}); kept as {aside.name}, starting fresh")


def save(progress: Progress, path: Path | None = None) -> None:
    """Write the progress atomically (:func:`game.sim.atomic_io.write_text_atomic`)."""
    path = Path(path) if path is not None else data_dir() / FILE_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, json.dumps(progress.to_dict(), indent=1))
