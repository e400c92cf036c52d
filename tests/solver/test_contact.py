"""Rope contact: point Jacobians, distances, and ropes folding on, draped over and swung onto blocks."""

import os
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, energy, tip_motion
from game.solver.dynamics import contact, engine
from game.solver.dynamics.model import RopeState
from game.solver.errors import SolverInputError
from game.solver.statics import rest_rod

H = 1.0 / 240.0
RADIUS = 3.0
LONG = os.environ.get("CI") == "true" or os.environ.get("SPRINGLINE_LONG_TESTS") == "1"


def _rope(n, origin, theta0, curvature, length=300.0, margin=1.5, gravity=(0.0, -981.0)):
    curve = ArcCurve(origin, theta0, np.full(n, curvature), np.full(n, length / n))
    rod = rest_rod(curve, 0.01, list(gravity), margin=margin)
    return rod, RopeModel.from_rods([rod], damping=0.02)


def _clamp(position, angle, velocity=(0.0, 0.0)):
    return Clamp([position], [angle], [velocity], [0.0], [[0.0, 0.0]], [0.0])


def _lowering_step(ropes, state, position, angle, contacts, k):
    """Step ``k`` of a clamp lowered at 100 px/s for 600 steps, then still: (the engine's step, the clamp's new
    position, its end clamp)."""
    velocity = np.array([0.0, -100.0]) if k < 600 else np.zeros(2)
    start = _clamp(position, angle, velocity)
    position = position + H * velocity
    end = _clamp(position, angle, velocity)
    return engine.step(ropes, state, engine.Drive(start, end, contacts=contacts), H), position, end


def _depth(model, q, clamp, obstacles, spacing=0.5):
    """The deepest any point of the capsule is inside any obstacle (px), sampled every ``spacing`` px."""
    lengths = model.lengths[0]
    element, u = contact.samples(lengths, spacing)
    points = contact.positions(lengths, q, clamp.position[0], float(clamp.angle[0]), element, u)
    distance, _, _ = contact.distances(obstacles, np.arange(len(obstacles)), points)
    return float(max(0.0, -(distance - RADIUS).min()))


# ---------------------------------------------------------------- kinematics
@settings(max_examples=25, deadline=None)
@given(st.integers(1, 9), st.integers(0, 2**31 - 1))
@example(6, 0)
@example(1, 7)
def test_point_jacobians_match_finite_differences_and_the_tip(n, seed):
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(5.0, 60.0, n)
    q = rng.normal(0.0, 0.05, n)
    q[rng.random(n) < 0.3] = 0.0  # straight elements: the series branch
    position, angle = rng.normal(0.0, 50.0, 2), float(rng.uniform(-3.0, 3.0))
    element = rng.integers(0, n, 12)
    u = rng.uniform(0.0, 1.0, 12) * lengths[element]
    u[0] = 0.0
    points, jacobian = contact.point_jacobians(lengths, q, position, angle, element, u)
    step = 1e-6
    for j in range(n):
        up, down = q.copy(), q.copy()
        up[j] += step
        down[j] -= step
        slope = (contact.positions(lengths, up, position, angle, element, u)
                 - contact.positions(lengths, down, position, angle, element, u)) / (2.0 * step)
        scale = 1.0 + np.abs(jacobian[:, :, j]).max()
        assert np.abs(slope - jacobian[:, :, j]).max() <= 1e-6 * scale
    tip, tip_jacobian = contact.point_jacobians(lengths, q, position, angle, np.array([n - 1]), lengths[-1:])
    model = RopeModel(lengths[None], [1.0], [1.0], [[0.0, -1.0]], q[None], [[0.0, 0.0]], [0.0], [0.0])
    motion = tip_motion(model, RopeState(q[None], np.zeros((1, n))), Clamp.fixed([position], [angle]))
    assert np.allclose(tip_jacobian[0], motion.jacobian[0], rtol=0.0, atol=1e-9 * np.abs(motion.jacobian).max())
    assert np.allclose(tip, engine.tip_positions(lengths[None], q[None], position[None], np.array([angle])), atol=1e-9)


