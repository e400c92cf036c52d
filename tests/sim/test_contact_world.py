"""Ropes touching the level's blocks in the world (``World(contact=True)``): the broad phase and the engine together."""

import math

import numpy as np

from game.sim.input import Stroke
from game.sim.level import level_from_dict
from game.sim.contact_query import ROPE_RADII
from game.sim.world import World
from game.solver.dynamics import contact

from .helpers import level_dict


def _level(block_x: float) -> dict:
    return level_dict(
        name="contact",
        arcs={"min": 1, "max": 20, "default": 8},
        rope={"rho_s": 0.0005, "margin": 1.5, "bound": "exact", "damping": 0.02, "max_length": None},
        blocks=[
            {"shape": "box", "center": [1050.0, 150.0], "size": [300.0, 40.0], "angle": 0.0},
            {"shape": "box", "center": [block_x, 400.0], "size": [120.0, 40.0], "angle": 0.0},
        ],
        # the anchor bobs 40 px: the rope's lower end dips onto the block under it
        anchors=[{"position": [300.0, 620.0], "angle": -math.pi / 2,
                  "motion": {"amplitude": [0.0, 40.0], "period": 1.0, "phase": 0.0}}],
        character={"start": [1050.0, 191.0]},
        goal={"min": [50.0, 100.0], "max": [200.0, 200.0]},
        par_time=None,
    )


def _world(block_x: float, on: bool) -> World:
    world = World(level_from_dict(_level(block_x)), contact=on)
    x, y = world.anchor_point(0)
    t = np.linspace(0.0, 1.0, 60)
    event = world.add_stroke(Stroke(tuple((x + 15.0 * math.sin(3.0 * math.pi * s), y - 180.0 * s) for s in t), 8))
    assert event.kind == "rope_made", event.detail
    return world


def _depth(world: World, block) -> float:
    rope = next(iter(world.ropes.values()))
    lengths = rope.model.lengths[0]
    clamp = rope.clamp_now()
    element, u = contact.samples(lengths, 0.5)
    points = contact.positions(lengths, rope.state.curvatures[0], clamp.position[0], float(clamp.angle[0]), element, u)
    distance, _, _ = contact.distances(block, np.array([0]), points)
    return float(max(0.0, -(distance[:, 0] - contact.radius_along(lengths, ROPE_RADII, element, u)).min()))


def test_a_bobbing_rope_rests_on_the_block_under_it_with_contact_and_passes_through_without():
    block = contact.Obstacles.of([[(240, 380), (360, 380), (360, 420), (240, 420)]], [0.9])
    depths = {}
    for on in (True, False):
        world = _world(300.0, on)
        deepest = 0.0
        for _ in range(90):
            events = world.step()
            assert not any(e.kind == "rope_snapped" for e in events)
            deepest = max(deepest, _depth(world, block))
        depths[on] = deepest
    assert depths[False] > 10.0  # without contact the rope dips into the block
    assert depths[True] <= 1.0


def test_a_rope_far_from_every_block_steps_bit_for_bit_as_without_contact():
    hashes = []
    for on in (True, False):
        world = _world(700.0, on)
        for _ in range(30):
            world.step()
        hashes.append(world.state_hash())
    assert hashes[0] == hashes[1]


def test_with_contact_a_stroke_through_a_block_is_refused_and_one_resting_on_it_is_made():
    world = World(level_from_dict(_level(300.0)), contact=True)
    x, y = world.anchor_point(0)
    down = Stroke(tuple((x, y - 260.0 * s) for s in np.linspace(0.0, 1.0, 60)), 8)  # through the block (top 420)
    event = world.add_stroke(down)
    assert event.kind == "rope_refused" and event.detail == "the rope would pass through a block"
    # ending on its top (the capsule's thin tip touching it) is fine
    touching = Stroke(tuple((x, y - (200.0 - ROPE_RADII[1]) * s) for s in np.linspace(0.0, 1.0, 60)), 8)
    assert world.add_stroke(touching).kind == "rope_made"
    # without contact the old rule stands: the stroke through the block makes a rope
    assert World(level_from_dict(_level(300.0)), contact=False).add_stroke(down).kind == "rope_made"


