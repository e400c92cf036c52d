"""Level model and format: round trips, one-line errors, newer minor versions, atomic saves."""

import json
import os

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.sim.atomic_io import AtomicWriteError
from game.sim.level import (
    SHIPPED_ROPE, SOFT_ROPE, Level, LevelError, level_from_dict, level_problems, list_levels, load_level, save_level,
)

from .helpers import corrupted, item_paths, json_values, level_dict, make_level


def test_round_trip_through_a_file_is_identical(tmp_path):
    level = make_level()
    path = tmp_path / "a.json"
    save_level(level, path)
    again = load_level(path)
    assert again == level
    assert again.to_dict() == level.to_dict()
    assert again.content_hash == level.content_hash


def test_content_hash_changes_with_any_value():
    base = make_level()
    moved = make_level(gravity=[0.0, -901.0])
    assert base.content_hash != moved.content_hash


def test_box_vertices_are_counter_clockwise_and_rotate():
    block = make_level().blocks[0]
    xs = [v[0] for v in block.vertices]
    assert min(xs) == 850.0 and max(xs) == 1150.0
    assert block.contains((1000.0, 150.0)) and not block.contains((1000.0, 171.0))


@pytest.mark.parametrize(
    "change, message",
    [
        ({"gravity": [0.0]}, "gravity must be a list of 2 numbers"),
        ({"gravity": [0.0, "x"]}, "gravity[1] must be a number"),
        ({"bounds": [10, 0, 5, 720]}, "bounds must be"),
        ({"arcs": {"min": 3, "max": 2}}, "arcs must satisfy"),
        ({"blocks": [{"shape": "circle"}]}, 'blocks[0].shape must be "box" or "polygon"'),
        ({"blocks": [{"shape": "box", "center": [0, 0], "size": [-1, 2]}]}, "blocks[0].size[0] must be from 1 to 20000"),
        ({"blocks": [{"shape": "polygon", "points": [[0, 0], [10, 0], [0, 10], [10, 10]]}]}, "convex"),
        ({"anchors": [{"angle": 0.0}]}, "anchors[0].position is missing"),
        ({"rope": {"margin": 1.0}}, "rope.margin must be > 1"),
        ({"rope": {"bound": "loose"}}, 'rope.bound must be "exact" or "paper"'),
        ({"goal": {"min": [5, 5], "max": [0, 0]}}, "goal.min must be below"),
        ({"colour": "red"}, "unknown key 'colour'"),
        ({"version": "2.0"}, "level format 2.0 is not supported"),
        ({"version": 1}, "version must be text"),
        ({"format": "other"}, "not a level file"),
        ({"name": ""}, "name must not be empty"),
    ],
)
def test_bad_levels_get_one_line_errors(change, message):
    with pytest.raises(LevelError) as error:
        level_from_dict(level_dict(**change))
    text = str(error.value)
    assert message in text and "\n" not in text


def test_nested_unknown_key_is_named_with_its_path():
    data = level_dict()
    data["character"]["hat"] = True
    with pytest.raises(LevelError, match=r"unknown key 'character.hat'"):
        level_from_dict(data)


def test_newer_minor_version_keeps_unknown_keys_at_every_depth(tmp_path):
    data = level_dict(version="1.7", weather={"wind": [3, 0]})
    data["blocks"][0]["texture"] = "stone"
    data["arcs"]["hint"] = 4
    level = level_from_dict(data)
    path = tmp_path / "newer.json"
    save_level(level, path)
    written = json.loads(path.read_text())
    assert written["version"] == "1.7"
    assert written["weather"] == {"wind": [3, 0]}
    assert written["blocks"][0]["texture"] == "stone"
    assert written["arcs"]["hint"] == 4


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "not valid JSON"),
        ('{"format": "springline-level", "version": "1.0", "name"', "not valid JSON"),
        ("[1, 2]", "a level must be a JSON object"),
        ('{"format": "springline-level", "version": "1.0", "gravity": [NaN, 0]}', "NaN is not a finite number"),
    ],
)
def test_corrupted_and_truncated_files_get_one_line_errors(tmp_path, text, message):
    path = tmp_path / "broken.json"
    path.write_text(text)
    with pytest.raises(LevelError) as error:
        load_level(path)
    assert str(error.value).startswith("broken.json: ") and message in str(error.value)
    assert "\n" not in str(error.value)