def test_the_arc_integrals_agree_across_the_series_threshold():
    phi = 2.0 * np.array([contact.SERIES_BELOW * (1 - 1e-9), contact.SERIES_BELOW * (1 + 1e-9), -0.3, 2.0, 1e-5])
    e1, e2 = contact._arc_integrals(phi)
    x = np.linspace(0.0, 1.0, 200001)  # the trapezoid rule to about 1e-11
    for k, p in enumerate(phi):
        assert abs(e1[k] - np.trapezoid(np.exp(1j * p * x), x)) < 1e-10
        assert abs(e2[k] - np.trapezoid(x * np.exp(1j * p * x), x)) < 1e-10


def test_distances_to_a_box_inside_outside_and_at_a_corner():
    box = contact.Obstacles.of([[(0, 0), (10, 0), (10, 4), (0, 4)]], [0.5])
    d, normal, surface = contact.distances(box, np.array([0]), np.array([[5.0, 3.0], [5.0, 7.0], [13.0, 8.0], [-2.0, 2.0]]))
    assert np.allclose(d[:, 0], [-1.0, 3.0, 5.0, 2.0])
    assert np.allclose(normal[:, 0], [[0, 1], [0, 1], [0.6, 0.8], [-1, 0]])
    assert np.allclose(surface[:, 0], [[5, 4], [5, 4], [10, 4], [0, 2]])


@given(st.integers(0, 2**31 - 1))
@example(seed=0)
@settings(max_examples=40, deadline=None)
def test_the_paired_and_the_distance_only_forms_give_the_same_bits_as_all_distances(seed):
    rng = np.random.default_rng(seed)
    square = [(0, 0), (10, 0), (10, 10), (0, 10)]
    polygons = [np.array(square) * rng.uniform(0.5, 3.0) + rng.uniform(-20, 20, 2),
                [(0, 0), (12, 2), (6, 9)], [(1, 1), (8, 0), (11, 5), (6, 10), (0, 7)]]
    obstacles = contact.Obstacles.of(polygons, [0.5, 0.2, 0.9])
    points = rng.uniform(-30.0, 40.0, (7, 2))
    points[0] = obstacles.vertices[1, 0]  # on a corner: the distance is zero and the normal the face's
    which = rng.integers(0, 3, 7)
    distance, normal, surface = contact.distances(obstacles, which, points)
    pick = np.arange(7)
    paired = contact.paired_distances(obstacles, which, points)
    assert np.array_equal(paired[0], distance[pick, pick])
    assert np.array_equal(paired[1], normal[pick, pick])
    assert np.array_equal(paired[2], surface[pick, pick])
    assert np.array_equal(contact.signed_distances(obstacles, which, points), distance)
    assert np.all(np.isfinite(paired[1])) and np.allclose(np.hypot(*paired[1].T), 1.0)

def test_bad_obstacles_are_refused_with_one_line():
    with pytest.raises(SolverInputError, match="3 vertices"):
        contact.Obstacles.of([[(0, 0), (1, 0)]], [0.5])
    with pytest.raises(SolverInputError, match="friction"):
        contact.Obstacles.of([[(0, 0), (1, 0), (0, 1)]], [-1.0])
    box = contact.Obstacles.of([[(0, 0), (1, 0), (0, 1)]], [0.5])
    with pytest.raises(SolverInputError, match="radii"):
        contact.Contacts.of(box, [0.0])


# ------------------------------------------------------------------ stepping
def test_a_rope_far_from_every_obstacle_steps_bit_for_bit_as_without_contact():
    rod, model = _rope(8, (0.0, 0.0), 1.2, -0.004)
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    clamp = Clamp.of_rods([rod])
    state = engine.EngineState.at_rest(ropes).with_rope(0, rod.curve.curvatures + 0.001, np.full(8, 0.01))
    far = contact.Obstacles.of([[(900, 900), (950, 900), (950, 950)]], [0.9])
    runs = []
    for contacts in (None, contact.Contacts.of(far, [RADIUS]), contact.Contacts.of(far, [RADIUS], near=[[]])):
        s = state
        for _ in range(30):
            s = engine.step(ropes, s, engine.Drive(clamp, clamp, contacts=contacts), H).state
        runs.append(np.concatenate((s.curvatures[0], s.rates[0])))
    assert np.array_equal(runs[0], runs[1]) and np.array_equal(runs[0], runs[2])


