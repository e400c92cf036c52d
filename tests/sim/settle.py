"""How far a free rope is from its rest shape, and how long it takes to get back (the settle tests' tools)."""

import numpy as np

from game.solver.curve import ArcCurve

#: a settled rope is this close (px) to its rest shape everywhere ...
SETTLED = 2.0
#: ... this long (s) after letting go
SETTLE_TIME = 5.0


def departure(rope) -> float:
    """Largest distance (px) between the rope now and its rest shape carried by its clamp now.

    The rest shape is the drawn one: a rod made without a tip load rests free
    exactly in its drawn curve (statics, paper eq. 9), so nothing else to solve.
    """
    assert not np.any(rope.rod.tip_force), "a rod made for a tip load rests free in another shape"
    now = rope.shape()
    rest = ArcCurve(rope.motion.position, rope.motion.angle, rope.rod.curve.curvatures, rope.rod.curve.lengths)
    return float(np.max(np.linalg.norm(now.sample(64) - rest.sample(64), axis=1)))


def after_letting_go(world, ticks: int):
    """Step ``world`` (just after its let-go) ``ticks`` ticks: the largest departure and highest rope point of each tick."""
    departures, heights = [], []
    for _ in range(ticks):
        world.step()
        departures.append(max((departure(rope) for rope in world.ropes.values()), default=0.0))
        heights.append(max((float(rope.shape().sample(32)[:, 1].max()) for rope in world.ropes.values()), default=0.0))
    return np.array(departures), np.array(heights)
