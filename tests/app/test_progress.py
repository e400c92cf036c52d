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
    assert "broken" in loaded.message and "\n" not in loaded.message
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