def test_a_rope_lowered_onto_a_block_folds_on_it_without_entering_snapping_or_gaining_energy_when_still():
    rod, model = _rope(10, (0.0, 400.0), -np.pi / 2 + 0.3, 0.002)
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    block = contact.Obstacles.of([[(-150, 0), (150, 0), (150, 100), (-150, 100)]], [0.9])
    contacts = contact.Contacts.of(block, [RADIUS])
    state = engine.EngineState.at_rest(ropes)
    position, angle = np.array([0.0, 400.0]), rod.curve.theta0
    deepest, touched, after_stop = 0.0, 0, []
    for k in range(600 + 240):
        done, position, end = _lowering_step(ropes, state, position, angle, contacts, k)
        state = done.state
        assert not done.snapped.any()
        touched = max(touched, len(done.contacts.rope))
        deepest = max(deepest, _depth(model, state.curvatures[0], end, block))
        if k >= 600:
            after_stop.append(float(energy(model, state.rope(0), end)[0]))
    assert touched >= 3  # it lies on the block along several elements
    assert deepest <= 1.0
    assert np.all(np.diff(after_stop) <= 1e-9 * abs(after_stop[0]))
    # it rests on the block: the clamp is 150 px up and 300 px of rope hang from it
    tip = engine.tip_positions(model.lengths, state.curvatures[0][None], position[None], np.array([angle]))[0]
    assert 100.0 + RADIUS - 1.0 <= tip[1] <= 100.0 + RADIUS + 60.0


def test_a_rope_near_a_block_whose_step_fails_is_stepped_in_halves_as_a_free_rope_is():
    rod, model = _rope(8, (0.0, 400.0), -np.pi / 2, 0.002)
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    # turning at up to 840 rad/s: one step of H fails (faster than the engine's limit), its halves do not
    bend = [-0.027398755724431, 0.028642348817686, -0.021121794759443, 0.057469161644200,
            0.042344186979757, -0.006435222260790, -0.019947760004614, -0.042445685384429]
    rates = [-8.870580172648705, -18.668940527380528, 15.263149333361545, 20.15873332497213,
             -15.918865805514843, -14.97530659085235, -22.412108674112996, -12.214792724520247]
    state = engine.EngineState((rod.curve.curvatures + np.array(bend),), (np.array(rates),), (0,), (False,))
    clamp = _clamp([0.0, 400.0], rod.curve.theta0)
    # 300 px below the rope's rest: within the speculative margin of a rope this fast, so it takes the contact step
    block = contact.Obstacles.of([[(-150, -300), (150, -300), (150, -200), (-150, -200)]], [0.9])
    drive = engine.Drive(clamp, clamp, contacts=contact.Contacts.of(block, [RADIUS]))
    assert contact.touching(ropes, state, clamp, drive.contacts, H, np.array([True]))
    whole = replace(engine.DEFAULT_SETTINGS, max_splits=0)
    assert engine.step(ropes, state, engine.Drive(clamp, clamp), H, settings=whole).snapped[0]
    assert engine.step(ropes, state, drive, H, settings=whole).snapped[0]
    assert not engine.step(ropes, state, engine.Drive(clamp, clamp), H).snapped[0]
    done = engine.step(ropes, state, drive, H)
    assert not done.snapped[0]
    assert np.all(np.isfinite(done.state.curvatures[0]))


def test_coulomb_friction_sticks_inside_the_cone_and_slides_on_its_bound():
    # one contact, unit Delassus: a tangential slip velocity of 1 pressed in by a normal velocity of 2
    delassus, bias = np.eye(2), np.array([-2.0, 1.0])
    stick = contact.solve_contacts(delassus, bias, np.array([0.9]))
    assert np.allclose(stick, [2.0, -1.0])  # |lambda_t| = 1 <= 0.9 * 2: no slip left
    slide = contact.solve_contacts(delassus, bias, np.array([0.3]))
    assert np.allclose(slide, [2.0, -0.6])  # on the bound, opposing the slip
    assert np.allclose(contact.solve_contacts(delassus, bias, np.array([0.0])), [2.0, 0.0])
    # a separating contact takes nothing
    assert np.allclose(contact.solve_contacts(delassus, np.array([1.0, 5.0]), np.array([0.9])), 0.0)


