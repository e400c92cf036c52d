"""Keyframed motions and the batched arc sampler."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.sim.sandbox.keyframes import Motion, MotionError, figure_eight, head_turn
from game.sim.sandbox.sampling import sample_arcs
from game.solver.curve import ArcCurve


def test_motion_passes_through_its_keys_and_loops():
    motion = figure_eight(160.0, 70.0, 6.0, tilt=0.4)
    for row in motion.keys:
        assert np.allclose(motion.offset(row[0]), row[1:], atol=1e-12)
    for t in (0.3, 2.2, 5.9):
        assert np.allclose(motion.offset(t), motion.offset(t + 6.0), atol=1e-9)
        assert np.allclose(motion.offset(t), motion.offset(t - 12.0), atol=1e-9)


def test_motion_velocity_is_continuous_at_the_keys():
    motion = figure_eight(160.0, 70.0, 6.0, tilt=0.4)
    eps = 1e-6
    for t in motion.keys[1:-1, 0]:
        left = (motion.offset(t) - motion.offset(t - eps)) / eps
        right = (motion.offset(t + eps) - motion.offset(t)) / eps
        assert np.allclose(left, right, rtol=1e-3, atol=1e-3)


def test_one_shot_starts_and_ends_at_rest_and_holds():
    clip = head_turn(20.0, 3.0, 0.08)
    eps = 1e-6
    assert np.allclose((clip.offset(eps) - clip.offset(0.0)) / eps, 0.0, atol=1e-3)
    assert np.allclose((clip.offset(3.0) - clip.offset(3.0 - eps)) / eps, 0.0, atol=1e-3)
    assert np.array_equal(clip.offset(10.0), clip.keys[-1, 1:])
    assert np.abs(clip.offset(0.6)).max() > 10.0


@pytest.mark.parametrize("keys, loop, message", [
    ([[0, 0, 0, 0]], True, "at least two"),
    ([[0, 0, 0, 0], [1, 5, 0, 0]], True, "end where it starts"),
    ([[0.5, 0, 0, 0], [1, 0, 0, 0]], False, "start at 0"),
    ([[0, 0, 0, 0], [0, 1, 0, 0]], False, "increase"),
])
def test_bad_keyframes_are_named(keys, loop, message):
    with pytest.raises(MotionError, match=message):
        Motion(np.array(keys, dtype=float), loop)


@settings(max_examples=40, deadline=None)
@given(
    kappa=st.lists(st.floats(-0.5, 0.5), min_size=1, max_size=12),
    theta0=st.floats(-4.0, 4.0),
    per_arc=st.integers(1, 6),
)
@example(kappa=[0.0, 0.0], theta0=0.0, per_arc=1)
@example(kappa=[0.5] * 12, theta0=1.0, per_arc=3)
def test_sampler_matches_the_curve(kappa, theta0, per_arc):
    n = len(kappa)
    lengths = np.linspace(5.0, 20.0, n)
    curve = ArcCurve((3.0, -4.0), theta0, kappa, lengths)
    points = sample_arcs(curve.origin[None], np.array([theta0]), curve.curvatures[None], lengths[None], per_arc)[0]
    s = np.concatenate([curve.gate_arclengths[i] + lengths[i] * np.arange(per_arc) / per_arc for i in range(n)]
                       + [[curve.total_length]])
    assert points.shape == (n * per_arc + 1, 2)
    assert np.abs(points - curve.points_at(s)).max() < 1e-9 * max(1.0, curve.total_length)
    assert math.isclose(np.linalg.norm(points[-1] - curve.tip), 0.0, abs_tol=1e-9)
