"""The rope engine: one stateless step for every rope (mixed N), holds solved in the implicit step, sleep, resets."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.dynamics import engine
from game.solver.dynamics import Clamp, RopeModel, energy, tip_motion
from game.solver.errors import SolverInputError

from .test_integrators import game_rope

H = 1.0 / 240.0


def _set(rods):
    return engine.RopeSet.of([RopeModel.from_rods([rod], damping=0.02) for rod in rods], [r.curve.curvatures for r in rods])


def _kicked(ropes, rng):
    state = engine.EngineState.at_rest(ropes)
    for k, rest in enumerate(ropes.rests):
        state = state.with_rope(k, rest + rng.normal(0.0, 0.003, rest.shape), rng.normal(0.0, 0.02, rest.shape))
    return state


def _run(ropes, state, drive, steps, reuse):
    known = engine.NO_REUSE
    for _ in range(steps):
        done = engine.step(ropes, state, drive, H, reuse=known if reuse else engine.NO_REUSE)
        state, known = done.state, done.reuse
    return state


def test_a_step_is_the_same_bit_for_bit_with_or_without_what_the_last_step_left():
    rods = [game_rope(6), game_rope(10, turns=5.0), game_rope(6, theta0=-0.4)]
    ropes = _set(rods)
    clamp = Clamp.of_rods(rods)
    drive = engine.Drive(clamp, clamp)
    start = _kicked(ropes, np.random.default_rng(3))
    fast, slow = _run(ropes, start, drive, 40, True), _run(ropes, start, drive, 40, False)
    for a, b in zip(fast.curvatures + fast.rates, slow.curvatures + slow.rates):
        assert np.array_equal(a, b)


def test_ropes_of_mixed_n_step_as_each_alone():
    rods = [game_rope(6), game_rope(10, turns=5.0), game_rope(6, theta0=-0.4)]
    ropes = _set(rods)
    clamp = Clamp.of_rods(rods)
    start = _kicked(ropes, np.random.default_rng(4))
    together = _run(ropes, start, engine.Drive(clamp, clamp), 20, True)
    for k, rod in enumerate(rods):
        alone_set = _set([rod])
        alone_clamp = Clamp.of_rods([rod])
        alone = engine.EngineState.at_rest(alone_set).with_rope(0, start.curvatures[k], start.rates[k])
        alone = _run(alone_set, alone, engine.Drive(alone_clamp, alone_clamp), 20, True)
        # the same arithmetic on batches of another size: equal to round-off
        assert np.allclose(alone.curvatures[0], together.curvatures[k], rtol=0.0, atol=1e-12 * np.abs(rod.curve.curvatures).max())


def test_a_free_rope_on_a_still_clamp_never_gains_energy_and_falls_asleep_then_costs_nothing():
    rods = [game_rope(8, margin=1.05)]
    ropes = _set(rods)
    clamp = Clamp.of_rods(rods)
    drive = engine.Drive(clamp, clamp)
    state = _kicked(ropes, np.random.default_rng(5))
    model = ropes.models[0]
    energies = [float(energy(model, state.rope(0), clamp)[0])]
    for _ in range(20_000):
        done = engine.step(ropes, state, drive, 1.0 / 60.0)
        state = done.state
        energies.append(float(energy(model, state.rope(0), clamp)[0]))
        if state.asleep[0]:
            break
    assert np.all(np.diff(energies) <= 1e-12 * np.abs(energies).max())
    assert state.asleep[0] and not state.rates[0].any()
    assert engine.step(ropes, state, drive, 1.0 / 60.0).stepped == 0
    # a moving clamp wakes it
    moved = Clamp(clamp.position + 1.0, clamp.angle, [[30.0, 0.0]], [0.0], [[0.0, 0.0]], [0.0])
    assert engine.step(ropes, state, engine.Drive(clamp, moved), 1.0 / 60.0).stepped == 1


def test_a_rope_the_engine_cannot_follow_is_put_back_at_rest_and_flagged():
    rods = [game_rope(6)]
    ropes = _set(rods)
    clamp = Clamp.of_rods(rods)
    wild = engine.EngineState.at_rest(ropes).with_rope(0, ropes.rests[0], np.full(6, 1e6))
    done = engine.step(ropes, wild, engine.Drive(clamp, clamp), H)
    assert done.snapped[0]
    assert np.array_equal(done.state.curvatures[0], ropes.rests[0]) and not done.state.rates[0].any()


def _held(mass, rod):
    """A rope whose tip a point mass holds, at rest where the rope was drawn, and the body's state."""
    ropes = _set([rod])
    clamp = Clamp.of_rods([rod])
    tip = tip_motion(ropes.models[0], engine.EngineState.at_rest(ropes).rope(0), clamp).position[0]
    return ropes, clamp, tip


