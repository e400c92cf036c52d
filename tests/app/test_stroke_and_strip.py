"""The stroke draft (draw, preview at N, change N, confirm) and the tapered strip drawing."""

import math

import numpy as np
import pygame
import pytest
from hypothesis import given
from hypothesis import strategies as st

from game.app.render.strip import CHUNK_TURN, chunks, draw_strip, strip_outline
from game.app.stroke import ERROR_SAMPLES, StrokeDraft, fit_error
from game.solver.curve import ArcCurve


def hook(n=80):
    t = np.linspace(0.0, 1.0, n)
    return np.c_[300.0 * t, 200.0 - 150.0 * np.sin(math.pi * t) * (1 - 0.5 * t)]


def drawn(draft, points):
    draft.begin(points[0])
    for p in points[1:]:
        draft.extend(p)
    return draft.finish()


def test_preview_follows_n_at_once_and_stays_in_range():
    draft = StrokeDraft(2, 6, 4)
    preview = drawn(draft, hook())
    assert preview.curve.n_arcs == 4 and preview.problem is None
    assert preview.error < 5.0
    draft.change_arcs(+1)
    assert draft.preview.curve.n_arcs == 5
    draft.change_arcs(+10)
    assert draft.n_arcs == 6 and draft.preview.curve.n_arcs == 6
    draft.change_arcs(-10)
    assert draft.n_arcs == 2 and draft.preview.curve.n_arcs == 2
    assert 2 <= draft.preview.suggested <= 6


def test_fits_are_cached_per_n():
    calls = []

    def fitter(points, n):
        calls.append(n)
        return ArcCurve(points[0], 0.0, np.zeros(n), np.full(n, 10.0)), None, None

    draft = StrokeDraft(1, 9, 3, fitter)
    drawn(draft, hook())
    draft.change_arcs(1)
    _ = draft.preview
    draft.change_arcs(-1)
    _ = draft.preview
    assert calls == [3, 4]


def test_confirm_hands_over_the_stroke_with_the_chosen_n():
    draft = StrokeDraft(1, 12, 6)
    drawn(draft, hook())
    draft.change_arcs(2)
    stroke = draft.confirm()
    assert stroke.n_arcs == 8 and len(stroke.points) == len(hook())
    assert draft.state == "empty" and draft.confirm() is None


def test_a_click_without_a_drag_is_no_stroke():
    draft = StrokeDraft(1, 12, 6)
    draft.begin((10.0, 10.0))
    draft.extend((10.5, 10.2))
    assert draft.finish() is None and draft.state == "empty"


def test_a_refused_stroke_says_why_and_cannot_be_confirmed():
    def refuse(points, n):
        raise ValueError("start the rope on an anchor")

    draft = StrokeDraft(1, 12, 6, refuse)
    preview = drawn(draft, hook())
    assert preview.curve is None and preview.problem == "start the rope on an anchor"
    assert draft.confirm() is None


def test_non_finite_points_are_ignored_while_drawing():
    draft = StrokeDraft(1, 12, 6)
    draft.begin((0.0, 0.0))
    draft.extend((float("nan"), 1.0))
    draft.extend((5.0, float("inf")))
    assert draft.points == [(0.0, 0.0)]


def test_fit_error_is_the_largest_distance_to_the_curve():
    line = ArcCurve((0.0, 0.0), 0.0, [0.0], [100.0])
    assert fit_error(line, [[50.0, 3.0], [20.0, -1.0]]) == pytest.approx(3.0, abs=1e-9)


def test_strip_tapers_linearly():
    points = np.c_[np.linspace(0, 100, 11), np.zeros(11)]
    left, right = strip_outline(points, 10.0, 2.0)
    widths = np.hypot(*(left - right).T)
    np.testing.assert_allclose(widths, np.linspace(10.0, 2.0, 11))


