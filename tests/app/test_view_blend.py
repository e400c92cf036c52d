"""Interpolated drawing: blending the views of two ticks."""

import numpy as np

from game.app.render.world_view import RopeView, View, blend


def view(x, rope_points, rod, attempt_tick=5):
    ropes = (RopeView(0, rod, rope_points, rope_points, True, 1.5),) if rope_points is not None else ()
    return View(np.array([x, 0.0]), 1, np.zeros((1, 2)), ropes, "standing", attempt_tick)


def test_blend_moves_linearly_between_ticks():
    rod = object()
    a = view(0.0, np.zeros((4, 2)), rod)
    b = view(10.0, np.ones((4, 2)), rod, attempt_tick=6)
    for alpha in (0.0, 0.25, 1.0):
        mixed = blend(a, b, alpha)
        assert mixed.character[0] == 10.0 * alpha
        np.testing.assert_allclose(mixed.ropes[0].points, alpha)


def test_a_new_rope_or_a_retry_is_not_blended():
    a = view(0.0, np.zeros((4, 2)), object())
    b = view(10.0, np.ones((4, 2)), object(), attempt_tick=6)
    np.testing.assert_allclose(blend(a, b, 0.5).ropes[0].points, 1.0)
    retried = view(50.0, None, None, attempt_tick=0)
    assert blend(a, retried, 0.5).character[0] == 50.0
