"""Sandbox strands with contact (``Sandbox(contact=True)``): a thrown box's strand lands on the floor, not through it."""

import numpy as np

from game.sim.contact_query import HAIR_RADII, STRAND_RADII
from game.solver.dynamics import contact
from game.sim.sandbox.sandbox import FLOOR_Y, NO_INPUT, Sandbox
from game.sim.sandbox.strand import StrandSettings


def _settled_box(contact: bool):
    """A sandbox whose boxes have settled on the floor, a stroke parameter t (40, 1) and a point just above box 1's top."""
    sandbox = Sandbox(contact=contact)
    for _ in range(120):
        sandbox.step(NO_INPUT)
    x, y, _ = sandbox.bodies[1].pose()
    t = np.linspace(0.0, 1.0, 40)[:, None]
    return sandbox, t, np.array((x + 30.0, y + sandbox.bodies[1].spec.size[1] / 2 + 3.0))


def _thrown(contact: bool) -> float:
    """The lowest any strand point got (px) while box 1, a strand on its top, is thrown up and lands."""
    sandbox, t, top = _settled_box(contact)
    sandbox.add_stroke(top + np.hstack((100.0 * t, -70.0 * t * t)), StrandSettings(n_arcs=8))
    sandbox.bodies[1].body.velocity = (0.0, 600.0)
    lowest = np.inf
    for _ in range(150):
        sandbox.step(NO_INPUT)
        lowest = min(lowest, min(float(view.points[..., 1].min()) for view in sandbox.strand_views(per_arc=6)))
    return lowest


def test_a_thrown_boxs_strand_lands_on_the_floor_with_contact_and_passes_through_without():
    floor_top = FLOOR_Y + 4.0
    assert _thrown(False) < floor_top - 50.0
    # the box lands upside down on its strand's clamp: the strand leaves the clamp pressed on the floor
    assert _thrown(True) > floor_top - 5.0


def test_a_sleeping_strand_wakes_when_a_thrown_box_comes_at_it():
    sandbox, t, top = _settled_box(True)
    # a strand standing up off box 1's top, left to fall asleep
    sandbox.add_stroke(top + np.hstack((10.0 * t, 120.0 * t)), StrandSettings(n_arcs=6))
    strand = max(view.ids[-1] for view in sandbox.strand_views(per_arc=2))
    for _ in range(240):
        sandbox.step(NO_INPUT)
    bank = sandbox.bank
    assert bank.asleep(strand)
    # box 2 thrown at the strand's middle
    other = sandbox.bodies[2].body
    other.position = (top[0] - 150.0, top[1] + 60.0)
    other.velocity = (900.0, 0.0)
    woke = False
    for _ in range(30):
        sandbox.step(NO_INPUT)
        woke = woke or not bank.asleep(strand)
    assert woke


def test_a_strand_on_the_floor_rests_on_its_tapered_capsule_and_hair_is_thinner():
    sandbox, t, top = _settled_box(True)
    floor_top = FLOOR_Y + 4.0
    # from box 1's top out and down until its tip lies on the floor
    stroke = top + np.hstack((160.0 * t, -(top[1] - floor_top - 10.0) * np.sqrt(t)))
    strand = sandbox.add_stroke(stroke, StrandSettings(n_arcs=8))
    for _ in range(300):
        sandbox.step(NO_INPUT)
    (view,) = [v for v in sandbox.strand_views(per_arc=8) if strand.id in v.ids]
    tip = view.points[view.ids.index(strand.id), -1]
    # the tip rests on the floor at the capsule's tip radius, not at its clamp radius
    assert STRAND_RADII[1] < STRAND_RADII[0] - 1.0
    assert abs((tip[1] - floor_top) - STRAND_RADII[1]) < 0.25
    head = next(i for i, b in enumerate(sandbox.bodies) if b.spec.kind == "head")
    assert sandbox.strand_radii(head) == HAIR_RADII and all(h < s for h, s in zip(HAIR_RADII, STRAND_RADII))


def test_each_strand_keeps_its_own_contact_samples_when_another_is_removed():
    sandbox, t, top = _settled_box(True)
    for k, length in enumerate((60.0, 90.0, 120.0)):
        sandbox.add_stroke(top + np.array((-15.0 * k, 0.0)) + np.hstack((10.0 * t, length * t)), StrandSettings(n_arcs=6))
    bank = sandbox.bank
    middle = sorted(bank.where)[-2]
    bank.remove(middle)
    group = bank.groups[6]
    assert len(group.sampled) == len(group.ids) == len(group.rods)
    for rod, radius, sampled in zip(group.rods, group.radius, group.sampled):
        expected = contact.sampling(rod.curve.lengths, radius)
        assert all(np.array_equal(a, b) for a, b in zip(sampled, expected))
