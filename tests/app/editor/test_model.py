"""The editing model: each command, exact undo/redo, refused edits change nothing, geometry helpers."""

import math

import pytest
from hypothesis import example, given, settings, strategies as st

from game.sim.level import Anchor, Block, Level, LevelError
from game.app.editor import geometry as geo
from game.app.editor.model import (
    ANCHOR, BLOCK, CHARACTER_REF, GOAL_REF, AddAnchor, AddBlock, Delete, Duplicate, History, Move, PlaceCharacter, Ref,
    Rotate, Scale, SetAnchorAngle, SetBox, SetGoal, SetPolygon, SetSetting,
)
from game.app.editor.scene import new_level

TRIANGLE = ((500.0, 300.0), (600.0, 300.0), (560.0, 380.0))


def built() -> Level:
    level = new_level()
    for command in (AddBlock(Block("box", center=(200.0, 100.0), size=(200.0, 40.0))),
                    AddBlock(Block("polygon", points=TRIANGLE)),
                    AddAnchor(Anchor((640.0, 500.0)))):
        level = command.apply(level)
    return level


def test_adding_things_appends_them():
    level = built()
    assert [b.shape for b in level.blocks] == ["box", "polygon"]
    assert level.anchors[0].position == (640.0, 500.0)


def test_move_shifts_every_selected_thing_by_the_same_delta():
    level = built()
    refs = (Ref(BLOCK, 0), Ref(BLOCK, 1), Ref(ANCHOR, 0), CHARACTER_REF, GOAL_REF)
    moved = Move(refs, (10.0, -20.0)).apply(level)
    assert moved.blocks[0].center == (210.0, 80.0)
    assert moved.blocks[1].points == tuple((x + 10.0, y - 20.0) for x, y in TRIANGLE)
    assert moved.anchors[0].position == (650.0, 480.0)
    assert moved.character.start == (210.0, 280.0)
    assert moved.goal.min == (1050.0, 180.0) and moved.goal.max == (1190.0, 320.0)
    assert moved.blocks[0].size == level.blocks[0].size


def test_rotating_a_quarter_turn_four_times_comes_back():
    level = built()
    refs = (Ref(BLOCK, 0), Ref(BLOCK, 1), Ref(ANCHOR, 0))
    level = SetAnchorAngle(0, 0.3).apply(level)
    turned = level
    for _ in range(4):
        turned = Rotate(refs, math.pi / 2, (400.0, 300.0)).apply(turned)
    for a, b in zip(turned.blocks[1].points, level.blocks[1].points):
        assert a == pytest.approx(b, abs=1e-9)
    assert turned.blocks[0].center == pytest.approx(level.blocks[0].center, abs=1e-9)
    assert turned.blocks[0].angle == pytest.approx(2 * math.pi)
    assert turned.anchors[0].angle == pytest.approx(0.3 + 2 * math.pi)


def test_rotation_turns_a_box_about_the_pivot():
    level = built()
    turned = Rotate((Ref(BLOCK, 0),), math.pi / 2, (0.0, 0.0)).apply(level)
    assert turned.blocks[0].center == pytest.approx((-100.0, 200.0))
    assert turned.blocks[0].angle == pytest.approx(math.pi / 2)


def test_scale_grows_sizes_and_spreads_points_about_the_pivot():
    level = built()
    scaled = Scale((Ref(BLOCK, 0), GOAL_REF), 2.0, (200.0, 100.0)).apply(level)
    assert scaled.blocks[0].size == (400.0, 80.0) and scaled.blocks[0].center == (200.0, 100.0)
    assert scaled.goal.max[0] - scaled.goal.min[0] == pytest.approx(280.0)
    with pytest.raises(ValueError):
        Scale((Ref(BLOCK, 0),), 0.0, (0.0, 0.0)).apply(level)


def test_duplicate_appends_shifted_copies_of_blocks_and_anchors_only():
    level = built()
    command = Duplicate((Ref(BLOCK, 1), Ref(ANCHOR, 0), CHARACTER_REF), (20.0, -20.0))
    after = command.apply(level)
    assert after.blocks[:2] == level.blocks and after.blocks[2].points == tuple((x + 20, y - 20) for x, y in TRIANGLE)
    assert after.anchors[1].position == (660.0, 480.0) and after.character == level.character
    assert command.new_refs(after) == (Ref(BLOCK, 2), Ref(ANCHOR, 1))
    with pytest.raises(ValueError):
        Duplicate((GOAL_REF,), (1.0, 1.0)).apply(level)