def test_a_looping_strip_is_filled_where_it_crosses_itself(display):
    surface = pygame.Surface((200, 200))
    surface.fill((255, 255, 255))
    t = np.linspace(-1.0, 2 * math.pi + 1.0, 200)
    loop = np.c_[100 + 60 * np.sin(t) + 12 * t, 100 - 60 * np.cos(t)] - [40, 0]
    draw_strip(surface, (0, 0, 0), loop, 12.0, 12.0)
    # sample along the whole centre line: every point of the rope is inked (its core is a lighter ink)
    for x, y in loop[5:-5:7]:
        assert max(surface.get_at((int(round(x)), int(round(y))))[:3]) < 128


def test_non_finite_strip_draws_nothing(display):
    surface = pygame.Surface((50, 50))
    surface.fill((255, 255, 255))
    draw_strip(surface, (0, 0, 0), np.array([[1.0, 1.0], [np.nan, 3.0]]), 4.0, 2.0)
    assert pygame.surfarray.array3d(surface).min() == 255


def test_fit_error_on_an_arc_against_the_closed_form():
    radius = 100.0
    arc = ArcCurve((radius, 0.0), math.pi / 2, [1.0 / radius], [math.pi * radius])
    outside = [[0.0, 130.0], [-110.0, 0.0], [0.0, 95.0]]
    # the curve is sampled into chords: the bound is one chord's sagitta
    sagitta = (math.pi * radius / (ERROR_SAMPLES - 1)) ** 2 / (8.0 * radius)
    error = fit_error(arc, outside)
    assert 30.0 <= error <= 30.0 + sagitta


def test_batched_outlines_equal_one_at_a_time():
    rng = np.random.default_rng(3)
    ropes = np.cumsum(rng.normal(size=(5, 30, 2)), axis=1)
    left, right = strip_outline(ropes, 9.0, 3.0)
    for i in range(5):
        one_left, one_right = strip_outline(ropes[i], 9.0, 3.0)
        np.testing.assert_array_equal(left[i], one_left)
        np.testing.assert_array_equal(right[i], one_right)


def _direction_span(points: np.ndarray) -> float:
    step = np.diff(points[:, 0] + 1j * points[:, 1])
    direction = np.concatenate(([0.0], np.cumsum(np.angle(step[1:] * np.conj(step[:-1])))))
    return float(direction.max() - direction.min())


@pytest.mark.parametrize("turns", [0.0, 0.3, 1.0, 2.5])
def test_strip_chunks_cover_the_strip_and_none_spans_past_chunk_turn(turns):
    angle = np.linspace(0.0, 2.0 * np.pi * turns, 96)
    points = np.stack((40.0 * np.cos(angle) + 3.0 * angle, 40.0 * np.sin(angle)), axis=1)
    if turns == 0.0:
        points = np.stack((np.linspace(0.0, 100.0, 96), np.zeros(96)), axis=1)
    slices = chunks(points)
    assert slices[0][0] == 0 and slices[-1][1] == len(points)
    assert all(a[1] - 1 == b[0] for a, b in zip(slices, slices[1:]))
    for start, stop in slices:
        assert _direction_span(points[start:stop]) <= CHUNK_TURN + 1e-12 or stop - start == 2
    assert len(slices) >= int(2 * np.pi * turns / CHUNK_TURN)


@given(st.floats(0.0, 1.3), st.integers(1, 6), st.floats(-1.0, 1.0))
def test_a_wavy_strip_is_one_chunk_and_a_chunk_never_spans_past_chunk_turn(sway, waves, lean):
    # a rope that sways from side to side turns a lot in all, but never far from one direction
    t = np.linspace(0.0, 1.0, 120)
    direction = lean + sway * np.sin(2.0 * np.pi * waves * t)
    points = np.cumsum(np.stack((np.cos(direction), np.sin(direction)), axis=1), axis=0)
    slices = chunks(points)
    assert slices[0][0] == 0 and slices[-1][1] == len(points)
    for start, stop in slices:
        assert _direction_span(points[start:stop]) <= CHUNK_TURN + 1e-12 or stop - start == 2
    if 2.0 * sway <= CHUNK_TURN - 0.05:
        assert slices == [(0, len(points))]