@pytest.mark.parametrize("mass", [0.05, 5.0, 500.0])
def test_the_hand_solve_ends_the_step_with_the_tip_on_the_moving_hand(mass):
    rod = game_rope(8)
    ropes, clamp, tip = _held(mass, rod)
    state = engine.EngineState.at_rest(ropes)
    gravity = np.array((0.0, -981.0))
    hand, velocity = tip.copy(), np.zeros(2)
    coupling = (np.eye(2) / mass)[None, None]
    for _ in range(60):
        free = velocity + H * gravity
        holds = engine.Holds(np.array([0]), coupling, hand[None], free[None])
        done = engine.step(ropes, state, engine.Drive(clamp, clamp, np.zeros((1, 2)), holds), H)
        assert not done.snapped[0]
        # the body as pymunk moves it: velocity first, then position
        velocity = free - done.held.impulse[0] / mass
        hand = hand + H * velocity
        state = done.state
        reached = tip_motion(ropes.models[0], state.rope(0), clamp).position[0]
        assert np.linalg.norm(reached - hand) <= engine.HAND_TOLERANCE + 1e-9
        assert np.allclose(done.held.position[0], reached, atol=1e-9)


def test_the_hand_solve_is_the_monolithic_implicit_step_when_it_needs_no_iteration():
    """One Schur-complement solve equals the joint linear system of rope and body (KKT form)."""
    rod = game_rope(5)
    ropes, clamp, tip = _held(2.0, rod)
    rng = np.random.default_rng(7)
    state = engine.EngineState.at_rest(ropes).with_rope(0, ropes.rests[0], rng.normal(0.0, 1e-4, 5))
    model, rope_state = ropes.models[0], state.rope(0)
    parts = engine.evaluate(model, rope_state, clamp, gyroscopic=False)
    system = engine.implicit_system(model, rope_state, parts, H, clamp)
    jacobian = parts.tip_jacobian[0]
    mass = 2.0
    free = np.array((3.0, -1.0))
    hand = parts.tip_position[0] + np.array((1e-4, 0.0))
    # unknowns: rates (5), body velocity (2), impulse (2)
    kkt = np.zeros((9, 9))
    kkt[:5, :5] = system.matrix[0]
    kkt[:5, 7:] = -jacobian.T
    kkt[5:7, 5:7] = mass * np.eye(2)
    kkt[5:7, 7:] = np.eye(2)
    kkt[7:, :5] = jacobian
    kkt[7:, 5:7] = -np.eye(2)
    rhs = np.concatenate((system.rhs[0], mass * free, (hand - parts.tip_position[0]) / H))
    joint = np.linalg.solve(kkt, rhs)
    holds = engine.Holds(np.array([0]), (np.eye(2) / mass)[None, None], hand[None], free[None])
    # a huge tolerance keeps the solve at its first, linear answer
    original = engine.HAND_TOLERANCE
    engine.HAND_TOLERANCE = np.inf
    try:
        done = engine.step(ropes, state, engine.Drive(clamp, clamp, np.zeros((1, 2)), holds), H)
    finally:
        engine.HAND_TOLERANCE = original
    assert np.allclose(done.state.rates[0], joint[:5], rtol=1e-10, atol=1e-14)
    assert np.allclose(done.held.impulse[0], joint[7:], rtol=1e-10, atol=1e-12)