def _swing(speed, steps=120):
    """A straight 200 px rope on a still clamp swung down at ``speed`` (px/s at the tip) onto a plate's edge."""
    rod, model = _rope(8, (0.0, 0.0), 0.0, 0.0, length=200.0)
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    plate = contact.Obstacles.of([[(60, -60), (150, -60), (150, -50), (60, -50)]], [0.5])
    contacts = contact.Contacts.of(plate, [RADIUS])
    clamp = _clamp((0.0, 0.0), 0.0)
    rates = np.zeros(8)
    rates[0] = -speed / 200.0 / model.lengths[0, 0]
    state = engine.EngineState.at_rest(ropes).with_rope(0, rod.curve.curvatures, rates)
    deepest, touched = 0.0, 0
    for _ in range(steps):
        done = engine.step(ropes, state, engine.Drive(clamp, clamp, contacts=contacts), H)
        state = done.state
        assert not done.snapped.any()
        touched = max(touched, len(done.contacts.rope))
        deepest = max(deepest, _depth(model, state.curvatures[0], clamp, plate))
    return deepest, touched


@pytest.mark.parametrize("speed", [600.0, 3000.0] + ([1200.0, 1800.0, 2400.0] if LONG else []))
def test_a_rope_swung_onto_an_edge_does_not_tunnel_at_game_speeds(speed):
    deepest, touched = _swing(speed)
    assert touched >= 1 and deepest <= 1.0


def test_the_joints_are_the_element_ends():
    rod, model = _rope(7, (3.0, 4.0), 0.7, 0.01)
    lengths, q = model.lengths[0], rod.curve.curvatures
    ends = contact.joints(lengths, q, np.array([3.0, 4.0]), 0.7)
    element = np.r_[np.arange(7), 6]
    u = np.r_[np.zeros(7), lengths[-1]]
    assert np.allclose(ends, contact.positions(lengths, q, np.array([3.0, 4.0]), 0.7, element, u), atol=1e-9)


def test_a_game_rope_lowered_onto_a_block_comes_to_rest_on_it_and_sleeps_within_3_s():
    from game.sim.settling import air_drag

    curve = ArcCurve((0.0, 400.0), -np.pi / 2 + 0.3, np.full(10, 0.002), np.full(10, 30.0))
    rod = rest_rod(curve, 0.0002, [0.0, -900.0], margin=60.0)  # the shipped levels' rope
    model = RopeModel.from_rods([rod], damping=0.2, drag=air_drag(1.0, rod))
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    block = contact.Obstacles.of([[(-150, 0), (150, 0), (150, 100), (-150, 100)]], [0.9])
    contacts = contact.Contacts.of(block, [RADIUS])
    state = engine.EngineState.at_rest(ropes)
    position, angle = np.array([0.0, 400.0]), rod.curve.theta0
    deepest, asleep_after = 0.0, None
    for k in range(600 + 3 * 240):
        done, position, end = _lowering_step(ropes, state, position, angle, contacts, k)
        state = done.state
        deepest = max(deepest, _depth(model, state.curvatures[0], end, block))
        if state.asleep[0]:
            asleep_after = (k - 600) * H
            break
    assert asleep_after is not None and 0.0 < asleep_after <= 3.0
    assert deepest <= 1.0
    # asleep, on the block: not stepped, touching it
    assert engine.step(ropes, state, engine.Drive(end, end, contacts=contacts), H).stepped == 0
    lengths = model.lengths[0]
    element, u = contact.samples(lengths, 1.0)
    points = contact.positions(lengths, state.curvatures[0], position, angle, element, u)
    distance, _, _ = contact.distances(block, np.array([0]), points)
    assert (distance - RADIUS).min() <= 0.5


