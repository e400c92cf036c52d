"""Every anchor's clamp from one batched read of the space, or from each body (game.sim.coupling): the
same bits as pymunk's own per-body calls, for static, kinematic and dynamic bodies, turning and off-centre;
and a world with many moving anchors (the batched read) steps as one with few (each body asked)."""

import math

import numpy as np
import pymunk
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.sim.coupling import AnchorPoint, AnchorSet, BodyReader, current_motions, predicted_motions

H = 1.0 / 240.0
finite = st.floats(-2000.0, 2000.0, allow_nan=False)
spin = st.floats(-40.0, 40.0, allow_nan=False)


def _space(kinematic, dynamic):
    """A space with a kinematic and a dynamic body (a box off its centre of gravity) moving as given."""
    space = pymunk.Space()
    moving = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    swinging = pymunk.Body()
    for body, (x, y, angle, vx, vy, w) in ((moving, kinematic), (swinging, dynamic)):
        body.position, body.angle, body.velocity, body.angular_velocity = (x, y), angle, (vx, vy), w
    space.add(moving, swinging, pymunk.Poly(swinging, [(10, 0), (60, 0), (60, 25), (10, 25)]))
    for shape in swinging.shapes:
        shape.mass = 3.0
    return space, moving, swinging


def _expected_now(anchor):
    """The clamp as pymunk's own calls give it (what the world did before the batched reads)."""
    body = anchor.body
    point = body.local_to_world(anchor.local_point)
    moving = body.velocity_at_world_point(point)
    return (point.x, point.y, body.angle + anchor.local_angle, moving.x, moving.y, body.angular_velocity)


def _read_at_once(anchors, space):
    """Every anchor's clamp now, from one batched read of their bodies (an :class:`AnchorSet` that reads
    from its first moving anchor on), as ClampMotions; an anchor never read has none before."""
    from game.sim import coupling

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(coupling, "BATCH_FROM", 1)
        group = AnchorSet(anchors)
        last = np.array([(np.nan,) * 9 if anchor.last is None else anchor.last for anchor in anchors], dtype=float)
        static = [anchor.static and anchor.last is None for anchor in anchors]
        if any(static):
            current_motions([anchor for anchor, first in zip(anchors, static) if first], H)
        return group.current(last, H, group.read(space))[0]


def _bodies():
    """x, y, angle, vx, vy, angular velocity of a body."""
    return st.tuples(finite, finite, st.floats(-7.0, 7.0), finite, finite, spin)


@settings(max_examples=60, deadline=None)
@given(_bodies(), _bodies(), st.tuples(finite, finite), st.floats(-4.0, 4.0))
@example((1.0, 2.0, 0.0, 3.0, 4.0, 0.0), (-5.0, 7.0, 0.3, 1.0, -2.0, 1.5), (0.0, 0.0), 0.0)
def test_batched_clamps_have_the_bits_of_pymunks_per_body_calls(kinematic, dynamic, local, local_angle):
    space, moving, swinging = _space(kinematic, dynamic)
    anchors = [AnchorPoint(space.static_body, local, local_angle), AnchorPoint(moving, local, local_angle),
               AnchorPoint(swinging, local, local_angle)]
    expected = [_expected_now(anchor) for anchor in anchors]
    # each body asked (few anchors) and all of them read at once (many): the same bits
    alone = [AnchorPoint(anchor.body, local, local_angle) for anchor in anchors]
    assert [tuple(m[:6]) for m in current_motions(alone, H)] == expected
    now = _read_at_once(anchors, space)
    assert [tuple(m[:6]) for m in now] == expected
    assert all(m[6:] == (0.0, 0.0, 0.0) for m in now), "a first motion has no acceleration"
    # one substep later, the velocities changed: the accelerations are their change over it
    moving.velocity, swinging.angular_velocity = (moving.velocity.x + 1.0, 2.0), swinging.angular_velocity - 0.5
    space.step(H)
    expected = [_expected_now(anchor) for anchor in anchors]
    later = _read_at_once(anchors, space)
    assert [tuple(m[:6]) for m in later] == expected
    assert current_motions(alone, H) == later
    for before, after in zip(now, later):
        assert after[6:] == ((after[3] - before[3]) / H, (after[4] - before[4]) / H, (after[5] - before[5]) / H)
    assert later[0] is now[0], "a static anchor keeps its one motion"


