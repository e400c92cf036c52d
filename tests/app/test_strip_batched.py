"""Strips and dashes drawn many at a time (game.app.render.strip) are the same pixels as one at a time:
the chunks, the core's wide runs and the dashes of every strip as each alone gives them."""

import math

import numpy as np
import pygame
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from game.app.render.strip import (
    CORE_MIN_WIDTH, _wide_points, chunks, draw_dashed, draw_dashes, fill_strip, fill_strips, strip_chunks,
    strip_outline, wide_runs,
)

ROPE = (52, 36, 40)


def _strips(count: int = 6, k: int = 96) -> np.ndarray:
    """(count, k, 2) screen strips: straight, wavy, one and two loops, one segment long at the start."""
    t = np.linspace(0.0, 1.0, k)
    strips = []
    for index in range(count):
        turns = index / 2.0
        angle = 2.0 * math.pi * turns * t
        x = 60.0 + 50.0 * index + 25.0 * np.sin(angle) + 8.0 * np.sin(9.0 * t)
        y = 40.0 + 200.0 * t - 25.0 * np.cos(angle)
        strips.append(np.stack((x, y), axis=1))
    return np.array(strips)


def _surface() -> pygame.Surface:
    surface = pygame.Surface((420, 300))
    surface.fill((230, 240, 250))
    return surface


def test_chunks_of_many_strips_are_each_strips_chunks():
    strips = _strips(8)
    assert strip_chunks(strips) == [chunks(strip) for strip in strips]
    assert any(len(chunks(strip)) > 1 for strip in strips), "a loop is cut"
    assert strip_chunks(strips[:, :2]) == [[(0, 2)]] * 8


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.booleans(), min_size=12, max_size=12), min_size=1, max_size=5))
def test_wide_runs_hold_the_wide_points_in_order(masks):
    wide = np.array(masks)
    # strips along x whose full width is 10 px where wide and 2 px elsewhere
    half = np.where(wide, 5.0, 1.0)
    x = np.broadcast_to(np.arange(12.0), wide.shape)
    left, right = np.stack((x, half), axis=-1), np.stack((x, -half), axis=-1)
    for mask, runs in zip(wide, wide_runs(left, right, CORE_MIN_WIDTH)):
        assert [i for a, b in runs for i in range(a, b)] == np.flatnonzero(mask).tolist()
        assert all(b > a for a, b in runs)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.booleans(), min_size=12, max_size=12), st.integers(0, 12), st.integers(0, 12))
def test_a_chunks_core_is_its_wide_points_in_order(mask, start, stop):
    half = np.where(mask, 5.0, 1.0)
    left, right = np.stack((np.arange(12.0), half), axis=-1), np.stack((np.arange(12.0), -half), axis=-1)
    centre = [[float(i), 0.0] for i in range(12)]
    expected = [point for point, shows in zip(centre[start:stop], mask[start:stop]) if shows]
    assert _wide_points(centre, wide_runs(left[None], right[None], CORE_MIN_WIDTH)[0], start, stop) == expected


def test_filling_many_strips_is_filling_each_in_turn(display):
    strips = _strips()
    strips[2, 40] = np.nan  # a non-finite strip is left out, and the others still line up
    left, right = strip_outline(strips, 9.0, 3.0)
    one_by_one, together = _surface(), _surface()
    for points, edge_left, edge_right in zip(strips, left, right):
        fill_strip(one_by_one, ROPE, points, edge_left, edge_right, 9.0)
    fill_strips(together, ROPE, strips, left, right, 9.0)
    assert np.array_equal(pygame.surfarray.array3d(one_by_one), pygame.surfarray.array3d(together))
    assert not np.array_equal(pygame.surfarray.array3d(together), pygame.surfarray.array3d(_surface()))


@pytest.mark.parametrize("k, dash", [(96, 3), (97, 3), (100, 3), (20, 2), (2, 3), (5, 1)])
def test_dashes_of_many_lines_are_each_lines_runs(display, k, dash):
    lines = _strips(4, k)
    expected, together, alone = _surface(), _surface(), _surface()
    for line in lines.tolist():
        # every other run of dash segments, each drawn as a polyline of its own
        for start in range(0, k - 1, 2 * dash):
            pygame.draw.lines(expected, (255, 255, 255), False, line[start : start + dash + 1], 2)
    draw_dashes(together, (255, 255, 255), lines, 2, dash)
    for line in lines:
        draw_dashed(alone, (255, 255, 255), line, 2, dash)
    assert np.array_equal(pygame.surfarray.array3d(expected), pygame.surfarray.array3d(together))
    assert np.array_equal(pygame.surfarray.array3d(expected), pygame.surfarray.array3d(alone))
