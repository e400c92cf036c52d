"""A rope made with the shipped settings (what a new level in the editor starts from) settles within 5 s.

The shipped rope is stiff and damped enough for it (``SHIPPED_ROPE``: margin 60,
damping 0.2, critical air drag). Critical damping calms a motion of angular
frequency omega at best like ``(1 + omega t) exp(-omega t)``; measured on this
553 px rope (2026-12-17), the distance from rest 5 s after letting go was
25.9 px at the old margin 20 and damping 0.1, 2.0 px at margin 50 and damping
0.2, 1.4 px at the shipped 60 and 0.2.
"""

import dataclasses

from game.app.editor.scene import new_level
from game.sim.input import TickInput
from game.sim.level import Anchor, Block
from game.sim.strokes import arched_stroke
from tests.sim.settle import SETTLED, settling

WALK = 40
PULL = WALK + 1
LET_GO = PULL + 60


def test_a_new_levels_rope_settles_within_5_s():
    level = new_level()  # the shipped rope and a climber of mass 0.1 (tests/app/editor/test_fields_and_save_as.py)
    start = level.character.start
    level = dataclasses.replace(
        level,
        anchors=(Anchor((start[0] + 300.0, 620.0)),),
        blocks=(Block(center=(start[0], start[1] - level.character.size[1] / 2 - 20.0), size=(240.0, 40.0)),),
    )
    hand = (start[0] + level.character.hand[0], start[1] + level.character.hand[1])
    stroke = arched_stroke(level.anchors[0].position, hand, 160.0, n_arcs=level.default_arcs)

    def inputs(tick):
        held = frozenset({"left"}) if 1 <= tick <= WALK else frozenset()
        pressed = frozenset({"action"}) if tick in (PULL, LET_GO) else frozenset()
        return TickInput(held, pressed, (stroke,) if tick == 0 else ())

    result = settling(level, inputs, LET_GO + 1)
    assert result is not None and result.first > 5 * SETTLED, "the rope was hardly loaded"
    assert result.last < SETTLED, f"{result.last:.1f} px from rest 5 s after letting go"
    assert result.highest < result.screen_top