@settings(max_examples=40, deadline=None)
@given(_bodies(), _bodies(), st.tuples(finite, finite), st.floats(-4.0, 4.0))
@example((0.0, 1252.0, 2.8984375, 0.0, 0.0, 34.0), (0.0,) * 6, (-40.0, 225.0), 0.0)
def test_a_prediction_is_where_pymunk_puts_a_kinematic_clamp(kinematic, dynamic, local, local_angle):
    space, moving, swinging = _space(kinematic, dynamic)
    anchors = [AnchorPoint(moving, local, local_angle), AnchorPoint(swinging, local, local_angle)]
    predicted = predicted_motions(anchors, H)
    space.step(H)
    # exact (to round-off) for the kinematic body; the dynamic one turns about its centre of gravity, off its
    # origin, which the prediction leaves out (its clamp is the rope's guess, its reaction corrects the body).
    # Pose and velocities: the accelerations are the velocities' change over H from the same last ones, so
    # their round-off is the velocities' times 1/H (a 1e-12 tolerance on them failed on round-off alone)
    after = current_motions(anchors, H)
    assert np.allclose(predicted[0][:6], after[0][:6], rtol=1e-12, atol=1e-9)


def test_a_body_not_in_the_read_is_a_clear_error():
    space, moving, _ = _space((0.0,) * 6, (0.0,) * 6)
    stranger = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    with pytest.raises(KeyError, match="not in the space"):
        BodyReader([moving, stranger]).read(space)
    assert math.isfinite(BodyReader([moving]).read(space).sum())


def test_the_world_steps_its_anchors_the_same_whether_it_reads_them_at_once_or_one_by_one(monkeypatch):
    from game.sim import coupling, world as world_module
    from game.sim.input import TickInput

    from .helpers import hang_wavy_ropes, shaken_level

    level = shaken_level(18)

    def run(batch_from):
        monkeypatch.setattr(coupling, "BATCH_FROM", batch_from)
        monkeypatch.setattr(world_module, "BATCH_FROM", batch_from)
        world = world_module.World(level)
        hang_wavy_ropes(world)
        for _ in range(20):
            world.step(TickInput())
        return world.state_hash()

    assert run(batch_from=1) == run(batch_from=10_000)


def _three(space, moving, swinging, local, local_angle):
    """A static, a kinematic and a dynamic anchor, and a second one on the kinematic body."""
    return [AnchorPoint(space.static_body, local, local_angle), AnchorPoint(moving, local, local_angle),
            AnchorPoint(swinging, local, local_angle), AnchorPoint(moving, (0.0, 0.0), 0.0)]


def _bits(rows) -> bytes:
    return np.asarray(rows, dtype=float).tobytes()


@settings(max_examples=40, deadline=None)
@given(_bodies(), _bodies(), st.tuples(finite, finite), st.floats(-4.0, 4.0), st.booleans())
def test_an_anchor_set_makes_the_bits_of_predicted_and_current_motions(kinematic, dynamic, local, local_angle, batched):
    from game.sim import coupling

    space, moving, swinging = _space(kinematic, dynamic)
    alone, grouped = _three(space, moving, swinging, local, local_angle), _three(space, moving, swinging, local, local_angle)
    group = AnchorSet(grouped)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(coupling, "BATCH_FROM", 1 if batched else 10_000)
        for _ in range(3):
            expected = predicted_motions(alone, H)
            last = np.array(group.last(H), dtype=float)
            assert _bits(group.predicted(last, H, group.read(space))) == _bits(expected)
            moving.velocity, swinging.angular_velocity = (moving.velocity.x + 1.0, 2.0), swinging.angular_velocity - 0.5
            space.step(H)
            expected = current_motions(alone, H)
            now, rows = group.current(last, H, group.read(space))
            assert _bits(now) == _bits(expected)
            assert rows is None, "a static anchor's motion is not in the array of the moving ones"
            assert [anchor.last for anchor in grouped] == now, "each moving anchor's last motion is the one made now"
            assert now[0] is group.last(H)[0], "a static anchor keeps its one motion"


def test_an_anchor_set_of_static_anchors_predicts_its_last_motions_themselves():
    space, moving, swinging = _space((0.0,) * 6, (0.0,) * 6)
    group = AnchorSet([AnchorPoint(space.static_body, (1.0, 2.0), 0.5), AnchorPoint(space.static_body, (3.0, 4.0), 0.0)])
    last = np.array(group.last(H), dtype=float)
    assert group.predicted(last, H, None) is last
    assert group.current(last, H, None) == (group.last(H), None)


def test_an_anchor_set_of_moving_anchors_read_at_once_gives_its_motions_fields_in_one_array(monkeypatch):
    from game.sim import coupling

    space, moving, swinging = _space((1.0, 2.0, 0.5, 3.0, 4.0, 0.25), (-5.0, 7.0, 0.3, 1.0, -2.0, 1.5))
    anchors = _three(space, moving, swinging, (3.0, -2.0), 0.5)[1:]
    group = AnchorSet(anchors)
    assert group.dynamic == [1]
    last = np.array(group.last(H), dtype=float)
    space.step(H)
    monkeypatch.setattr(coupling, "BATCH_FROM", 1)
    motions, rows = group.current(last, H, group.read(space))
    assert _bits(rows) == _bits(motions)
    monkeypatch.setattr(coupling, "BATCH_FROM", 10_000)
    assert group.current(last, H, group.read(space))[1] is None, "asked one by one: no array"


