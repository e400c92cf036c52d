"""Checks before saving: each problem is found exactly when it exists; the reachability rule is the world's."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

from game.sim.input import Stroke
from game.sim.level import Anchor, Block
from game.sim.rope_maker import GRAB_RADIUS, RopeRefused, make_rope
from game.app.editor.model import ANCHOR, BLOCK, CHARACTER_REF, GOAL_REF, AddAnchor, AddBlock, Ref, SetSetting
from game.app.editor.scene import new_level
from game.app.editor.validation import convex_overlap, hand_start, problems, reachable_anchors


def playable():
    level = new_level()
    level = AddBlock(Block("box", center=(200.0, 260.0), size=(200.0, 40.0))).apply(level)
    return AddAnchor(Anchor((400.0, 500.0))).apply(level)


def messages(level):
    return [p.message for p in problems(level)]


def test_a_playable_level_has_no_problem():
    assert messages(playable()) == []


def test_character_overlapping_a_block_is_found_and_standing_on_it_is_not():
    level = playable()
    block = level.blocks[0]
    top = block.center[1] + block.size[1] / 2
    standing = level.with_changes(character=level.character.__class__(start=(200.0, top + 20.0)))
    assert messages(standing) == []
    sunk = level.with_changes(character=level.character.__class__(start=(200.0, top + 19.0)))
    found = problems(sunk)
    assert [p.message for p in found] == ["the character overlaps block 1"]
    assert found[0].refs == (CHARACTER_REF, Ref(BLOCK, 0))


def test_an_anchor_inside_a_block_is_found():
    level = AddAnchor(Anchor((200.0, 260.0))).apply(playable())
    found = problems(level)
    assert [p.message for p in found] == ["anchor 2 is inside block 1"]
    assert found[0].refs == (Ref(ANCHOR, 1), Ref(BLOCK, 0))


def test_goal_outside_bounds_character_outside_and_character_in_goal():
    level = playable()
    out = level.with_changes(goal=level.goal.__class__(min=(1200.0, 200.0), max=(1300.0, 300.0)))
    assert messages(out) == ["the goal is not inside the level"]
    inside = level.with_changes(goal=level.goal.__class__(min=(80.0, 280.0), max=(320.0, 400.0)))
    assert messages(inside) == ["the character starts in the goal"]
    outside = level.with_changes(character=level.character.__class__(start=(-50.0, 300.0)))
    assert "the character starts outside the level" in messages(outside)


def test_a_goal_that_does_not_cover_the_top_of_its_platform_is_found():
    level = playable()  # block 1 spans x 100 to 300 with its top at y 280; the character is 28 x 40
    covering = level.with_changes(goal=level.goal.__class__(min=(86.0, 280.0), max=(314.0, 400.0)))
    assert messages(covering.with_changes(character=level.character.__class__(start=(600.0, 300.0)))) == []
    short = level.with_changes(goal=level.goal.__class__(min=(150.0, 280.0), max=(314.0, 400.0)),
                               character=level.character.__class__(start=(600.0, 300.0)))
    found = problems(short)
    assert [p.message for p in found] == ["the goal does not cover the top of block 1: it should span x 86 to 314"]
    assert found[0].refs == (GOAL_REF, Ref(BLOCK, 0))
    high = level.with_changes(goal=level.goal.__class__(min=(86.0, 310.0), max=(314.0, 400.0)),
                              character=level.character.__class__(start=(600.0, 300.0)))
    assert messages(high) == ["a character standing on block 1 (centre y 300) is not in the goal"]


def test_no_anchor():
    assert messages(new_level().with_changes(blocks=playable().blocks)) == ["the level has no anchor to draw a rope from"]


def test_reachability_boundary_is_the_longest_rope_plus_the_grab_radius():
    level = playable()
    distance = math.dist(level.anchors[0].position, hand_start(level))
    just = SetSetting("max_length", distance - GRAB_RADIUS + 0.01).apply(level)
    short = SetSetting("max_length", distance - GRAB_RADIUS - 0.01).apply(level)
    assert reachable_anchors(just) == (0,) and messages(just) == []
    assert reachable_anchors(short) == ()
    assert messages(short)[0].startswith("no rope of at most")
    tiny = SetSetting("max_length", 5.0).apply(level)
    assert "shorter than any rope" in messages(tiny)[0]


def test_the_rule_matches_the_rope_maker_for_a_free_anchor():
    """Inside the rule a straight stroke toward the hand is held; outside it no straight stroke reaching
    the grab circle is accepted (any curve is longer than the straight one)."""
    level = playable()
    anchor = np.array(level.anchors[0].position)
    hand = np.array(hand_start(level))
    distance = float(np.linalg.norm(hand - anchor))
    direction = (hand - anchor) / distance
    for slack, held in ((+3.0, True), (-3.0, False)):
        limit = distance - GRAB_RADIUS + slack
        limited = SetSetting("max_length", limit).apply(level)
        tip = anchor + direction * (distance - GRAB_RADIUS + 1.0)
        stroke = Stroke(tuple(map(tuple, anchor + np.linspace(0, 1, 30)[:, None] * (tip - anchor))), 1)
        assert (reachable_anchors(limited) == (0,)) is held
        if held:
            assert make_rope(stroke, limited, [(anchor, None)], hand).attached
        else:
            with pytest.raises(RopeRefused, match="too long"):
                make_rope(stroke, limited, [(anchor, None)], hand)


def _sample_overlap(p, q, n=60):
    """Brute force: some point of a fine grid strictly inside both polygons."""
    from game.sim.level import Block as B

    a, b = B("polygon", points=tuple(p)), B("polygon", points=tuple(q))
    xs = np.linspace(min(x for x, _ in p + q), max(x for x, _ in p + q), n)
    ys = np.linspace(min(y for _, y in p + q), max(y for _, y in p + q), n)
    return any(a.contains((x, y)) and b.contains((x, y)) for x in xs for y in ys)


@settings(max_examples=60, deadline=None)
@given(st.floats(-60, 60), st.floats(-60, 60), st.floats(0, 3.1))
@example(40.0, 0.0, 0.0)
@example(39.0, 0.0, 0.0)
def test_separating_axis_overlap_agrees_with_sampling(dx, dy, angle):
    square = [(-20.0, -20.0), (20.0, -20.0), (20.0, 20.0), (-20.0, 20.0)]
    box = Block("box", center=(dx, dy), size=(40.0, 20.0), angle=angle).vertices
    exact = convex_overlap(square, box)
    sampled = _sample_overlap(square, list(box))
    if sampled:
        assert exact
    if max(abs(dx), abs(dy)) < 15.0:
        assert exact
    if max(abs(dx), abs(dy)) > 20.0 + math.hypot(20.0, 10.0):
        assert not exact
