"""Batched stepping over mixed N, sleep and exact wake, coupling through the batch."""

import numpy as np
import pytest

from game.solver.batch import RopeBatch
from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, RopeState, tip_coupling
from game.solver.errors import SolverInputError
from game.solver.integrators import INTEGRATORS
from game.solver.statics import rest_rod


def _rods():
    shapes = [
        ([0.01, -0.02, 0.015], [40.0, 50.0, 30.0], 1.2),
        ([0.002, 0.003, -0.004, 0.001, 0.0], [30.0, 30.0, 40.0, 20.0, 30.0], -0.6),
        ([-0.01, 0.02, 0.005], [35.0, 45.0, 40.0], 2.0),
        ([0.03], [60.0], 0.2),
    ]
    return [
        rest_rod(ArcCurve([10.0 * k, 5.0], theta0, curvatures, lengths), 0.01, [0.0, -981.0])
        for k, (curvatures, lengths, theta0) in enumerate(shapes)
    ]


@pytest.mark.parametrize("name", sorted(INTEGRATORS))
def test_batched_steps_equal_single_rope_steps_for_mixed_n(name):
    rods = _rods()
    batch = RopeBatch(rods, integrator=name, damping=0.01, sleep=False)
    batch.set_tip_force([0, 2], [[3.0, -2.0], [0.0, 1.0]])
    singles = []
    for k, rod in enumerate(rods):
        state = RopeState.at_rest([rod])
        singles.append((RopeModel.from_rods([rod], damping=0.01), state, Clamp.of_rods([rod])))
    forces = {0: np.array([[3.0, -2.0]]), 2: np.array([[0.0, 1.0]])}
    for _ in range(30):
        assert batch.step(1.0 / 120.0) == 4
        for k, (model, state, clamp) in enumerate(singles):
            result = INTEGRATORS[name]().step(model, state, 1.0 / 120.0, clamp, forces.get(k))
            singles[k] = (model, result.state, clamp)
    for k, (_, state, _) in enumerate(singles):
        got = batch.state(k)
        assert np.allclose(got.curvatures, state.curvatures, rtol=1e-12, atol=1e-15)
        assert np.allclose(got.rates, state.rates, rtol=1e-9, atol=1e-13)
        assert np.abs(state.rates).max() > 0 or k in (1, 3)


def test_still_ropes_fall_asleep_and_cost_nothing():
    batch = RopeBatch(_rods(), sleep_steps=5)
    frozen = [batch.state(k).curvatures.copy() for k in range(4)]
    computed = [batch.step(1.0 / 60.0) for _ in range(8)]
    assert computed[:5] == [4] * 5 and computed[5:] == [0, 0, 0]
    assert not np.any(batch.awake)
    before = batch.rope_steps
    for _ in range(50):
        assert batch.step(1.0 / 60.0) == 0
    assert batch.rope_steps == before
    for k in range(4):
        assert np.allclose(batch.state(k).curvatures, frozen[k], rtol=1e-13)


def test_a_woken_rope_moves_exactly_like_one_that_never_slept():
    rods = _rods()
    sleeper, insomniac = RopeBatch(rods, sleep_steps=10), RopeBatch(rods, sleep=False)
    for _ in range(40):
        sleeper.step(1.0 / 60.0)
        insomniac.step(1.0 / 60.0)
    assert not sleeper.awake[1]
    asleep_state = sleeper.state(1)
    for batch in (sleeper, insomniac):
        batch.tip_coupling([1])
        batch.apply_tip_impulse([1], [[50.0, 20.0]])
    assert sleeper.awake[1]
    assert np.array_equal(sleeper.state(1).curvatures, asleep_state.curvatures)  # resumed where it stopped
    for _ in range(120):
        sleeper.step(1.0 / 60.0)
        insomniac.step(1.0 / 60.0)
    a, b = sleeper.state(1), insomniac.state(1)
    motion = np.abs(b.curvatures - rods[1].curve.curvatures).max()
    assert motion > 1e-4
    assert np.abs(a.curvatures - b.curvatures).max() < 1e-9 * motion
    # the others slept through it
    assert not sleeper.awake[0] and not sleeper.awake[3]


def test_clamp_motion_and_tip_force_wake_a_rope():
    batch = RopeBatch(_rods(), sleep_steps=2)
    for _ in range(3):
        batch.step(1.0 / 60.0)
    assert not np.any(batch.awake)
    batch.set_clamp([0], [[0.0, 5.0]], [1.2], velocity=[[10.0, 0.0]])
    batch.set_tip_force([2], [[0.0, -1.0]])
    assert list(batch.awake) == [True, False, True, False]
    batch.set_clamp([3], [[30.0, 5.0]], [0.2])  # where it already is: stays asleep
    assert not batch.awake[3]
    batch.set_clamp([3], [[31.0, 5.0]], [0.2])  # moved: wakes
    assert batch.awake[3]


def test_tip_coupling_of_the_batch_is_the_models():
    rods = _rods()
    batch = RopeBatch(rods)
    got = batch.tip_coupling([3, 1, 0])
    for position, k in enumerate([3, 1, 0]):
        rod = rods[k]
        want = tip_coupling(RopeModel.from_rods([rod]), RopeState.at_rest([rod]), Clamp.of_rods([rod]))
        assert np.allclose(got.inverse_mass[position], want.inverse_mass[0], rtol=1e-12)
        assert np.allclose(got.position[position], rod.curve.tip, rtol=1e-12)
        assert np.allclose(got.velocity[position], 0.0)


def test_reactions_of_ropes_at_rest_carry_their_weight():
    rods = _rods()
    batch = RopeBatch(rods, reactions=True, sleep=False)
    batch.step(1.0 / 60.0)
    force, _ = batch.reaction([0, 1, 2, 3])
    weights = np.array([0.01 * 981.0 * rod.curve.total_length for rod in rods])
    assert np.allclose(force[:, 0], 0.0, atol=1e-9 * weights.max())
    assert np.allclose(force[:, 1], weights, rtol=1e-9)


def test_bad_batch_input():
    with pytest.raises(SolverInputError):
        RopeBatch([])
    with pytest.raises(SolverInputError, match="unknown integrator"):
        RopeBatch(_rods(), integrator="euler")
    batch = RopeBatch(_rods())
    with pytest.raises(SolverInputError):
        batch.step(0.0)
    with pytest.raises(SolverInputError):
        batch.set_tip_force([7], [[1.0, 0.0]])
    with pytest.raises(SolverInputError):
        batch.reaction([0])
