"""The paper's animation claim: strands on a moving head recover their drawn shapes once it stops."""

import numpy as np

from game.sim.sandbox.sandbox import NO_INPUT, SandboxInput

from .conftest import hairy_sandbox, tip_errors

STRANDS = 12
#: the head motion lasts 3 s; then 7 s of stillness
TICKS = 600


def run_motion(margin: float):
    sandbox = hairy_sandbox(STRANDS, margin)
    start = tip_errors(sandbox)
    sandbox.step(SandboxInput(play_motion=True))
    largest = 0.0
    for _ in range(TICKS):
        sandbox.step(NO_INPUT)
        largest = max(largest, float(tip_errors(sandbox).max()))
    return sandbox, start, largest, tip_errors(sandbox)


def test_margin_1_5_recovers_within_a_pixel_and_sleeps():
    sandbox, start, largest, end = run_motion(1.5)
    assert start.max() < 1e-6, "strands must start exactly in their drawn shapes"
    assert largest > 20.0, f"the head motion must really move the hair (largest tip error {largest:.1f} px)"
    assert end.max() < 1.0, f"tips off their drawn shapes by {np.round(end, 2)} px"
    assert all(s.rod.stable for s in sandbox.strands.values())
    ratios = np.array([s.stiffness_ratio for s in sandbox.strands.values()])
    # the crown strands sit exactly at 1.5 x their exact threshold (the others on the stiffness floor)
    assert np.count_nonzero(np.isclose(ratios, 1.5)) >= 3 and ratios.min() >= 1.5 - 1e-9
    assert sandbox.bank.resets == 0
    for _ in range(600):
        sandbox.step(NO_INPUT)
        if sandbox.bank.awake_count == 0:
            break
    assert sandbox.bank.awake_count == 0, "still hair on a still head must fall asleep"
    before = {i: sandbox.bank.curvatures(i) for i in sandbox.strands}
    sandbox.step(NO_INPUT)
    assert sandbox.bank.stepped == 0
    assert all(np.array_equal(before[i], sandbox.bank.curvatures(i)) for i in sandbox.strands)


def test_margin_below_1_leaves_the_drawn_shape():
    sandbox, start, largest, end = run_motion(0.8)
    unstable = np.array([not s.rod.stable for s in sandbox.strands.values()])
    assert np.count_nonzero(unstable) >= 3, "at 0.8 times the threshold the crown strands' rests are unstable"
    assert start.max() < 1e-6, "an unstable rest is still an equilibrium: it holds until the head moves"
    assert np.count_nonzero(end > 1.0) >= 3, f"expected strands that do not recover, got {np.round(end, 2)}"
    assert np.all(end[unstable] > 1.0), "every strand drawn with an unstable rest ends elsewhere"
