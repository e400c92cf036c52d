"""The editor driven headless by synthetic mouse and key events: build a level from nothing, undo and
redo through it, save it, load it back identical, test-play it; failed saves keep the level."""

import errno
import math
import os

import pygame
import pytest

from game.sim import atomic_io
from game.sim.level import load_level
from game.app.editor import autosave
from game.app.editor.driver import Driver
from game.app.editor.model import BLOCK, CHARACTER_REF, Ref
from game.app.editor.scene import EditorScene, new_level, resolve_save_path
from game.app.editor.testplay import TestPlayScene


@pytest.fixture
def editor(make_app):
    def make(drawn=False, path=None, level=None, **kw):
        app = make_app(drawn, levels=[])
        scene = app.reset(EditorScene(app, path, level, **kw))
        return Driver(app, scene)

    return make


def build(d):
    """A whole level by hand; returns the level after every edit."""
    steps = []

    def note():
        steps.append(d.scene.level)

    d.press(pygame.K_b)
    d.drag((100, 200), (400, 240)); note()
    d.drag((900, 200), (1200, 240)); note()
    d.press(pygame.K_p)
    for p in ((500, 400), (600, 400), (560, 480)):
        d.click(p)
    d.press(pygame.K_RETURN); note()
    d.press(pygame.K_a)
    d.click((640, 563)); note()
    d.press(pygame.K_c)
    d.click((244, 258)); note()
    d.press(pygame.K_o)
    d.drag((880, 240), (1220, 400)); note()  # the goal covers the top of its platform (block 2)
    d.press(pygame.K_v)
    d.click((640, 560))
    d.press(pygame.K_f); note()
    d.click_screen(_field_pos(d, "name"))
    d.type("Made by hand"); note()
    d.click_screen(_field_pos(d, "par_time"))
    d.type("8"); note()
    return steps


def _field_pos(d, key):
    for rect, field, _ in d.scene.field_rows():
        if field is not None and field.key == key:
            return rect.right - 20, rect.centery
    raise KeyError(key)


def test_build_a_level_from_nothing(editor):
    d = editor()
    steps = build(d)
    level = d.scene.level
    assert [b.shape for b in level.blocks] == ["box", "box", "polygon"]
    assert level.blocks[0].center == (250.0, 220.0) and level.blocks[0].size == (300.0, 40.0)
    assert set(level.blocks[2].points) == {(500.0, 400.0), (600.0, 400.0), (560.0, 480.0)}
    assert level.anchors[0].position == (640.0, 560.0), "the grid snaps to 20 px"
    assert level.anchors[0].angle == pytest.approx(-math.pi / 2)
    assert level.character.start == (240.0, 260.0)
    assert (level.goal.min, level.goal.max) == ((880.0, 240.0), (1220.0, 400.0))
    assert (level.name, level.par_time) == ("Made by hand", 8.0)
    assert len(steps) == len(set(s.content_hash for s in steps)), "every gesture was one edit"
    assert d.scene.problems() == []


def test_undo_and_redo_through_the_whole_build(editor):
    d = editor()
    start = d.scene.level
    steps = build(d)
    for expected in reversed([start] + steps[:-1]):
        d.ctrl(pygame.K_z)
        assert d.scene.level.to_dict() == expected.to_dict()
    d.ctrl(pygame.K_z)
    assert d.scene.status[0] == "nothing to undo"
    for expected in steps[:-1]:
        d.ctrl(pygame.K_y)
        assert d.scene.level.to_dict() == expected.to_dict()
    d.ctrl(pygame.K_z, shift=True)
    assert d.scene.level.to_dict() == steps[-1].to_dict()


def test_save_as_then_load_back_identical(editor, tmp_path):
    d = editor()
    build(d)
    target = tmp_path / "made.json"
    d.ctrl(pygame.K_s, shift=True)
    assert d.scene.prompt == ""
    d.type(str(target))
    assert d.scene.path == target and not d.scene.history.dirty, d.scene.status
    loaded = load_level(target)
    assert loaded.to_dict() == d.scene.level.to_dict() and loaded.content_hash == d.scene.level.content_hash
    reopened = editor(path=target, level=loaded)
    assert reopened.scene.level.to_dict() == d.scene.level.to_dict() and not reopened.scene.history.dirty


def test_save_asks_again_when_checks_fail(editor, tmp_path):
    target = tmp_path / "bad.json"
    d = editor(path=target)
    d.ctrl(pygame.K_s)
    assert not target.exists() and "Ctrl+S again" in d.scene.status[0]
    d.ctrl(pygame.K_s)
    assert target.exists() and load_level(target).to_dict() == d.scene.level.to_dict()