def test_truncated_real_level_is_refused(tmp_path):
    text = make_level().to_json()
    path = tmp_path / "cut.json"
    path.write_text(text[: len(text) // 2])
    with pytest.raises(LevelError, match="cut.json: not valid JSON"):
        load_level(path)


def test_missing_file_and_binary_file(tmp_path):
    with pytest.raises(LevelError, match="no such level file"):
        load_level(tmp_path / "none.json")
    path = tmp_path / "bin.json"
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(LevelError, match="not a text file"):
        load_level(path)


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_save_into_read_only_folder_keeps_old_file(tmp_path):
    path = tmp_path / "level.json"
    old = make_level()
    save_level(old, path)
    before = path.read_bytes()
    os.chmod(tmp_path, 0o500)
    try:
        with pytest.raises(AtomicWriteError, match="read-only") as error:
            save_level(make_level(name="New"), path)
        assert "\n" not in str(error.value)
    finally:
        os.chmod(tmp_path, 0o700)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["level.json"]


def test_full_disk_keeps_old_file(tmp_path, monkeypatch):
    path = tmp_path / "level.json"
    save_level(make_level(), path)
    before = path.read_bytes()

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(AtomicWriteError, match="the disk is full"):
        save_level(make_level(name="New"), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["level.json"]


def test_problems_for_the_editor():
    assert level_problems(make_level()) == []
    bad = make_level(
        character={"start": [1000.0, 150.0]},
        anchors=[{"position": [200.0, 150.0]}],
        goal={"min": [-50.0, 0.0], "max": [10.0, 10.0]},
    )
    problems = level_problems(bad)
    assert "the character overlaps block 0" in problems
    assert "anchor 0 is inside block 1" in problems
    assert "the goal is not inside the level bounds" in problems


def test_repository_levels_load_in_play_order():
    paths = list_levels()
    assert [p.name for p in paths] == sorted(p.name for p in paths)
    for path in paths:
        assert isinstance(load_level(path), Level)
        assert level_problems(load_level(path)) == []


def test_read_only_target_as_the_system_reports_it_keeps_old_file(tmp_path, monkeypatch):
    # Root ignores permission bits, so the refusal a read-only folder gives is injected.
    import errno
    import tempfile

    path = tmp_path / "level.json"
    save_level(make_level(), path)
    before = path.read_bytes()

    def refuse(*args, **kwargs):
        raise OSError(errno.EROFS, "Read-only file system")

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    with pytest.raises(AtomicWriteError, match="cannot save .*level.json: the file or its folder is read-only"):
        save_level(make_level(name="New"), path)
    assert path.read_bytes() == before


ALL_PATHS = [p for p in item_paths(level_dict()) if p]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(ALL_PATHS), json_values)
@example(("character", "size"), [0, 1])
@example(("blocks", 1, "points"), [[0, 0], [1, 1]])
@example(("anchors", 0, "motion"), {"amplitude": [1, 1], "period": 0})
def test_any_corrupted_value_gives_a_level_error_or_a_valid_level(path, value):
    data = corrupted(level_dict(), path, value)
    try:
        level = level_from_dict(data)
    except LevelError as error:
        assert "\n" not in str(error) and str(error)
        return
    assert level_from_dict(level.to_dict()) == level


def test_every_level_of_the_worlds_has_the_shipped_rope_or_the_soft_one():
    # (90_editor_made is its maker's: the editor's rope with a length limit)
    ropes = {path.name: load_level(path).rope for path in list_levels() if path.name[0] in "0123"}
    assert all(rope in (SHIPPED_ROPE, SOFT_ROPE) for rope in ropes.values()), ropes
    # most play the rope a new level gets
    assert sum(rope == SHIPPED_ROPE for rope in ropes.values()) > len(ropes) / 2
