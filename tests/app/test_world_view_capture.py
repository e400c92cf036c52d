"""Capturing the ropes (game.app.render.world_view): every rope's centre line from one batched
evaluation of the ropes' arrays is its own shape's sample, for ropes of different N and a loop; a
rope gone non-finite is captured and drawn without an error."""

import math

import numpy as np
import pygame

from game.app.application import load_entries
from game.app.camera import Camera
from game.app.render.world_view import ROPE_SAMPLES, capture, centre_lines, draw_view
from game.sim.coupling import AnchorPoint
from game.sim.world import World
from game.solver import rest_rod
from game.solver.curve import ArcCurve

LEVEL = next(e.level for e in load_entries() if e.level is not None)
#: px: a few ulps of the world's coordinates
TOLERANCE = 1e-12


def _world_with_ropes():
    """Level 1's world with three ropes on its first anchor: 1, 4 and 8 arcs, the last a loop; swinging."""
    world = World(LEVEL)
    x, y = world.anchor_point(0)
    curves = [
        ArcCurve((x, y), -1.2, [0.0], [120.0]),
        ArcCurve((x, y), -0.3, [-0.004, 0.006, -0.008, 0.004], [50.0, 50.0, 50.0, 50.0]),
        ArcCurve((x, y), -math.pi / 2, [0.0] + [2.0 * math.pi / 240.0] * 6 + [0.0], [30.0] + [40.0] * 6 + [30.0]),
    ]
    for key, curve in enumerate(curves):
        rod = rest_rod(curve, LEVEL.rope.rho_s, LEVEL.gravity, margin=LEVEL.rope.margin, bound=LEVEL.rope.bound)
        world.add_rope(rod, AnchorPoint.at_world(world.anchor_bodies[0], curve.origin, curve.theta0), key=key)
    for rope in world.ropes.values():
        rope.reset(rope.curvatures * 1.3)  # out of its rest shape: it swings
    for _ in range(5):
        world.step()
    return world


def test_every_rope_is_captured_as_its_own_shape_sampled():
    world = _world_with_ropes()
    ropes = list(world.ropes.values())
    assert sorted(rope.rod.n_arcs for rope in ropes) == [1, 4, 8]
    lines = centre_lines(ropes)
    assert lines.shape == (3, ROPE_SAMPLES, 2)
    for line, rope in zip(lines, ropes):
        assert np.abs(line - rope.shape().sample(ROPE_SAMPLES)).max() <= TOLERANCE
    for rope_view, rope in zip(capture(world).ropes, ropes):
        assert np.abs(rope_view.points - rope.shape().sample(ROPE_SAMPLES)).max() <= TOLERANCE
    assert centre_lines([]).shape == (0, ROPE_SAMPLES, 2)


def test_a_non_finite_rope_is_captured_and_drawn_without_an_error(assets):
    world = _world_with_ropes()
    broken = world.ropes[1]
    broken.reset(np.full(broken.rod.n_arcs, np.nan))
    view = capture(world)
    assert not np.any(np.isfinite(view.ropes[1].points))
    for key in (0, 2):
        assert np.abs(view.ropes[key].points - world.ropes[key].shape().sample(ROPE_SAMPLES)).max() <= TOLERANCE
    surface = pygame.Surface((1280, 720))
    draw_view(surface, assets, Camera(LEVEL.bounds, (1280, 720)), LEVEL, view)
