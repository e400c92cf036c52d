"""The batched contact screen: a true lower bound on the ropes' distances, and margins equal to the per-rope ones."""

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.dynamics import Clamp, RopeModel, contact

BOXES = [
    [(-40.0, -300.0), (40.0, -300.0), (40.0, -220.0), (-40.0, -220.0)],
    [(100.0, -50.0), (180.0, -80.0), (160.0, 20.0)],
    [(-400.0, -500.0), (400.0, -500.0), (400.0, -460.0), (-400.0, -460.0)],
]


def _ropes(rng, count, n):
    lengths = rng.uniform(5.0, 60.0, (count, n))
    curvatures = rng.normal(0.0, 0.04, (count, n))
    curvatures[rng.random((count, n)) < 0.3] = 0.0
    position = rng.normal(0.0, 80.0, (count, 2))
    angle = rng.uniform(-np.pi, np.pi, count)
    return lengths, curvatures, position, angle


def _moving(rng, lengths, curvatures, position, angle):
    """(model, rates (B, N), clamp) of B ropes moving at random, their clamps too."""
    count = len(lengths)
    model = RopeModel(lengths, np.full(count, 1e3), np.full(count, 0.01), np.tile([0.0, -900.0], (count, 1)),
                      curvatures, np.zeros((count, 2)), np.full(count, 0.02), np.zeros(count))
    rates = rng.normal(0.0, 1e-3, lengths.shape)
    clamp = Clamp(position, angle, rng.normal(0.0, 50.0, (count, 2)), rng.normal(0.0, 1.0, count),
                  np.zeros((count, 2)), np.zeros(count))
    return model, rates, clamp


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 6), st.integers(1, 9), st.integers(0, 2**31 - 1))
@example(3, 9, 0)
@example(1, 1, 5)
def test_the_bound_is_below_every_point_of_each_rope(count, n, seed):
    rng = np.random.default_rng(seed)
    lengths, curvatures, position, angle = _ropes(rng, count, n)
    obstacles = contact.Obstacles.of(BOXES, [0.5] * len(BOXES))
    near = rng.random((count, len(BOXES))) < 0.7
    bound = contact.closest_bound(lengths, curvatures, position, angle, obstacles, near)
    for r in range(count):
        which = np.flatnonzero(near[r])
        if not len(which):
            assert bound[r] == np.inf
            continue
        element, u = contact.samples(lengths[r], 0.25)
        points = contact.positions(lengths[r], curvatures[r], position[r], angle[r], element, u)
        distance, _, _ = contact.distances(obstacles, which, points)
        least = float(distance.min())
        assert bound[r] <= least + 1e-9
        # and not uselessly low: within half the longest element of the truth
        assert bound[r] >= least - 0.5 * lengths[r].max() - 1e-9


@settings(max_examples=20, deadline=None)
@given(st.integers(1, 5), st.integers(1, 8), st.integers(0, 2**31 - 1))
@example(4, 8, 1)
def test_batched_margins_equal_the_per_rope_margins(count, n, seed):
    rng = np.random.default_rng(seed)
    lengths, curvatures, position, angle = _ropes(rng, count, n)
    model, rates, clamp = _moving(rng, lengths, curvatures, position, angle)
    obstacles = contact.Obstacles.of(BOXES, [0.5] * len(BOXES), velocity=rng.normal(0.0, 30.0, (len(BOXES), 2)),
                                     angular_velocity=rng.normal(0.0, 0.5, len(BOXES)))
    near = rng.random((count, len(BOXES))) < 0.6
    h = 1.0 / 60.0
    batched = contact.speculative_margins(model.lengths, model.gravity, rates, clamp, obstacles, near, h)
    for r in range(count):
        one = contact.speculative_margin(model.take(np.array([r])), rates[r],
                                         clamp.take(np.array([r])), obstacles, np.flatnonzero(near[r]), h)
        assert abs(batched[r] - one) <= 1e-9 * one


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 5), st.integers(1, 8), st.floats(0.5, 6.0), st.integers(0, 2**31 - 1))
@example(4, 8, 3.0, 1)
@example(1, 1, 0.5, 7)
def test_a_rope_the_screen_lets_pass_has_no_contact(count, n, radius, seed):
    rng = np.random.default_rng(seed)
    lengths, curvatures, position, angle = _ropes(rng, count, n)
    model, rates, clamp = _moving(rng, lengths, curvatures, position, angle)
    obstacles = contact.Obstacles.of(BOXES, [0.5] * len(BOXES))
    near = rng.random((count, len(BOXES))) < 0.7
    h = 1.0 / 240.0
    may = contact.may_touch(lengths, curvatures, rates, model.gravity, clamp, radius, obstacles, near, h)
    margins = contact.speculative_margins(lengths, model.gravity, rates, clamp, obstacles, near, h)
    one_piece = contact.closest_bound(lengths, curvatures, position, angle, obstacles, near) - radius
    for r in range(count):
        which = np.flatnonzero(near[r])
        found = contact.find_contacts(lengths[r], curvatures[r], position[r], float(angle[r]), radius, obstacles,
                                      which, float(margins[r]))
        if len(found.gap):
            assert may[r]
        # the pieces only ever screen out more than whole elements would
        if one_piece[r] >= margins[r] + contact.SCREEN_SLACK:
            assert not may[r]