def test_delete_removes_blocks_and_anchors_but_never_the_character_or_goal():
    level = built()
    after = Delete((Ref(BLOCK, 0), Ref(ANCHOR, 0), CHARACTER_REF)).apply(level)
    assert [b.shape for b in after.blocks] == ["polygon"] and after.anchors == ()
    assert after.character == level.character
    with pytest.raises(ValueError, match="cannot be deleted"):
        Delete((CHARACTER_REF, GOAL_REF)).apply(level)
    with pytest.raises(IndexError):
        Delete((Ref(BLOCK, 7),)).apply(level)


def test_settings_and_placements():
    level = built()
    level = SetSetting("name", "Arch").apply(level)
    level = SetSetting("gravity", (0.0, -450.0)).apply(level)
    level = SetSetting("arcs", (2, 9, 4)).apply(level)
    level = SetSetting("margin", 2.5).apply(level)
    level = SetSetting("max_length", 400.0).apply(level)
    level = SetSetting("par_time", 6.5).apply(level)
    level = PlaceCharacter((300.0, 141.0)).apply(level)
    level = SetGoal((900.0, 400.0), (800.0, 300.0)).apply(level)
    level = SetBox(0, (1.0, 2.0), (30.0, 40.0), 0.5).apply(level)
    assert (level.name, level.gravity, level.min_arcs, level.max_arcs, level.default_arcs) == (
        "Arch", (0.0, -450.0), 2, 9, 4)
    assert (level.rope.margin, level.rope.max_length, level.par_time) == (2.5, 400.0, 6.5)
    assert level.character.start == (300.0, 141.0)
    assert level.goal.min == (800.0, 300.0) and level.goal.max == (900.0, 400.0)
    assert level.blocks[0].center == (1.0, 2.0) and level.blocks[0].angle == 0.5


@pytest.mark.parametrize("command, message", [
    (SetSetting("margin", 1.0), "margin"),
    (SetSetting("arcs", (5, 3, 4)), "arcs"),
    (SetSetting("name", " "), "name"),
    (SetSetting("par_time", -1.0), "par_time"),
    (SetPolygon(1, ((0.0, 0.0), (10.0, 0.0), (5.0, 1.0), (5.0, 10.0), (0.0, 10.0))), "convex"),
    (SetBox(0, (0.0, 0.0), (0.0, 10.0), 0.0), "size"),
    (SetGoal((0.0, 0.0), (0.0, 10.0)), "goal"),
])
def test_an_invalid_edit_raises_and_the_history_keeps_the_level(command, message):
    history = History(built())
    before = history.level
    with pytest.raises(LevelError, match=message):
        history.apply(command)
    assert history.level is before and not history.can_undo


COMMANDS = st.one_of(
    st.builds(lambda x, y: AddAnchor(Anchor((x, y))), st.floats(0, 1280), st.floats(0, 720)),
    st.builds(lambda x, y, w, h: AddBlock(Block("box", center=(x, y), size=(w, h))),
              st.floats(0, 1280), st.floats(0, 720), st.floats(1, 300), st.floats(1, 300)),
    st.builds(lambda dx, dy: Move((Ref(BLOCK, 0), CHARACTER_REF), (dx, dy)), st.floats(-50, 50), st.floats(-50, 50)),
    st.builds(lambda a: Rotate((Ref(BLOCK, 1), GOAL_REF), a, (300.0, 300.0)), st.floats(-3, 3)),
    st.builds(lambda f: Scale((Ref(BLOCK, 0),), f, (0.0, 0.0)), st.floats(0.5, 2.0)),
    st.builds(lambda i: Delete((Ref(ANCHOR, i),)), st.integers(0, 3)),
    st.builds(lambda m: SetSetting("margin", m), st.floats(0.5, 3.0)),
    st.builds(lambda i: Duplicate((Ref(BLOCK, i), Ref(ANCHOR, 0)), (20.0, -20.0)), st.integers(0, 3)),
)


