"""Ropes coupled with pymunk bodies through the clamp and the tip (solver notes 4.3)."""

import math

import numpy as np
import pymunk
import pytest

from game.solver import rest_rod
from game.solver.curve import ArcCurve
from game.solver.statics.rod import Rod
from game.sim.coupling import AnchorPoint
from game.sim.input import TickInput
from game.sim.level import SUBSTEPS, TICK
from game.sim.world import World

from .helpers import make_level

G = (0.0, -900.0)
ANCHOR = (640.0, 600.0)
RHO_S = 0.002
ACTION = TickInput(pressed=frozenset({"action"}))
# a cantilever leaving the anchor to the right and curling down: 4 arcs, 240 px
CURVE = ArcCurve(ANCHOR, 0.0, [-0.002, -0.003, -0.004, -0.004], [60.0, 60.0, 60.0, 60.0])


def _open_level(**changes):
    """No blocks, wide bounds: a body hangs from the anchor's rope."""
    base = dict(
        blocks=[],
        bounds=[-5000.0, -5000.0, 5000.0, 5000.0],
        anchors=[{"position": list(ANCHOR)}],
        goal={"min": [4000.0, 4000.0], "max": [4100.0, 4100.0]},
        rope={"rho_s": RHO_S, "damping": 0.05},
    )
    base.update(changes)
    return make_level(**base)


def _hanging(mass, rod, damping=0.05, hand=(0.0, 10.0)):
    level = _open_level(character={"start": [0.0, 0.0], "mass": mass, "hand": list(hand)},
                        rope={"rho_s": RHO_S, "damping": damping})
    world = World(level)
    tip = rod.curve.tip
    world.character.position = (tip[0] - hand[0], tip[1] - hand[1])
    world.step(ACTION)  # the feet let go: the rope carries the body
    clamp = AnchorPoint.at_world(world.anchor_bodies[0], rod.curve.origin, rod.curve.theta0)
    rope = world.add_rope(rod, clamp, key=0, hold=True)
    return world, rope


def _loaded_equilibrium(rod, load):
    """Curvatures where the rod with this tip load is at rest (Newton on the solver's gradient)."""
    loaded = Rod(rod.curve, rod.ei, rod.rho_s, rod.gravity, rod.natural_curvatures, tip_force=load)
    kappa = rod.curve.curvatures.copy()
    for _ in range(50):
        step = np.linalg.solve(loaded.hessian(kappa), loaded.gradient(kappa))
        kappa -= step
        if np.max(np.abs(step)) < 1e-14:
            break
    return ArcCurve(rod.curve.origin, rod.curve.theta0, kappa, rod.curve.lengths)


def _settle(world, ticks):
    errors = []
    for _ in range(ticks):
        world.step()
        errors.append(max(link.error() for link in world.links.values()))
    return errors


def test_a_rope_built_for_the_load_holds_the_body_exactly_where_it_was_drawn():
    mass = 0.5
    rod = rest_rod(CURVE, RHO_S, G, tip_force=(0.0, -900.0 * mass))
    world, rope = _hanging(mass, rod, damping=0.2)
    # the body swings on the rope, damped only by the rope's internal friction: 15 s to settle
    errors = _settle(world, 900)
    assert float(np.linalg.norm(rope.tip_position() - CURVE.tip)) < 0.01
    assert np.max(np.abs(rope.curvatures - CURVE.curvatures)) < 1e-5
    assert max(errors) < 0.25  # the position slop is 0.2 px


@pytest.mark.parametrize("mass", [0.05, 0.1])
def test_a_hanging_body_settles_where_the_loaded_statics_predicts_and_heavier_sags_more(mass):
    rod = rest_rod(CURVE, RHO_S, G)  # built without the load: the body makes it sag
    world, rope = _hanging(mass, rod, damping=0.5)
    errors = _settle(world, 300)
    predicted = _loaded_equilibrium(rod, (0.0, -900.0 * mass))
    assert float(np.linalg.norm(rope.tip_position() - predicted.tip)) < 0.5
    assert np.max(np.abs(rope.curvatures - predicted.curvatures)) < 1e-4
    assert float(np.linalg.norm(world.links[0].hand() - rope.tip_position())) < 0.25  # slop 0.2 px
    assert max(errors[60:]) < 1.0
    light = _loaded_equilibrium(rod, (0.0, -900.0 * 0.02))
    assert predicted.tip[1] < light.tip[1] - 1.0


def test_a_rope_released_from_a_pulled_state_flings_the_body_and_energy_never_rises():
    mass = 0.5
    rod = rest_rod(CURVE, RHO_S, G, tip_force=(0.0, -900.0 * mass))
    world, rope = _hanging(mass, rod, damping=0.0)
    # pulled: held down and left by an extra 250 force units, at rest there
    pulled = _loaded_equilibrium(rod, (-150.0, -900.0 * mass - 200.0))
    rope.reset(pulled.curvatures)
    tip = pulled.tip
    world.character.position = (tip[0], tip[1] - 10.0)
    world.character.velocity = (0.0, 0.0)
    start = world.energy()
    energies, speeds = [], []
    for tick in range(150):
        world.step(ACTION if tick == 20 else TickInput())
        energies.append(world.energy())
        speeds.append(abs(world.character.velocity))
    scale = abs(start) + 900.0 * mass * 240.0
    assert max(energies) <= start + 1e-9 * scale
    assert max(np.diff(energies)) <= 1e-9 * scale
    assert max(speeds[:20]) > 100.0  # flung
    assert world.phase == "flying" and not world.links


def test_anchor_on_a_moving_kinematic_body_follows_it_and_recovers_its_shape():
    rod = rest_rod(CURVE, RHO_S, G)
    world = World(_open_level())
    body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    body.position = ANCHOR
    world.space.add(body)
    rope = world.add_rope(rod, AnchorPoint.at_world(body, ANCHOR, 0.0), key=5)
    rest_offset = CURVE.tip - np.array(ANCHOR)
    deviation = []
    for tick in range(600):
        t = tick / 60.0
        body.velocity = (300.0 * math.sin(2.0 * math.pi * t), 0.0) if t < 1.0 else (0.0, 0.0)
        world.step()
        shape = rope.shape()
        assert np.allclose(shape.origin, (body.position.x, body.position.y), atol=1e-9)
        deviation.append(float(np.linalg.norm(rope.tip_position() - shape.origin - rest_offset)))
    assert max(deviation[:60]) > 5.0  # it swung behind the moving anchor
    assert deviation[-1] < 0.001 * CURVE.total_length
    assert np.max(np.abs(rope.curvatures - CURVE.curvatures)) < 1e-4


def test_a_dynamic_anchor_carries_the_rope_weight():
    rod = rest_rod(CURVE, RHO_S, G)
    world = World(_open_level())
    body = pymunk.Body(2.0, math.inf)
    body.position = ANCHOR
    pivot = pymunk.PivotJoint(world.space.static_body, body, ANCHOR)
    world.space.add(body, pivot)
    world.add_rope(rod, AnchorPoint.at_world(body, ANCHOR, 0.0), key=5)
    for _ in range(60):
        world.step()
    h = TICK / SUBSTEPS
    weight = (2.0 + RHO_S * CURVE.total_length) * 900.0
    assert pivot.impulse / h == pytest.approx(weight, rel=1e-3)
