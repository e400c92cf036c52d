"""Strokes become strands on bodies; strands follow their bodies, rest exactly, sleep, and can be edited."""

import math

import numpy as np
import pytest

from game.sim.sandbox.sandbox import NO_INPUT, Sandbox, SandboxInput
from game.sim.sandbox.strand import SNAP_RADIUS, StrandRefused, StrandSettings


def box_stroke(sandbox, index=1, start_gap=3.0, angle=math.radians(70), length=80.0):
    built = sandbox.bodies[index]
    x, y, _ = built.pose()
    top = np.array((x, y + built.spec.size[1] / 2 + start_gap))
    t = np.linspace(0.0, 1.0, 40)[:, None]
    direction = np.array((math.cos(angle), math.sin(angle)))
    bend = np.hstack((np.zeros_like(t), -30.0 * t * t))
    return top + length * t * direction + bend


def test_a_stroke_far_from_every_body_is_refused():
    sandbox = Sandbox()
    with pytest.raises(StrandRefused, match="outline"):
        sandbox.add_stroke([(640.0, 700.0), (660.0, 690.0), (680.0, 650.0)])
    messages = sandbox.step(SandboxInput(strokes=(([(640.0, 700.0), (660.0, 690.0), (700, 650)],
                                                   StrandSettings()),)))
    assert messages and messages[0].startswith("no strand:")


def test_a_stroke_near_a_box_clamps_on_its_outline_at_the_starting_tangent():
    sandbox = Sandbox()
    points = box_stroke(sandbox, start_gap=SNAP_RADIUS - 4.0)
    strand = sandbox.add_stroke(points, StrandSettings(n_arcs=9))
    built = sandbox.bodies[1]
    assert strand.body == 1 and strand.rod.n_arcs == 9
    assert math.isclose(strand.curve.origin[1], built.pose()[1] + built.spec.size[1] / 2, abs_tol=1.5)
    start = points[min(5, len(points) - 1)] - points[0]
    assert abs(strand.curve.theta0 - math.atan2(start[1], start[0])) < math.radians(12)
    assert strand.rod.stable
    assert strand.stiffness_ratio >= 1.5 - 1e-9


def test_a_strand_rests_exactly_then_sleeps_and_costs_nothing():
    sandbox = Sandbox()
    for _ in range(120):  # let the boxes settle on the floor first
        sandbox.step(NO_INPUT)
    strand = sandbox.add_stroke(box_stroke(sandbox))
    rest = np.array(strand.rod.curve.curvatures)
    for _ in range(240):
        sandbox.step(NO_INPUT)
    assert np.abs(sandbox.bank.curvatures(strand.id) - rest).max() * strand.curve.total_length < 1e-3
    assert sandbox.bank.asleep(strand.id)
    sandbox.step(NO_INPUT)
    assert sandbox.bank.stepped == 0


def test_strands_on_the_track_follow_it_and_never_sleep():
    sandbox = Sandbox()
    track = sandbox.bodies[4]
    spec = track.spec
    start = np.array((spec.position[0] + spec.size[0] / 2 + 2.0, spec.position[1]))
    points = start + np.stack((np.linspace(0, 70, 30), -np.linspace(0, 40, 30) ** 1.2), axis=1)
    strand = sandbox.add_stroke(points)
    for _ in range(90):
        sandbox.step(NO_INPUT)
        assert not sandbox.bank.asleep(strand.id)
    body = track.body
    clamp = body.local_to_world(tuple(strand.local_point))
    tips = sandbox.strand_views(per_arc=1)[0].points[0]
    assert np.allclose(tips[0], (clamp.x, clamp.y), atol=1e-9)


def test_delete_clear_and_settings():
    sandbox = Sandbox()
    a = sandbox.add_stroke(box_stroke(sandbox, 1))
    b = sandbox.add_stroke(box_stroke(sandbox, 2, length=60.0))
    assert set(sandbox.strands) == {a.id, b.id}
    stiffer = sandbox.set_settings(a.id, a.settings.with_(margin=3.0, damping=0.5))
    assert math.isclose(stiffer.rod.ei / a.rod.ei, 2.0, rel_tol=1e-9)
    assert stiffer.curve is a.curve
    changed = sandbox.set_settings(a.id, stiffer.settings.with_(n_arcs=6))
    assert changed.rod.n_arcs == 6 and changed.settings.margin == 3.0
    assert sandbox.bank.curvatures(a.id).shape == (6,)
    assert a.settings.with_(margin=99.0).margin == 5.0
    sandbox.delete_strand(b.id)
    assert set(sandbox.strands) == {a.id} and b.id not in sandbox.bank
    sandbox.clear()
    assert not sandbox.strands and len(sandbox.bank) == 0
    sandbox.step(NO_INPUT)


def test_strands_on_the_pendulum_pull_it_two_way():
    def swing(with_strand: bool) -> float:
        sandbox = Sandbox()
        bob = sandbox.bodies[3]
        if with_strand:
            centre = np.array(bob.spec.position)
            root = centre + (0.0, -bob.spec.radius - 1.0)
            points = root + np.stack((np.linspace(0, 5, 30), -np.linspace(0, 90, 30)), axis=1)
            sandbox.add_stroke(points)
        for _ in range(60):
            sandbox.step(NO_INPUT)
        assert np.abs(sandbox.bank.reactions).max() > 0.0 if with_strand else True
        return float(bob.body.position.x)

    assert abs(swing(True) - swing(False)) > 0.05


def test_bad_settings_are_refused_in_one_line():
    with pytest.raises(StrandRefused, match="arcs"):
        StrandSettings(n_arcs=0)
    with pytest.raises(StrandRefused, match="margin"):
        StrandSettings(margin=9.0)
    with pytest.raises(StrandRefused, match="whole number"):
        StrandSettings(n_arcs=2.5)
