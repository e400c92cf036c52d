"""Strokes become stable ropes that rest in the drawn shape, or get a reason."""

import math

import numpy as np
import pytest

from game.sim.input import Stroke
from game.sim.rope_maker import GRAB_RADIUS, RopeRefused, make_rope
from game.sim.strokes import looped_stroke

from .helpers import make_level

ANCHOR = (800.0, 500.0)
HAND = np.array((1000.0, 201.0))


def _make(stroke, level=None, angle=None, hand=HAND):
    return make_rope(stroke, level or make_level(), [(ANCHOR, angle)], hand)


def test_stroke_snaps_to_the_anchor_and_is_held_when_it_ends_at_the_hand():
    stroke = looped_stroke((812.0, 493.0), HAND, 0, 0.0)
    made = _make(stroke)
    curve = made.rod.curve
    assert made.anchor == 0 and made.attached
    assert np.array_equal(curve.origin, np.array(ANCHOR))
    assert curve.n_arcs == 6  # the level's default
    assert float(np.linalg.norm(curve.tip - HAND)) < 2.0


def test_rope_is_stable_with_the_exact_threshold_and_margin():
    made = _make(looped_stroke(ANCHOR, HAND, 2, 45.0, n_arcs=14))
    rod = made.rod
    assert rod.ei_min_exact > 0.0
    assert rod.ei == pytest.approx(1.5 * rod.ei_min_exact, rel=1e-12)
    assert rod.hessian_min_eigenvalue > 0.0
    # at rest in the drawn shape: the energy gradient vanishes at the fitted curvatures
    scale = rod.rho_s * 900.0 * rod.curve.total_length ** 2
    assert np.max(np.abs(rod.gradient(rod.curve.curvatures))) < 1e-9 * scale


def test_level_margin_and_bound_are_used():
    level = make_level(rope={"rho_s": 0.01, "margin": 3.0, "bound": "paper"})
    rod = _make(looped_stroke(ANCHOR, HAND, 2, 45.0, n_arcs=14), level).rod
    assert rod.ei == pytest.approx(3.0 * rod.ei_min_paper, rel=1e-12)


def test_tip_far_from_the_hand_is_not_held():
    made = _make(looped_stroke(ANCHOR, HAND - (GRAB_RADIUS + 20.0, 0.0), 0, 0.0))
    assert not made.attached


def test_fixed_clamp_angle_is_exact():
    angle = -math.pi / 4
    stroke = looped_stroke(ANCHOR, HAND, 0, 0.0)  # leaves at about -56 degrees
    curve = _make(stroke, angle=angle).rod.curve
    assert curve.theta0 == pytest.approx(angle, abs=1e-12)
    assert np.array_equal(curve.origin, np.array(ANCHOR))


@pytest.mark.parametrize(
    "stroke, level_changes, angle, reason",
    [
        (Stroke(((800.0, 500.0),)), {}, None, "draw a line from an anchor"),
        (looped_stroke((700.0, 500.0), HAND, 0, 0.0), {}, None, "start the rope on an anchor"),
        (Stroke(((800.0, 500.0), (805.0, 500.0))), {}, None, "the rope is too short"),
        (Stroke(((800.0, 500.0), (800.2, 500.0), (800.0, 500.1))), {}, None, "the rope is too short"),
        (looped_stroke(ANCHOR, HAND, 0, 0.0, n_arcs=30), {}, None, "allows 1 to 20 arcs, not 30"),
        (looped_stroke(ANCHOR, HAND, 0, 0.0), {}, math.pi / 2, "leave the anchor in the direction of its arrow"),
        (looped_stroke(ANCHOR, HAND, 0, 0.0), {"rope": {"max_length": 300.0}}, None, "the rope is too long (360 px"),
    ],
)
def test_strokes_that_cannot_become_ropes_say_why(stroke, level_changes, angle, reason):
    with pytest.raises(RopeRefused) as refusal:
        _make(stroke, make_level(**level_changes), angle)
    assert reason in str(refusal.value) and "\n" not in str(refusal.value)


def test_no_anchor_at_all():
    with pytest.raises(RopeRefused, match="no anchor"):
        make_rope(looped_stroke(ANCHOR, HAND, 0, 0.0), make_level(), [], HAND)
