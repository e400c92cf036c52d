"""Camera mapping (y flip, framing, inverse) and the fixed-step clock's bookkeeping."""

import math

import numpy as np
import pytest
from hypothesis import example, given, strategies as st

from game.app.camera import Camera
from game.app.loop import FixedClock


def test_camera_flips_y_and_frames_the_level_centred():
    camera = Camera((0.0, 0.0, 1280.0, 720.0), (1280 + 48, 720 + 48), margin=24.0)
    assert camera.scale == pytest.approx(1.0)
    np.testing.assert_allclose(camera.to_screen([[0.0, 0.0], [1280.0, 720.0]]), [[24.0, 744.0], [1304.0, 24.0]])


def test_camera_letterboxes_a_wide_window():
    camera = Camera((0.0, 0.0, 100.0, 100.0), (400, 200), margin=0.0)
    assert camera.scale == pytest.approx(2.0)
    np.testing.assert_allclose(camera.to_screen([50.0, 50.0]), [200.0, 100.0])


@given(
    st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4)),
    st.tuples(st.floats(1.0, 5e3), st.floats(1.0, 5e3)),
    st.tuples(st.integers(1, 4000), st.integers(1, 4000)),
    st.floats(-1e4, 1e4),
    st.floats(-1e4, 1e4),
)
@example((0.0, 0.0), (1280.0, 720.0), (1, 1), 3.0, -7.0)
def test_to_world_inverts_to_screen(origin, extent, size, x, y):
    rect = (origin[0], origin[1], origin[0] + extent[0], origin[1] + extent[1])
    camera = Camera(rect, size)
    back = camera.to_world(camera.to_screen([x, y]))
    assert back == pytest.approx([x, y], abs=1e-6 * (1.0 + abs(x) + abs(y) + max(extent)))


@given(
    st.tuples(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4)),
    st.tuples(st.floats(1.0, 5e3), st.floats(1.0, 5e3)),
    st.tuples(st.integers(1, 4000), st.integers(1, 4000)),
    st.floats(-1e5, 1e5),
    st.floats(-1e5, 1e5),
)
@example((-3.7, 11.1), (1283.3, 717.9), (1280, 720), 0.1, -1e5)
def test_one_point_in_plain_floats_has_the_bits_of_to_screen(origin, extent, size, x, y):
    camera = Camera((origin[0], origin[1], origin[0] + extent[0], origin[1] + extent[1]), size)
    assert camera.screen_xy((x, y)) == tuple(camera.to_screen(np.array([x, y])).tolist())
    sx, sy = camera.screen_xy((x, y))
    assert camera.point((x, y)) == (int(round(sx)), int(round(sy)))


def test_resized_keeps_the_framing():
    camera = Camera((0.0, 0.0, 1000.0, 500.0), (1280, 720)).resized((640, 360))
    assert camera.screen_size == (640, 360)
    assert camera.world_rect == (0.0, 0.0, 1000.0, 500.0)


def test_empty_world_rect_is_refused():
    with pytest.raises(ValueError, match="non-empty"):
        Camera((0.0, 0.0, 0.0, 10.0), (100, 100))


def test_clock_releases_whole_ticks_and_keeps_the_fraction():
    clock = FixedClock(0.01)
    assert clock.advance(0.025) == 2
    assert clock.alpha == pytest.approx(0.5)
    assert clock.advance(0.004) == 0
    assert clock.alpha == pytest.approx(0.9)
    assert clock.advance(0.001) == 1
    assert 0.0 <= clock.alpha < 1e-6


def test_clock_drops_time_after_a_stall_instead_of_catching_up():
    clock = FixedClock(1.0 / 60.0, max_ticks=5)
    assert clock.advance(2.0) == 5
    assert clock.dropped == pytest.approx(2.0 - 5 / 60.0, abs=1.0 / 60.0)
    assert 0.0 <= clock.alpha < 1.0
    assert clock.advance(1.0 / 60.0) in (1, 2)


@given(st.lists(st.floats(0.0, 0.2), max_size=200))
def test_clock_conserves_time_when_nothing_is_dropped(frames):
    clock = FixedClock(1.0 / 60.0, max_ticks=10**6)
    ticks = sum(clock.advance(t) for t in frames)
    assert ticks * clock.dt + clock.alpha * clock.dt == pytest.approx(math.fsum(frames), abs=1e-9)
    assert 0.0 <= clock.alpha < 1.0 + 1e-9


def test_clock_refuses_a_non_positive_step():
    with pytest.raises(ValueError):
        FixedClock(0.0)