def test_pymunk_shapes_become_the_convex_polygons_around_them():
    import pymunk

    from game.sim.contact_query import polygon

    body = pymunk.Body(1.0, 1.0)
    body.position = (100.0, 50.0)
    rounded = pymunk.Poly.create_box(body, (10.0, 4.0), radius=1.0)
    assert sorted(polygon(rounded)) == [(94.0, 47.0), (94.0, 53.0), (106.0, 47.0), (106.0, 53.0)]
    segment = pymunk.Segment(body, (0.0, 0.0), (10.0, 0.0), 2.0)
    assert sorted(polygon(segment)) == [(100.0, 48.0), (100.0, 52.0), (110.0, 48.0), (110.0, 52.0)]
    circle = np.array(polygon(pymunk.Circle(body, 5.0)))
    distance = np.hypot(*(circle - (100.0, 50.0)).T)
    edges = np.hypot(*(0.5 * (circle + np.roll(circle, -1, axis=0)) - (100.0, 50.0)).T)
    assert np.all(distance > 5.0) and np.allclose(edges, 5.0)  # around the circle, touching it mid-edge


def test_a_held_rope_swung_across_a_peg_wraps_on_it_and_the_pull_never_gains_energy():
    """Level 1's solution, with a 24 px peg where the rope's lower loop sweeps through during the swing.

    The anchor is on the space's static body, like the peg: a static clamp still touches the blocks.
    """
    import pathlib

    from game.sim.level import TICK, Block, load_level
    from game.sim.replay import load_replay
    from game.sim.rules import PULLED

    root = pathlib.Path(__file__).resolve().parents[2]
    base = load_level(root / "levels" / "01_first_swing.json")
    replay = load_replay(root / "tests" / "replays" / "01_first_swing.replay.json")
    level = base.with_changes(blocks=base.blocks + (Block(center=(770.0, 200.0), size=(24.0, 24.0), friction=0.5),))
    peg = contact.Obstacles.of([[(758, 188), (782, 188), (782, 212), (758, 212)]], [0.5])
    mass, g, h = level.character.mass, math.hypot(*level.gravity), TICK / 4
    # what pymunk's integrator adds in free flight, and rounding (tests/sim/test_held_rope_energy.py)
    allowed = 4 * 0.5 * mass * (g * h) ** 2 + 1e-6 * mass * g * (level.bounds[3] - level.bounds[1])
    results = {}
    for on in (True, False):
        world = World(level, seed=replay.seed, substeps=4, contact=on)
        input_at = replay.tick_inputs()
        deepest, rise, pulled = 0.0, -math.inf, 0
        before = world.energy()
        for tick in range(replay.ticks):
            events = world.step(input_at(tick))
            assert not any(e.kind == "rope_snapped" for e in events)
            after = world.energy()
            if world.phase == PULLED and world.links:
                pulled += 1
                rise = max(rise, after - before)
                deepest = max(deepest, _depth(world, peg))
            elif pulled:
                break
            before = after
        results[on] = (deepest, rise, pulled)
    assert results[False][0] > 10.0  # without contact the rope sweeps through the peg
    deepest, rise, pulled = results[True]
    assert pulled >= 60
    assert deepest <= 1.0
    assert rise <= allowed


def test_a_sleeping_rope_is_woken_by_a_body_falling_on_it_and_holds_it_up():
    import pymunk

    world = World(level_from_dict(level_dict(name="wake")), contact=True)  # a still anchor at (800, 500)
    x, y = world.anchor_point(0)
    # a rope curling out sideways from the anchor, its free tip far from the hand
    t = np.linspace(0.0, 1.0, 60)
    event = world.add_stroke(Stroke(tuple((x - 200.0 * s, y - 60.0 * math.sin(math.pi * s)) for s in t), 8))
    assert event.kind == "rope_made" and "held" not in event.detail, event.detail
    rope = next(iter(world.ropes.values()))
    for _ in range(60):
        world.step()
    assert rope.asleep
    box = pymunk.Body(0.05, pymunk.moment_for_box(0.05, (20.0, 20.0)))
    box.position = (x - 120.0, y + 20.0)
    world.space.add(box, pymunk.Poly.create_box(box, (20.0, 20.0)))
    lowest, woke = box.position.y, False
    for _ in range(90):
        world.step()
        woke = woke or not rope.asleep
        lowest = min(lowest, box.position.y)
    assert woke
    # the rope under it (y - 60 sin(0.6 pi) there) holds the box up instead of letting it fall through
    under = y - 60.0 * math.sin(math.pi * 0.6)
    assert lowest > under - 30.0
