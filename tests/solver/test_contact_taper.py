"""A tapered capsule: the rope's contact radius falls linearly from its clamp to its tip, as the rope is drawn."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.dynamics import contact

FLOOR = contact.Obstacles.of([[(-50.0, -40.0), (250.0, -40.0), (250.0, 0.0), (-50.0, 0.0)]], [0.5])


def test_the_radius_is_the_clamp_radius_at_the_clamp_and_the_tip_radius_at_the_tip():
    lengths = np.array([30.0, 50.0, 20.0])
    radius = contact.radius_along(lengths, (4.5, 1.5), np.array([0, 1, 2, 2]), np.array([0.0, 20.0, 0.0, 20.0]))
    assert radius == pytest.approx([4.5, 4.5 - 3.0 * 0.5, 4.5 - 3.0 * 0.8, 1.5], abs=1e-12)
    assert contact.radii(3.0) == (3.0, 3.0)
    assert np.all(contact.radius_along(lengths, 3.0, np.array([0, 2]), np.array([1.0, 20.0])) == 3.0)


@pytest.mark.parametrize("radius", [(4.5, 1.5), (1.5, 4.5), 3.0])
def test_a_straight_rope_over_a_floor_has_the_gap_of_its_radius_there(radius):
    # a straight rope 10 px above the floor's top, along it
    lengths = np.full(5, 40.0)
    gaps = contact.sample_gaps(lengths, np.zeros(5), np.array([0.0, 10.0]), 0.0, radius, FLOOR, np.array([0]))
    element, u = contact.contact_samples(lengths, radius)
    arc = np.arange(5)[element] * 40.0 + u
    start, tip = contact.radii(radius)
    assert gaps[:, 0] == pytest.approx(10.0 - (start + (tip - start) * arc / 200.0), abs=1e-9)
    # the first clamp radius of arc is left to the clamp
    assert arc.min() >= start


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 12), st.floats(0.5, 6.0), st.floats(0.5, 6.0), st.integers(0, 2**31 - 1))
@example(3, 4.5, 1.5, 0)
@example(1, 3.0, 1.0, 126)  # a 2.5 px rope: all of it within the clamp's radius
def test_samples_are_no_further_apart_than_the_spacing_of_the_radius_there(n, start, tip, seed):
    lengths = np.random.default_rng(seed).uniform(2.0, 80.0, n)
    element, u = contact.contact_samples(lengths, (start, tip))
    if lengths.sum() <= start:
        # the clamp holds a rope no longer than its radius: nothing of it is looked at
        assert len(element) == len(u) == 0
        return
    arc = (np.cumsum(lengths) - lengths)[element] + u
    assert np.all(np.diff(arc) > 0.0) and arc[-1] == pytest.approx(lengths.sum())
    # a gap between samples is at most the spacing at the thinner of its element's ends
    ends = np.concatenate(([0.0], np.cumsum(lengths))) / lengths.sum()
    least = np.minimum(start + (tip - start) * ends[:-1], start + (tip - start) * ends[1:])
    allowed = np.maximum(contact.SAMPLE_SPACING * least, contact.MIN_SPACING)[element[:-1]]
    assert np.all(np.diff(arc) <= allowed + 1e-9)


def test_a_stroke_is_refused_where_its_own_radius_there_passes_through():
    # straight down onto the floor (top y = 0) from 200 px above, ending 2.5 px above it
    lengths, curvatures = np.full(4, 49.375), np.zeros(4)
    clamp, down = np.array([100.0, 200.0]), -0.5 * np.pi
    # the thin tip (1.5 px) clears it; a tip as thick as the clamp (4.5 px) is 2 px in: refused
    assert not contact.passes_through(lengths, curvatures, clamp, down, (4.5, 1.5), FLOOR)
    assert contact.passes_through(lengths, curvatures, clamp, down, 4.5, FLOOR)
