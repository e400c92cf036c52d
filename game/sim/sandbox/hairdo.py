"""Synthetic hair: strokes that leave a head's scalp along its normal and fall to the sides.

For the demo scene, the tests, the screenshots and the benchmark: a seeded
generator, so the same call gives the same hair. Each stroke's tangent
angle turns smoothly from the outward normal at its root to nearly straight
down on its side of the head; strands rooted near the crown rise first, so
their drawn rest needs a positive stiffness threshold (the interesting case).
Roots stay on the crown by default: strands leaving the scalp sideways are
held out only by a strong natural curl and are the first to be thrown into
another shape by a hard head motion.
"""

from __future__ import annotations

import math

import numpy as np

SPACING = 3.0


def hair_stroke(centre, radius: float, root_angle: float, length: float, droop: float = 1.0,
                lean: float = 0.0) -> np.ndarray:
    """Points (k, 2) of one strand stroke from the scalp at ``root_angle`` (rad, from +x).

    ``droop`` in (0, 1] is how far the strand turns toward straight down;
    ``lean`` (rad) tilts its start from the normal toward its side.
    """
    c = np.asarray(centre, dtype=float)
    start = c + radius * np.array((math.cos(root_angle), math.sin(root_angle)))
    side = 1.0 if math.cos(root_angle) >= 0.0 else -1.0
    final = -math.pi / 2 + side * 0.35
    theta0 = root_angle - side * lean
    # the turn from the normal to the final direction, the short way round
    turn = (final - theta0 + math.pi) % (2.0 * math.pi) - math.pi
    k = max(8, int(length / SPACING))
    s = np.linspace(0.0, 1.0, k)
    ease = s * s * (3.0 - 2.0 * s)
    theta = theta0 + droop * turn * ease
    steps = np.stack((np.cos(theta), np.sin(theta)), axis=1) * (length / (k - 1))
    return start + np.vstack((np.zeros(2), np.cumsum(steps[:-1], axis=0)))


def hair_strokes(centre, radius: float, count: int, *, spread=(0.9, math.pi - 0.9), length=(130.0, 180.0),
                 lean: float = 0.0, seed: int = 0) -> list[np.ndarray]:
    """``count`` strokes rooted over the upper scalp (root angles within ``spread`` rad)."""
    rng = np.random.default_rng(seed)
    roots = np.linspace(spread[0], spread[1], count) + rng.uniform(-0.02, 0.02, count)
    lengths = rng.uniform(length[0], length[1], count)
    droops = rng.uniform(0.8, 1.0, count)
    return [hair_stroke(centre, radius + 0.5, a, span, d, lean) for a, span, d in zip(roots, lengths, droops)]
