"""The player's progress: which levels are solved, their best times and stars, and the sound settings.

Stored as JSON in the user's data folder (see :func:`data_dir`), written
atomically (a temporary file in the same folder, flushed, then renamed over
the old one), so a crash mid-save never leaves half a file. Progress that
cannot be read for any reason (not text, not JSON, nested too deep, the wrong
shape, no permission, an I/O error) is renamed aside with a timestamp and the
game starts fresh with a message; when even the rename fails, the progress of
this session is never saved over the old file (:class:`ProgressLocked`). It is
never fatal.

Format (version 2; version 1, without ``stars`` and ``settings``, still reads)::

    {"version": 2,
     "levels": {"<level id>": {"best_ticks": 812, "stars": ["won", "par", "arcs"]}},
     "settings": {"volume": 0.8, "muted": false}}

``best_ticks`` counts world ticks from the level's start to the win, so
times do not depend on the frame rate. The three stars (:data:`STARS`): won;
won within the level's par time; won with at most its arc budget of arcs.
Each is kept once earned, in any attempt.
"""

from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from game.sim.atomic_io import write_text_atomic

VERSION = 2
#: the three stars of a level, in the order they are drawn
STARS = ("won", "par", "arcs")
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


class ProgressLocked(OSError):
    """This session's progress may not be saved: the old file could be neither read nor set aside."""


def earned_stars(level, ticks: int, arcs: int) -> frozenset[str]:
    """The stars of a win after ``ticks`` world ticks with ropes of ``arcs`` arcs in all."""
    from game.sim.level import TICK

    stars = {"won"}
    if level.par_time is not None and ticks * TICK <= level.par_time:
        stars.add("par")
    if level.teaching.arc_budget is not None and arcs <= level.teaching.arc_budget:
        stars.add("arcs")
    return frozenset(stars)


@dataclass
class Progress:
    """Best win time per level id, in world ticks (a level is solved when it has one), stars and sound.

    Attributes
    ----------
    locked : str or None
        Why this progress must not be saved (the old file could not be read nor set aside).
    """

    best_ticks: dict[str, int] = field(default_factory=dict)
    stars: dict[str, frozenset[str]] = field(default_factory=dict)
    volume: float = 0.8
    muted: bool = False
    locked: str | None = None

    def solved(self, level_id: str) -> bool:
        """Whether the level was ever won."""
        return level_id in self.best_ticks

    def record_win(self, level_id: str, ticks: int, stars: frozenset[str] = frozenset({"won"})) -> bool:
        """Note a win after ``ticks`` world ticks with ``stars``; return True when it is a new best time."""
        ticks = int(ticks)
        self.stars[level_id] = self.stars.get(level_id, frozenset()) | stars | {"won"}
        best = self.best_ticks.get(level_id)
        if best is None or ticks < best:
            self.best_ticks[level_id] = ticks
            return True
        return False

    def star_count(self, level_id: str) -> int:
        return len(self.stars.get(level_id, ()))

    def unlocked(self, level_ids: list[str], index: int) -> bool:
        """Levels open in order: the first always, each next one once the one before is solved."""
        return index == 0 or any(self.solved(level_id) for level_id in level_ids[index - 1 : index])

    def to_dict(self) -> dict:
        levels = {}
        for key, value in sorted(self.best_ticks.items()):
            levels[key] = {"best_ticks": value, "stars": [s for s in STARS if s in self.stars.get(key, ())]}
        return {"version": VERSION, "levels": levels, "settings": {"volume": self.volume, "muted": self.muted}}

    @classmethod
    def from_dict(cls, data) -> "Progress":
        """Parse :meth:`to_dict` output (or version 1); raises ValueError naming what is wrong."""
        if not isinstance(data, dict) or not isinstance(data.get("levels"), dict):
            raise ValueError("not a progress object with a 'levels' table")
        version = data.get("version")
        if not isinstance(version, int) or isinstance(version, bool) or not 1 <= version <= VERSION:
            raise ValueError(f"unknown progress version {version!r}")
        best, stars = {}, {}
        for key, entry in data["levels"].items():
            ticks = entry.get("best_ticks") if isinstance(entry, dict) else None
            if not isinstance(ticks, int) or isinstance(ticks, bool) or ticks < 0:
                raise ValueError(f"level {key!r} has no valid best_ticks")
            names = entry.get("stars", ["won"])
            if not isinstance(names, list) or not all(isinstance(n, str) and n in STARS for n in names):
                raise ValueError(f"level {key!r} has stars other than {', '.join(STARS)}")
            best[str(key)] = ticks
            stars[str(key)] = frozenset(names) | {"won"}
        settings = data.get("settings", {})
        if not isinstance(settings, dict):
            raise ValueError("settings must be an object")
        volume, muted = settings.get("volume", 0.8), settings.get("muted", False)
        if isinstance(volume, bool) or not isinstance(volume, (int, float)) or not 0.0 <= volume <= 1.0:
            raise ValueError("settings.volume must be a number from 0 to 1")
        if not isinstance(muted, bool):
            raise ValueError("settings.muted must be true or false")
        return cls(best, stars, float(volume), muted)


@dataclass(frozen=True)
class LoadResult:
    """What :func:`load` found: the progress and, when the file was set aside (or could not be), why."""

    progress: Progress
    message: str | None = None


def load(path: Path | None = None) -> LoadResult:
    """Read the progress file; a missing file is empty progress, any other problem sets the file aside."""
    path = Path(path) if path is not None else data_dir() / FILE_NAME
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return LoadResult(Progress())
    except OSError as error:
        return _set_aside(path, f"not readable: {error.strerror or error}")
    try:
        return LoadResult(Progress.from_dict(json.loads(data.decode("utf-8"))))
    except UnicodeDecodeError:
        return _set_aside(path, "not UTF-8 text")
    except RecursionError:
        return _set_aside(path, "nested too deeply")
    except (ValueError, AttributeError) as error:
        return _set_aside(path, error.msg if isinstance(error, json.JSONDecodeError) else str(error))


def _set_aside(path: Path, reason: str) -> LoadResult:
    """Rename an unusable progress file out of the way; when that fails, lock saving so it is never overwritten."""
    aside = path.with_name(f"{path.name}.broken-{time.strftime('%Y%m%d-%H%M%S')}")
    try:
        os.replace(path, aside)
    except OSError as error:
        why = f"progress file could not be read ({reason}) nor set aside ({error.strerror or error})"
        return LoadResult(Progress(locked=why), f"{why}; this session's progress will not be saved")
    return LoadResult(Progress(), f"progress file was unusable ({reason}); kept as {aside.name}, starting fresh")


def save(progress: Progress, path: Path | None = None) -> None:
    """Write the progress atomically (temporary file, fsync, rename); :class:`ProgressLocked` when it may not."""
    if progress.locked is not None:
        raise ProgressLocked(progress.locked)
    path = Path(path) if path is not None else data_dir() / FILE_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, json.dumps(progress.to_dict(), indent=1))