def test_a_full_disk_keeps_the_level_and_says_so(editor, tmp_path, monkeypatch):
    target = tmp_path / "level.json"
    d = editor(path=target)
    build(d)
    d.ctrl(pygame.K_s)
    before = target.read_text()
    d.press(pygame.K_RIGHT)
    edited = d.scene.level

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(atomic_io.os, "fsync", full)
    d.ctrl(pygame.K_s)
    assert "the disk is full" in d.scene.status[0] and "kept" in d.scene.status[0]
    assert d.scene.level is edited and d.scene.history.dirty
    assert target.read_text() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp-")], "no half-written file is left"
    monkeypatch.undo()
    d.ctrl(pygame.K_s)
    assert load_level(target).to_dict() == edited.to_dict() and not d.scene.history.dirty


def test_a_read_only_file_keeps_the_level_and_says_so(editor, tmp_path, monkeypatch):
    target = tmp_path / "level.json"
    d = editor(path=target)
    build(d)

    def read_only(*args, **kwargs):
        raise PermissionError(errno.EROFS, "Read-only file system")

    monkeypatch.setattr(atomic_io.tempfile, "mkstemp", read_only)
    d.ctrl(pygame.K_s)
    assert "read-only" in d.scene.status[0] and d.scene.history.dirty
    assert not target.exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes through read-only permissions")
def test_a_real_read_only_file(editor, tmp_path):
    target = tmp_path / "level.json"
    d = editor(path=target)
    build(d)
    d.ctrl(pygame.K_s)
    target.chmod(0o444)
    d.press(pygame.K_RIGHT)
    d.ctrl(pygame.K_s)
    assert "read-only" in d.scene.status[0] and d.scene.history.dirty


def test_every_edit_is_autosaved_and_offered_back_on_start(editor, tmp_path):
    target = tmp_path / "level.json"
    d = editor(path=target)
    build(d)
    side = autosave.side_path(target)
    assert load_level(side).to_dict() == d.scene.level.to_dict()
    d.ctrl(pygame.K_s)
    assert not side.exists(), "saving removes the autosave"
    d.press(pygame.K_DELETE)
    crashed = d.scene.level
    assert side.exists()
    again = editor(path=target, level=load_level(target))
    assert again.scene.restore is not None
    again.press(pygame.K_b)
    assert again.scene.tools.tool == "select", "the restore question comes first"
    again.press(pygame.K_r)
    assert again.scene.level.to_dict() == crashed.to_dict() and again.scene.history.dirty
    again.ctrl(pygame.K_z)
    assert again.scene.level.to_dict() == load_level(target).to_dict()
    declined = editor(path=target, level=load_level(target))
    declined.press(pygame.K_n)
    assert declined.scene.restore is None and not side.exists()


def test_undoing_back_to_the_saved_level_removes_the_autosave(editor, tmp_path):
    target = tmp_path / "level.json"
    d = editor(path=target)
    build(d)
    d.ctrl(pygame.K_s)
    d.press(pygame.K_RIGHT)
    assert autosave.side_path(target).exists()
    d.ctrl(pygame.K_z)
    assert not autosave.side_path(target).exists()
    assert editor(path=target, level=load_level(target)).scene.restore is None


def test_a_failed_autosave_is_a_message_not_a_crash(editor, tmp_path, monkeypatch):
    d = editor(path=tmp_path / "level.json")

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(atomic_io.tempfile, "mkstemp", full)
    d.press(pygame.K_a)
    d.click((640, 560))
    assert d.scene.status[0].startswith("autosave failed") and "disk is full" in d.scene.status[0]
    assert len(d.scene.level.anchors) == 1


def test_an_older_or_identical_autosave_is_not_offered(tmp_path):
    target = tmp_path / "level.json"
    level = new_level()
    target.write_text(level.to_json())
    autosave.write(level, target)
    assert autosave.pending(target) is None, "same content"
    changed = level.with_changes(name="Changed")
    autosave.write(changed, target)
    assert autosave.pending(target).to_dict() == changed.to_dict()
    os.utime(autosave.side_path(target), ns=(1, 1))
    assert autosave.pending(target) is None, "older than the level"
    autosave.side_path(target).write_text("{broken")
    os.utime(autosave.side_path(target), None)
    assert autosave.pending(target) is None, "an unreadable autosave is ignored"


def test_test_play_and_back_leaves_the_level_unchanged(editor):
    d = editor(drawn=True)
    build(d)
    level, revision = d.scene.level, d.scene.history.revision
    d.press(pygame.K_t)
    play = d.app.scenes.top
    assert isinstance(play, TestPlayScene) and play.level is level
    d.frame(ticks=10)
    assert play.world.tick >= 10
    d.press(pygame.K_t)
    assert d.app.scenes.top is d.scene
    assert d.scene.level is level and d.scene.history.revision == revision
    assert d.app.progress.best_ticks == {}


def test_test_play_needs_an_anchor(editor):
    d = editor()
    d.press(pygame.K_t)
    assert d.app.scenes.top is d.scene and "anchor" in d.scene.status[0]


