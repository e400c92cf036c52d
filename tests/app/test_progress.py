"""Progress: round trip, atomic save, a broken file set aside with a message, unlocking."""

import json
import os

from game.app import progress as store


def test_missing_file_is_empty_progress(tmp_path):
    loaded = store.load(tmp_path / "progress.json")
    assert loaded.progress.best_ticks == {} and loaded.message is None


def test_round_trip_and_best_times(tmp_path):
    path = tmp_path / "sub" / "progress.json"
    progress = store.Progress()
    assert progress.record_win("01", 900)
    assert not progress.record_win("01", 950)
    assert progress.record_win("01", 800)
    store.save(progress, path)
    again = store.load(path).progress
    assert again.best_ticks == {"01": 800}
    assert [p.name for p in path.parent.iterdir()] == ["progress.json"], "temporary file left behind"


def test_broken_file_is_set_aside_with_a_message(tmp_path):
    path = tmp_path / "progress.json"
    path.write_text("{not json", encoding="utf-8")
    loaded = store.load(path)
    assert loaded.progress.best_ticks == {}
    assert "unusable" in loaded.message and "\n" not in loaded.message
    assert not path.exists()
    aside = [p for p in tmp_path.iterdir() if p.name.startswith("progress.json.broken-")]
    assert len(aside) == 1 and aside[0].read_text() == "{not json"


def test_wrong_shape_is_broken_too(tmp_path):
    path = tmp_path / "progress.json"
    path.write_text(json.dumps({"version": 1, "levels": {"01": {"best_ticks": -3}}}), encoding="utf-8")
    assert "best_ticks" in store.load(path).message


def test_failed_save_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "progress.json"
    store.save(store.Progress({"01": 5}), path)

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    try:
        store.save(store.Progress({"01": 1, "02": 2}), path)
    except OSError:
        pass
    assert store.load(path).progress.best_ticks == {"01": 5}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["progress.json"]


def test_levels_unlock_in_order():
    ids = ["a", "b", "c"]
    progress = store.Progress({"a": 10})
    assert [progress.unlocked(ids, i) for i in range(3)] == [True, True, False]


def test_data_dir_honours_the_override(tmp_path, monkeypatch):
    monkeypatch.setenv(store.ENV_DIR, str(tmp_path))
    assert store.data_dir() == tmp_path


def _aside(folder):
    return [p for p in folder.iterdir() if p.name.startswith("progress.json.broken-")]


def test_not_utf8_is_set_aside_not_fatal(tmp_path):
    path = tmp_path / "progress.json"
    path.write_bytes(b'{"version": 1, "levels": {"\xff\xfe": {}}}')
    loaded = store.load(path)
    assert loaded.progress.best_ticks == {} and "UTF-8" in loaded.message and "\n" not in loaded.message
    assert not path.exists() and _aside(tmp_path)[0].read_bytes().startswith(b'{"version"')


def test_deep_nesting_is_set_aside_not_fatal(tmp_path):
    path = tmp_path / "progress.json"
    path.write_text("[" * 200_000 + "]" * 200_000, encoding="utf-8")
    loaded = store.load(path)
    assert "nested" in loaded.message and len(_aside(tmp_path)) == 1


def test_unreadable_file_is_set_aside_and_never_overwritten(tmp_path, monkeypatch):
    path = tmp_path / "progress.json"
    store.save(store.Progress({"01": 5}), path)
    real = type(path).read_bytes

    def failing(self):
        if self.name == "progress.json":
            raise OSError(5, "Input/output error")
        return real(self)

    monkeypatch.setattr(type(path), "read_bytes", failing)
    loaded = store.load(path)
    assert "Input/output error" in loaded.message and loaded.progress.locked is None
    monkeypatch.undo()
    assert store.Progress.from_dict(json.loads(_aside(tmp_path)[0].read_text())).best_ticks == {"01": 5}


def test_progress_that_cannot_be_set_aside_is_never_saved_over(tmp_path, monkeypatch):
    path = tmp_path / "progress.json"
    path.write_text("{broken", encoding="utf-8")

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", refuse)
    loaded = store.load(path)
    monkeypatch.undo()
    assert loaded.progress.locked and "will not be saved" in loaded.message
    loaded.progress.record_win("01", 10)
    try:
        store.save(loaded.progress, path)
        raised = False
    except store.ProgressLocked:
        raised = True
    assert raised and path.read_text(encoding="utf-8") == "{broken"


def test_stars_and_sound_settings_round_trip(tmp_path):
    path = tmp_path / "progress.json"
    progress = store.Progress(volume=0.25, muted=True)
    progress.record_win("01", 900, frozenset({"won", "par"}))
    progress.record_win("01", 950, frozenset({"won", "arcs"}))
    store.save(progress, path)
    again = store.load(path).progress
    assert again.stars == {"01": frozenset(store.STARS)} and again.star_count("01") == 3
    assert (again.volume, again.muted, again.best_ticks) == (0.25, True, {"01": 900})


def test_version_1_progress_still_reads(tmp_path):
    path = tmp_path / "progress.json"
    path.write_text(json.dumps({"version": 1, "levels": {"01": {"best_ticks": 70}}}), encoding="utf-8")
    loaded = store.load(path)
    assert loaded.message is None and loaded.progress.stars == {"01": frozenset({"won"})}


def test_earned_stars_follow_par_and_arc_budget():
    from dataclasses import replace

    from game.sim.level import Level, Teaching

    level = replace(Level(), par_time=2.0, teaching=Teaching(arc_budget=6))
    assert store.earned_stars(level, 120, 6) == frozenset(store.STARS)
    assert store.earned_stars(level, 121, 7) == frozenset({"won"})
    assert store.earned_stars(Level(), 1, 1) == frozenset({"won"})
