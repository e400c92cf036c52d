"""The editor's new fields (rope density, damping, air drag, margin, anchor motion, climber's mass), their ranges,
its new-level defaults (level 1's), and Save-as onto an existing file asking first."""

import pygame
import pytest

from game.app.editor.driver import Driver
from game.app.editor.fields import level_fields, selection_fields
from game.app.editor.limits import LIMITS
from game.app.editor.model import ANCHOR, CHARACTER_REF, Ref
from game.app.editor.scene import EditorScene, new_level
from game.sim.level import Anchor, default_levels_dir, load_level

from .test_scene import _field_pos, build


@pytest.fixture
def editor(make_app):
    def make(path=None, level=None):
        app = make_app(False, levels=[])
        return Driver(app, app.reset(EditorScene(app, path, level)))

    return make


def set_field(d, key, text):
    d.click_screen(_field_pos(d, key))
    d.type(text)


def test_new_levels_start_from_level_1s_settings():
    first = load_level(sorted(default_levels_dir().glob("01_*.json"))[0])
    level = new_level()
    assert (level.rope.rho_s, level.rope.margin, level.rope.damping, level.rope.drag) == (
        first.rope.rho_s, first.rope.margin, first.rope.damping, first.rope.drag)
    assert level.character.mass == first.character.mass
    assert (level.min_arcs, level.max_arcs, level.default_arcs) == (first.min_arcs, first.max_arcs,
                                                                     first.default_arcs)


def test_rope_settings_are_edited_in_the_panel(editor):
    d = editor()
    set_field(d, "rho_s", "0.0005")
    set_field(d, "damping", "0.1")
    set_field(d, "margin", "4")
    set_field(d, "drag", "0.5")
    rope = d.scene.level.rope
    assert (rope.rho_s, rope.damping, rope.margin, rope.drag) == (0.0005, 0.1, 4.0, 0.5)
    d.ctrl(pygame.K_z)
    assert d.scene.level.rope.drag == new_level().rope.drag and d.scene.level.rope.margin == 4.0
    d.ctrl(pygame.K_z)
    assert d.scene.level.rope.margin == new_level().rope.margin, "each field is one undoable edit"


@pytest.mark.parametrize("key, text", [("gravity.y", "-1e308"), ("gravity.x", "1e308"), ("rho_s", "1e-300"),
                                       ("rho_s", "1e300"), ("damping", "-1"), ("margin", "1"),
                                       ("drag", "-0.5"), ("drag", "1e3"), ("bounds.w", "1e308")])
def test_values_outside_their_range_are_refused_with_a_message(editor, key, text):
    d = editor()
    before = d.scene.level.to_dict()
    set_field(d, key, text)
    assert d.scene.level.to_dict() == before
    assert "is outside" in d.scene.status[0]


def test_an_anchor_gets_a_motion_and_loses_it(editor):
    d = editor(level=new_level().with_changes(anchors=(Anchor((640.0, 560.0)),)))
    d.scene.selection = (Ref(ANCHOR, 0),)
    set_field(d, "motion.period", "3")
    assert d.scene.level.anchors[0].motion is None and "amplitude first" in d.scene.status[0]
    set_field(d, "motion.x", "80")
    set_field(d, "motion.period", "3")
    set_field(d, "motion.phase", "90")
    motion = d.scene.level.anchors[0].motion
    assert motion.amplitude == (80.0, 0.0) and motion.period == 3.0 and motion.phase == pytest.approx(1.5708, 1e-4)
    set_field(d, "motion.x", "5000")
    assert "is outside" in d.scene.status[0] and d.scene.level.anchors[0].motion == motion
    set_field(d, "motion.x", "0")
    assert d.scene.level.anchors[0].motion is None


def test_the_climbers_mass_is_a_field(editor):
    d = editor()
    d.scene.selection = (CHARACTER_REF,)
    set_field(d, "mass", "0.25")
    assert d.scene.level.character.mass == 0.25
    set_field(d, "mass", "0")
    assert d.scene.level.character.mass == 0.25 and "is outside" in d.scene.status[0]


def test_every_field_is_checked_against_a_range():
    level = new_level().with_changes(anchors=(Anchor((640.0, 560.0)),))
    fields = level_fields(level) + selection_fields(level, (Ref(ANCHOR, 0),)) + \
        selection_fields(level, (CHARACTER_REF,))
    for field in fields:
        if field.key in ("name", "clamp"):
            continue
        with pytest.raises(ValueError, match="outside"):
            field.parse("1e300")
    assert all(r.low < r.high for r in LIMITS.values())


def test_save_as_onto_an_existing_file_asks_first(editor, tmp_path):
    other = tmp_path / "other.json"
    other.write_text("the other level")
    d = editor()
    build(d)
    d.ctrl(pygame.K_s, shift=True)
    d.type(str(other))
    assert other.read_text() == "the other level" and "exists" in d.scene.status[0]
    assert d.scene.prompt == str(other), "the prompt stays open"
    d.press(pygame.K_RETURN)
    assert load_level(other).to_dict() == d.scene.level.to_dict() and d.scene.path == other


def test_a_changed_name_or_escape_asks_again(editor, tmp_path):
    other = tmp_path / "other.json"
    other.write_text("the other level")
    d = editor()
    build(d)
    d.ctrl(pygame.K_s, shift=True)
    d.type(str(other))
    d.press(pygame.K_ESCAPE)
    d.ctrl(pygame.K_s, shift=True)
    d.type(str(other))
    assert other.read_text() == "the other level"


def test_every_field_stays_on_screen_in_the_smallest_window(make_app):
    from game.app.application import MIN_WINDOW
    from game.app.editor.layout import BOTTOM

    app = make_app(False, levels=[])
    app.resize(MIN_WINDOW)
    level = new_level().with_changes(anchors=(Anchor((640.0, 560.0)),))
    scene = app.reset(EditorScene(app, None, level))
    scene.selection = (Ref(ANCHOR, 0),)
    rows = scene.field_rows()
    assert len([f for _, f, _ in rows if f is not None]) == 21
    assert max(rect.bottom for rect, _, _ in rows) < MIN_WINDOW[1] - BOTTOM - 40, "room is left for the checks"