def _fallen_on_the_floor():
    """A rope lowered onto a floor of friction 0.9 until it sleeps there (the floor's top at y = 0)."""
    rod, model = _rope(10, (0.0, 304.0), -np.pi / 2, 0.0005)
    ropes = engine.RopeSet.of([model], [rod.curve.curvatures])
    contacts = _floor(0.9)
    state = engine.EngineState.at_rest(ropes)
    position, angle = np.array([0.0, 304.0]), -np.pi / 2
    for k in range(960):
        velocity = np.array([0.0, -100.0]) if k < 480 else np.zeros(2)
        start = _clamp(position, angle, velocity)
        position = position + H * velocity
        end = _clamp(position, angle, velocity)
        state = engine.step(ropes, state, engine.Drive(start, end, contacts=contacts), H).state
    assert state.asleep[0]
    return model, ropes, engine.EngineState(state.curvatures, state.rates, (0,), (False,)), end


def _floor(friction, shift=0.0, speed=0.0):
    box = [(-400 + shift, -100), (400 + shift, -100), (400 + shift, 0), (-400 + shift, 0)]
    return contact.Contacts.of(contact.Obstacles.of([box], [friction], velocity=[[speed, 0.0]]), [RADIUS])


def _lying_points(model, state, clamp):
    lengths = model.lengths[0]
    element, u = contact.samples(lengths, RADIUS)
    return contact.positions(lengths, state.curvatures[0], clamp.position[0], float(clamp.angle[0]), element, u)


def test_friction_holds_a_fallen_rope_in_place_at_0_9_and_lets_it_slide_at_0():
    model, ropes, start, clamp = _fallen_on_the_floor()
    before = _lying_points(model, start, clamp)
    lying = before[:, 1] < RADIUS + 0.5
    assert lying.sum() >= 5
    moved = {}
    for friction in (0.9, 0.0):
        state = start
        for _ in range(240):
            state = engine.step(ropes, state, engine.Drive(clamp, clamp, contacts=_floor(friction)), H).state
        moved[friction] = float(np.abs(_lying_points(model, state, clamp)[lying] - before[lying]).max())
    assert moved[0.9] < 0.5  # the static friction that stopped it holds it
    assert moved[0.0] > 10.0  # without friction it slides out of the bent shape friction held


def test_friction_drags_a_rope_along_a_moving_belt():
    model, ropes, state, clamp = _fallen_on_the_floor()
    before = _lying_points(model, state, clamp)
    lying = before[:, 1] < RADIUS + 0.5
    shift = 0.0
    for _ in range(240):  # one second at 30 px/s
        belt = _floor(0.9, shift, 30.0)
        state = engine.step(ropes, state, engine.Drive(clamp, clamp, contacts=belt), H).state
        shift += 30.0 * H
        assert _depth(model, state.curvatures[0], clamp, belt.obstacles) <= 1.0
    carried = (_lying_points(model, state, clamp)[lying] - before[lying]).mean(axis=0)
    assert abs(carried[0] - shift) < 2.0 and abs(carried[1]) < 1.0


def test_the_bodies_part_of_the_delassus_matrix_is_the_rigid_bodys_velocity_change_per_impulse():
    rng = np.random.default_rng(2)
    box = [(0, 0), (40, 0), (40, 20), (0, 20)]
    obstacles = contact.Obstacles.of([box, box, box], [0.5] * 3, centre=[[20.0, 10.0]] * 3, inverse_mass=[0.5, 0.5, 0.0],
                                     inverse_moment=[0.01, 0.01, 0.0], body=[0, 0, -1])
    which = np.array([0, 1, 2])  # two polygons of one dynamic body and a static one
    surface = rng.uniform(0.0, 20.0, (3, 2))
    directions = rng.normal(size=(6, 2))
    coupling = contact.body_coupling(obstacles, which, surface, directions)
    arm = np.repeat(surface - (20.0, 10.0), 2, axis=0)
    for a in range(6):
        for b in range(6):
            if a >= 4 or b >= 4:
                assert coupling[a, b] == 0.0
                continue
            # -P along row b at contact b on the body: its velocity at contact a, minus, along row a
            p = directions[b]
            spin = 0.01 * (arm[b, 0] * p[1] - arm[b, 1] * p[0])
            change = 0.5 * p + spin * np.array((-arm[a, 1], arm[a, 0]))
            assert np.isclose(coupling[a, b], directions[a] @ change)
    assert contact.body_coupling(obstacles, np.array([2]), surface[:1], directions[:2]) is None
