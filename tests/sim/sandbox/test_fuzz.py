"""Random strokes, grabs and throws never raise anything but a refusal and never produce NaN."""

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from game.sim.sandbox.sandbox import NO_INPUT, Sandbox, SandboxInput
from game.sim.sandbox.strand import StrandRefused, StrandSettings

point = st.tuples(st.floats(0.0, 1280.0), st.floats(0.0, 720.0))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    start=st.sampled_from([(420.0, 479.0), (420.0, 400.0), (830.0, 141.0), (1080.0, 420.0), (150.0, 574.0)]),
    steps=st.lists(st.tuples(st.floats(-30.0, 30.0), st.floats(-30.0, 30.0)), min_size=0, max_size=25),
    n_arcs=st.integers(1, 12),
    margin=st.floats(0.05, 5.0),
    throw=st.lists(point, min_size=0, max_size=6),
)
@example(start=(420.0, 479.0), steps=[(0.0, 0.0)] * 10, n_arcs=10, margin=1.5, throw=[])
@example(start=(420.0, 400.0), steps=[(1.0, 1.0)] * 3, n_arcs=30, margin=0.05, throw=[(420.0, 400.0)])
@example(start=(420.0, 479.0), steps=[(2.0, 5.0)] * 25, n_arcs=12, margin=0.05, throw=[(420.0, 420.0), (600.0, 300.0)])
def test_strokes_and_throws_never_break_the_sandbox(start, steps, n_arcs, margin, throw):
    sandbox = Sandbox()
    points = np.cumsum(np.vstack(([start], steps)), axis=0) if steps else np.array([start])
    try:
        sandbox.add_stroke(points, StrandSettings(n_arcs, margin))
    except StrandRefused as refusal:
        assert "\n" not in str(refusal) and str(refusal)
    inputs = [SandboxInput(pointer=p, grab=(k == 0), release=(k == len(throw) - 1)) for k, p in enumerate(throw)]
    for tick_input in inputs + [NO_INPUT] * 20:
        sandbox.step(tick_input)
    for strand_id in sandbox.strands:
        assert np.all(np.isfinite(sandbox.bank.curvatures(strand_id)))
    assert np.all(np.isfinite(sandbox.body_poses()))