def test_multi_selection_moves_together_and_deletes(editor):
    d = editor()
    build(d)
    d.drag((60, 160), (640, 520))
    chosen = set(d.scene.selection)
    assert chosen == {Ref(BLOCK, 0), Ref(BLOCK, 2), CHARACTER_REF}
    before = d.scene.level
    d.drag((560, 430), (600, 470))
    after = d.scene.level
    assert after.blocks[0].center == (before.blocks[0].center[0] + 40, before.blocks[0].center[1] + 40)
    assert after.character.start == (before.character.start[0] + 40, before.character.start[1] + 40)
    assert after.blocks[1] == before.blocks[1]
    d.press(pygame.K_DELETE)
    assert len(d.scene.level.blocks) == 1 and d.scene.level.character == after.character


def test_ctrl_d_duplicates_the_selection_and_selects_the_copy(editor):
    d = editor()
    build(d)
    d.click((250, 220))
    d.ctrl(pygame.K_d)
    level = d.scene.level
    assert len(level.blocks) == 4 and d.scene.selection == (Ref(BLOCK, 3),)
    assert level.blocks[3].center == (270.0, 200.0) and level.blocks[3].size == level.blocks[0].size
    d.ctrl(pygame.K_z)
    assert len(d.scene.level.blocks) == 3


def test_shift_click_adds_and_removes(editor):
    d = editor()
    build(d)
    d.click((250, 220))
    d.drag((1050, 220), (1050, 220), shift=True)
    assert set(d.scene.selection) == {Ref(BLOCK, 0), Ref(BLOCK, 1)}
    d.drag((250, 220), (250, 220), shift=True)
    assert d.scene.selection == (Ref(BLOCK, 1),)


def test_handles_resize_rotate_and_clamp(editor):
    d = editor()
    build(d)
    d.click((250, 220))
    d.drag((400, 240), (500, 260))
    box = d.scene.level.blocks[0]
    assert box.center == (300.0, 230.0) and box.size == (400.0, 60.0)
    handle = next(h for h in d.scene.tools.handles(d.scene.level, d.scene.selection) if h.kind == "rotate")
    centre = box.center
    radius = math.dist(handle.position, centre)
    d.drag(handle.position, (centre[0] - radius, centre[1]))
    assert d.scene.level.blocks[0].angle == pytest.approx(math.pi / 2)
    d.click((640, 560))
    clamp = d.scene.tools.handles(d.scene.level, d.scene.selection)[0]
    d.drag(clamp.position, (700, 620))
    assert d.scene.level.anchors[0].angle == pytest.approx(math.pi / 4)


def test_grid_toggle_zoom_and_pan(editor):
    d = editor()
    d.press(pygame.K_g)
    assert not d.scene.tools.snapping
    d.press(pygame.K_a)
    d.click((633.3, 501.7))
    assert d.scene.level.anchors[0].position == pytest.approx((633.3, 501.7), abs=2.0)
    assert d.scene.level.anchors[0].position != (640.0, 500.0)
    pos = d.screen((300, 300))
    before = d.scene.to_world(pos)
    d.frame([pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(0, 0), buttons=(0, 0, 0)),
             pygame.event.Event(pygame.MOUSEWHEEL, x=0, y=2, flipped=False)])
    assert d.scene.zoom == pytest.approx(1.44)
    assert d.scene.to_world(pos) == pytest.approx(before, abs=1e-6), "zoom keeps the point under the mouse"
    centre = d.scene.centre
    from game.app.editor.driver import button_event, motion_event

    d.frame([button_event(pos, 2), motion_event((pos[0] + 100, pos[1]), (0, 1, 0)),
             button_event((pos[0] + 100, pos[1]), 2, down=False)])
    assert d.scene.centre[0] == pytest.approx(centre[0] - 100 / d.scene.scale())
    d.press(pygame.K_HOME)
    assert d.scene.zoom == 1.0


def test_bad_field_entry_is_a_message_and_changes_nothing(editor):
    d = editor()
    level = d.scene.level
    d.click_screen(_field_pos(d, "margin"))
    d.type("abc")
    assert "type a number" in d.scene.status[0] and d.scene.level is level
    d.click_screen(_field_pos(d, "margin"))
    d.type("0.5")
    assert "is outside 1.05 to 100" in d.scene.status[0] and d.scene.level is level


def test_resolve_save_path(tmp_path):
    from game.sim.level import default_levels_dir

    assert resolve_save_path("arch") == default_levels_dir() / "arch.json"
    assert resolve_save_path(str(tmp_path / "x")) == tmp_path / "x.json"
    with pytest.raises(ValueError):
        resolve_save_path("  ")


def test_drawing_changes_nothing(editor):
    d = editor(drawn=True)
    build(d)
    d.click((250, 220))
    before = (d.scene.level, d.scene.selection, d.scene.history.revision, d.scene.status)
    for _ in range(3):
        d.app.draw(d.app.screen, 0.5)
    assert (d.scene.level, d.scene.selection, d.scene.history.revision, d.scene.status) == before