def test_an_anchor_set_is_the_same_only_for_its_anchors_in_order():
    space, moving, swinging = _space((0.0,) * 6, (0.0,) * 6)
    anchors = _three(space, moving, swinging, (0.0, 0.0), 0.0)
    group = AnchorSet(anchors)
    assert group.bodies == [space.static_body, moving, swinging, moving]
    assert group.same(list(anchors))
    assert not group.same(anchors[::-1])
    assert not group.same(anchors[:2])
    assert not group.same(_three(space, moving, swinging, (0.0, 0.0), 0.0)), "equal anchors are other anchors"


def test_clamps_of_rows_are_read_only_views_of_them_and_a_non_finite_one_is_refused():
    from game.sim.rope import clamp_of, clamp_of_rows
    from game.solver.errors import SolverInputError

    rows = np.arange(18, dtype=float).reshape(2, 9)
    clamp = clamp_of_rows(rows)
    assert not rows.flags.writeable
    assert clamp.position.tolist() == [[0.0, 1.0], [9.0, 10.0]] and clamp.angle.tolist() == [2.0, 11.0]
    assert clamp.velocity.tolist() == [[3.0, 4.0], [12.0, 13.0]] and clamp.angular_velocity.tolist() == [5.0, 14.0]
    assert clamp.acceleration.tolist() == [[6.0, 7.0], [15.0, 16.0]] and clamp.angular_acceleration.tolist() == [8.0, 17.0]
    assert np.shares_memory(clamp.position, rows)
    assert clamp_of([tuple(row) for row in rows.tolist()]).velocity.tolist() == clamp.velocity.tolist()
    broken = np.zeros((1, 9))
    broken[0, 7] = math.nan
    with pytest.raises(SolverInputError, match="acceleration"):
        clamp_of_rows(broken)


def test_a_body_reader_reads_the_rows_of_its_bodies_however_the_space_lists_them():
    from game.sim.coupling import BodyReader

    space, moving, swinging = _space((1.0, 2.0, 0.5, 3.0, 4.0, 0.25), (-5.0, 7.0, 0.3, 1.0, -2.0, 1.5))
    extra = [pymunk.Body(body_type=pymunk.Body.KINEMATIC) for _ in range(3)]
    for k, body in enumerate(extra):
        body.position, body.velocity = (10.0 * k, -k), (k, 2.0 * k)
    space.add(*extra)
    wanted = [swinging, extra[2], moving, extra[0]]
    reader = BodyReader(wanted)

    def expected():
        # the bodies' own numbers, asked one by one
        return np.array([(b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity)
                         for b in wanted]).tobytes()

    assert reader.read(space).tobytes() == expected()
    space.step(H)
    assert reader.read(space).tobytes() == expected()
    space.remove(extra[1])  # the space lists its bodies in another order
    space.step(H)
    assert reader.read(space).tobytes() == expected()
    space.remove(extra[0])
    with pytest.raises(KeyError, match="not in the space"):
        reader.read(space)


def test_every_substep_starts_the_engine_from_the_ropes_clamp_motions_even_one_replaced_between_ticks(monkeypatch):
    from game.sim import rope_step
    from game.sim.coupling import motion_rows
    from game.sim.input import TickInput
    from game.sim.world import World

    from .helpers import hang_wavy_ropes, shaken_level

    world = World(shaken_level(18))
    hang_wavy_ropes(world)
    step, starts = rope_step.engine.step, []

    def recorded(ropes, state, drive, h, **options):
        clamp = drive.start
        fields = (clamp.position, clamp.angle[:, None], clamp.velocity, clamp.angular_velocity[:, None],
                  clamp.acceleration, clamp.angular_acceleration[:, None])
        starts.append((np.concatenate(fields, axis=1).tobytes(), motion_rows([r.motion for r in world.ropes.values()]).tobytes()))
        return step(ropes, state, drive, h, **options)

    monkeypatch.setattr(rope_step.engine, "step", recorded)
    for tick in range(8):
        if tick == 5:
            rope = world.ropes[3]
            rope.motion = rope.motion._replace(x=rope.motion.x + 3.0, vy=rope.motion.vy - 20.0)
        world.step(TickInput())
    assert len(starts) == 8 * world.substeps
    assert all(engine_start == motions for engine_start, motions in starts)
