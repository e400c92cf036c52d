"""A sleeping strand is woken by a moving body that reaches it (``Sandbox(contact=True)``), and stays asleep otherwise."""

import numpy as np

from game.sim.sandbox.sandbox import NO_INPUT, Sandbox
from game.sim.sandbox.strand import StrandSettings
from game.sim.sandbox.hairdo import hair_strokes


def _asleep_hair(count: int = 12) -> Sandbox:
    sandbox = Sandbox(contact=True)
    head = sandbox.bodies[0].spec
    for points in hair_strokes(head.position, head.radius, count):
        sandbox.add_stroke(points, StrandSettings(10, 1.5, 0.2))
    for _ in range(300):
        sandbox.step(NO_INPUT)
        if sandbox.bank.awake_count == 0:
            return sandbox
    raise AssertionError("the hair on the still head never slept")


def test_a_box_dropped_on_sleeping_hair_wakes_the_strand_it_hits_and_is_pushed_off():
    sandbox = _asleep_hair()
    strand, (tip, _) = max(sandbox.tips().items(), key=lambda item: item[1][0][0])
    before = sandbox.bank.curvatures(strand)
    box = sandbox.bodies[2]
    box.body.position = (float(tip[0]), float(tip[1]) + 45.0)
    box.body.velocity = (0.0, -200.0)
    box.body.angular_velocity = 0.0
    woken = False
    for _ in range(30):
        sandbox.step(NO_INPUT)
        woken |= not sandbox.bank.asleep(strand)
    assert woken
    assert np.abs(sandbox.bank.curvatures(strand) - before).max() > 1e-3, "the strand did not give way"
    x, _, angle = box.pose()
    assert abs(x - tip[0]) > 5.0 or abs(angle) > 0.1, "the box fell straight through the strand"


def test_sleeping_hair_stays_asleep_while_a_box_moves_far_from_it():
    sandbox = _asleep_hair()
    box = sandbox.bodies[2]
    box.body.velocity = (0.0, 400.0)  # thrown up at the far side of the scene
    for _ in range(30):
        sandbox.step(NO_INPUT)
        assert sandbox.bank.awake_count == 0