def _clearance(lengths, curvatures, position, angle, obstacles, which, radius):
    pieces = np.repeat(lengths[None] / contact.SCREEN_PIECES, contact.SCREEN_PIECES, axis=1)
    near = np.zeros((1, len(obstacles)), dtype=bool)
    near[0, which] = True
    bound = contact.closest_bound(pieces, np.repeat(curvatures[None], contact.SCREEN_PIECES, axis=1),
                                  position[None], np.array([angle]), obstacles, near)
    return contact.Clearance(curvatures, position, float(angle), tuple(which.tolist()), obstacles,
                             float(bound[0]) - radius)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 9), st.floats(0.5, 6.0), st.floats(0.0, 3.0), st.integers(0, 2**31 - 1))
@example(8, 4.5, 1.0, 3)
@example(1, 0.5, 0.0, 11)
def test_a_rope_its_clearance_covers_has_no_contact(n, radius, spread, seed):
    """Moved from the screened shape (curvatures, clamp), a covered rope is still out of every sample's reach."""
    rng = np.random.default_rng(seed)
    lengths, curvatures, position, angle = (a[0] for a in _ropes(rng, 1, n))
    obstacles = contact.Obstacles.of(BOXES, [0.5] * len(BOXES))
    which = np.flatnonzero(rng.random(len(BOXES)) < 0.7)
    if not len(which):
        which = np.array([0])
    screened = _clearance(lengths, curvatures, position, angle, obstacles, which, radius)
    scale = 10.0 ** -spread  # from far moves (that are never covered) to slight ones
    moved_curvatures = curvatures + rng.normal(0.0, 0.01 * scale, n)
    moved_position = position + rng.normal(0.0, 10.0 * scale, 2)
    moved_angle = angle + rng.normal(0.0, 0.1 * scale)
    margin = float(rng.uniform(0.5, 20.0))
    if screened.covers(lengths, moved_curvatures, moved_position, moved_angle, obstacles, which, margin):
        element, u = contact.samples(lengths, 0.25)
        points = contact.positions(lengths, moved_curvatures, moved_position, moved_angle, element, u)
        distance, _, _ = contact.distances(obstacles, which, points)
        assert float(distance.min()) - radius >= margin
        found = contact.find_contacts(lengths, moved_curvatures, moved_position, moved_angle, radius, obstacles,
                                      which, margin)
        assert not len(found.gap)


def test_a_clearance_covers_only_the_same_still_obstacles_and_a_rope_that_stayed_near_its_shape():
    lengths, curvatures = np.full(4, 30.0), np.full(4, 0.01)
    position, angle = np.array([0.0, 100.0]), -np.pi / 2  # hanging above the first box, 320 px over it
    obstacles = contact.Obstacles.of(BOXES, [0.5] * len(BOXES))
    which = np.array([0])
    screened = _clearance(lengths, curvatures, position, angle, obstacles, which, 4.5)
    assert screened.room > 150.0
    assert screened.covers(lengths, curvatures, position, angle, obstacles, which, 5.0)
    # the room is spent: by the margin, by the clamp's move, by a turn of the rope
    assert not screened.covers(lengths, curvatures, position, angle, obstacles, which, screened.room)
    assert not screened.covers(lengths, curvatures, position + (0.0, -screened.room), angle, obstacles, which, 5.0)
    bent = curvatures + np.array([0.0, 0.0, 0.0, 0.05])  # the last element turns 1.5 rad: 30 px x 1.5 of travel
    assert screened.covers(lengths, bent, position, angle, obstacles, which, 5.0)
    assert not screened.covers(lengths, bent, position, angle, obstacles, which, screened.room - 40.0)
    # other obstacles, a moving one, or the same one moved: screened again
    assert not screened.covers(lengths, curvatures, position, angle, obstacles, np.array([0, 1]), 5.0)
    moving = contact.Obstacles.of(BOXES, [0.5] * len(BOXES), velocity=[(0.0, 1.0), (0.0, 0.0), (0.0, 0.0)])
    assert not screened.covers(lengths, curvatures, position, angle, moving, which, 5.0)
    shifted = contact.Obstacles.of([[(x, y + 100.0) for x, y in BOXES[0]]] + BOXES[1:], [0.5] * len(BOXES))
    assert not screened.covers(lengths, curvatures, position, angle, shifted, which, 5.0)
    same = contact.Obstacles.of(BOXES, [0.5] * len(BOXES))  # equal polygons, another object
    assert screened.covers(lengths, curvatures, position, angle, same, which, 5.0)