@given(
    potential=st.floats(-1e6, 1e6), kinetic=st.floats(0.0, 1e6), budget=st.floats(-1e6, 1e6), slack=st.floats(0.0, 10.0)
)
@example(potential=1.0, kinetic=0.0, budget=0.0, slack=0.0)
@example(potential=0.5, kinetic=1.0, budget=0.0, slack=1.0)
@settings(max_examples=200, deadline=None)
def test_scaling_to_the_budget_never_leaves_more_energy_than_it_allows(potential, kinetic, budget, slack):
    scale = engine.scale_to_budget(np.array([potential]), np.array([kinetic]), np.array([budget]), np.array([slack]))[0]
    assert 0.0 <= scale <= 1.0
    after = potential + scale * scale * kinetic
    # only the kinetic part can be taken away: the potential alone may stand above what is allowed
    allowed = budget + min(max(potential - budget + slack, 0.0), slack)
    assert after <= max(allowed, potential) + 1e-9 * (1.0 + abs(budget) + abs(potential) + kinetic)
    if potential + kinetic <= budget:
        assert scale == 1.0


@given(
    potential=st.floats(-1e3, 1e3), kinetic=st.floats(1e-3, 1e3), budget=st.floats(-1e3, 1e3), slack=st.floats(0.0, 10.0)
)
@example(potential=0.0, kinetic=1.0, budget=0.0, slack=1.0)
@settings(max_examples=200, deadline=None)
def test_the_scale_is_continuous_so_rounding_cannot_switch_between_two_scalings(potential, kinetic, budget, slack):
    # a step whose potential sat at its budget used to be scaled to 0 or to the creep allowance
    # by which side of it rounding put the potential: replays diverged on another processor
    nudge = 1e-9 * (1.0 + abs(potential))
    a, b = (engine.scale_to_budget(np.array([p]), np.array([kinetic]), np.array([budget]), np.array([slack]))[0]
            for p in (potential, potential + nudge))
    # the kinetic energy kept moves by at most what the potential moved, twice over (the allowance
    # and the potential itself each move by at most the nudge)
    assert abs(a * a * kinetic - b * b * kinetic) <= 2.0001 * nudge + 1e-9 * kinetic


def _numpy_scale(potential, kinetic, budget, slack):
    """The scaling written in numpy (how the engine had it): the reference its float version matches bit for bit."""
    allowance = np.clip(potential - budget + slack, 0.0, slack)
    room = np.clip(budget + allowance - potential, 0.0, None)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        scale = np.sqrt(room / kinetic)
    kept = potential + kinetic <= budget + allowance
    return np.where(kept, 1.0, np.clip(np.nan_to_num(scale, nan=1.0, posinf=1.0), 0.0, 1.0))


_SPECIAL = (0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 2.5, math.inf, -math.inf, math.nan)


@given(values=st.lists(st.one_of(st.sampled_from(_SPECIAL), st.floats(-1e6, 1e6)), min_size=4, max_size=4))
@example(values=[0.0, 1.0, -0.0, -0.0])
@example(values=[-0.0, -1.0, 0.0, 0.0])
@example(values=[1.0, 0.0, 0.0, 0.0])
@example(values=[math.nan, 1.0, 0.0, 1.0])
@example(values=[2.0, -1.0, 0.0, 0.0])
@settings(max_examples=300, deadline=None)
def test_the_float_scaling_is_numpys_to_the_bit(values):
    arrays = [np.array([v]) for v in values]
    with np.errstate(all="ignore"):
        expected = _numpy_scale(*arrays)
    assert engine.scale_to_budget(*arrays).tobytes() == expected.tobytes()


def test_settings_and_sets_refuse_bad_input_with_one_line():
    with pytest.raises(SolverInputError):
        engine.EngineSettings(rotation_limit=0.0)
    with pytest.raises(SolverInputError):
        engine.RopeSet.of([RopeModel.from_rods([game_rope(4), game_rope(4)])], [np.zeros(4)])
    with pytest.raises(SolverInputError):
        engine.RopeSet.of([RopeModel.from_rods([game_rope(4)])], [np.zeros(3)])