@settings(max_examples=60, deadline=None)
@given(st.lists(COMMANDS, max_size=12))
@example([SetSetting("margin", 1.0), Delete((Ref(ANCHOR, 5),))])
def test_undo_all_returns_the_start_and_redo_all_the_end_exactly(commands):
    start = built()
    history = History(start)
    levels = [start]
    for command in commands:
        try:
            history.apply(command)
        except (LevelError, ValueError, IndexError):
            assert history.level is levels[-1]
            continue
        if history.level is not levels[-1]:
            levels.append(history.level)
    final = history.level
    for expected in reversed(levels[:-1]):
        assert history.undo() is not None
        assert history.level.to_dict() == expected.to_dict()
    assert history.undo() is None and history.level is start
    while history.redo() is not None:
        pass
    assert history.level.to_dict() == final.to_dict()
    assert history.dirty == (final.content_hash != start.content_hash)


def test_a_new_edit_clears_redo_and_saving_clears_dirty():
    history = History(built())
    history.apply(Move((CHARACTER_REF,), (5.0, 0.0)))
    history.undo()
    assert history.can_redo and not history.dirty
    history.apply(Move((CHARACTER_REF,), (0.0, 5.0)))
    assert not history.can_redo and history.dirty
    history.mark_saved()
    assert not history.dirty
    history.undo()
    assert history.dirty


def test_an_edit_that_changes_nothing_is_not_an_undo_step():
    history = History(built())
    history.apply(PlaceCharacter(history.level.character.start))
    assert not history.can_undo


# ------------------------------------------------------------- geometry
@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=3, max_size=25))
@example([(0, 0), (10, 0), (5, 0), (0, 10)])
def test_convex_hull_is_convex_counter_clockwise_and_contains_every_point(points):
    hull = geo.convex_hull(points)
    if len(hull) < 3:
        return
    assert geo.polygon_area(hull) > 0.0
    n = len(hull)
    for i in range(n):
        a, b, c = hull[i], hull[(i + 1) % n], hull[(i + 2) % n]
        assert (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0
    assert all(geo.point_in_polygon((float(x), float(y)), hull) for x, y in points)


@settings(max_examples=80, deadline=None)
@given(st.floats(-3.2, 3.2), st.integers(0, 3), st.floats(-200, 200), st.floats(-200, 200))
@example(0.0, 2, 300.0, 100.0)
def test_resizing_a_box_keeps_the_opposite_corner_and_puts_the_dragged_one_on_the_mouse(angle, corner, dx, dy):
    centre, size = (100.0, 50.0), (80.0, 30.0)
    before = Block("box", center=centre, size=size, angle=angle).vertices
    fixed = before[(corner + 2) % 4]
    target = (before[corner][0] + dx, before[corner][1] + dy)
    new_centre, new_size = geo.resize_box(centre, size, angle, corner, target, min_size=0.0)
    after = Block("box", center=new_centre, size=(max(new_size[0], 1e-9), max(new_size[1], 1e-9)), angle=angle).vertices
    assert after[(corner + 2) % 4] == pytest.approx(fixed, abs=1e-6)
    local = geo.box_local(fixed, angle, target)
    signs = ((-1, -1), (1, -1), (1, 1), (-1, 1))[corner]
    if signs[0] * local[0] > 0 and signs[1] * local[1] > 0:
        assert after[corner] == pytest.approx(target, abs=1e-6)


def test_pick_prefers_anchors_then_the_character_then_blocks_over_the_goal():
    level = built()
    assert geo.pick(level, (645.0, 505.0)) == Ref(ANCHOR, 0)
    assert geo.pick(level, level.character.start) == CHARACTER_REF
    assert geo.pick(level, (200.0, 100.0)) == Ref(BLOCK, 0)
    assert geo.pick(level, (1100.0, 250.0)) == GOAL_REF
    assert geo.pick(level, (10.0, 700.0)) is None
    assert set(geo.refs_in_rect(level, (0.0, 0.0), (450.0, 400.0))) == {Ref(BLOCK, 0), CHARACTER_REF}


def test_snap():
    assert geo.snap(29.0, 20.0) == 20.0 and geo.snap(31.0, 20.0) == 40.0 and geo.snap(3.3, 0.0) == 3.3
    assert geo.snap_point((-9.0, 11.0), 20.0) == (-0.0, 20.0)
