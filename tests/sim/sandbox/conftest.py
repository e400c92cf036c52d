"""Shared helpers: a sandbox with hair on its head."""

import numpy as np

from game.sim.sandbox.hairdo import hair_strokes
from game.sim.sandbox.sandbox import Sandbox
from game.sim.sandbox.strand import StrandSettings


def hairy_sandbox(count: int, margin: float = 1.5, damping: float = 0.2) -> Sandbox:
    sandbox = Sandbox()
    head = sandbox.bodies[0].spec
    for points in hair_strokes(head.position, head.radius, count):
        sandbox.add_stroke(points, StrandSettings(10, margin, damping))
    return sandbox


def tip_errors(sandbox: Sandbox) -> np.ndarray:
    """Distance (px) of every tip from the tip of its drawn shape carried by its body."""
    return np.array([np.linalg.norm(now - drawn) for now, drawn in sandbox.tips().values()])
