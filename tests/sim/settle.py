"""How far a free rope is from its rest shape, and how long it takes to get back (the settle tests' tools).

Used by the settle test and by ``tests/replays/find_solutions.py``, which keeps
only solutions whose rope settles: the shipped levels then settle by
construction, and the test checks it again from the committed replays.
"""

import dataclasses

import numpy as np

from game.app.camera import Camera
from game.sim.level import TICK
from game.sim.world import World
from game.solver.curve import ArcCurve

#: a settled rope is this close (px) to its rest shape everywhere ...
SETTLED = 2.0
#: ... this long (s) after letting go
SETTLE_TIME = 5.0
#: the window the ropes must stay in (the camera shows the bounds with a margin round them)
SCREEN = (1280, 720)


def departure(rope) -> float:
    """Largest distance (px) between the rope now and its rest shape carried by its clamp now.

    The rest shape is the drawn one: a rod made without a tip load rests free
    exactly in its drawn curve (statics, paper eq. 9), so nothing else to solve.
    """
    assert not np.any(rope.rod.tip_force), "a rod made for a tip load rests free in another shape"
    now = rope.shape()
    rest = ArcCurve(rope.motion.position, rope.motion.angle, rope.rod.curve.curvatures, rope.rod.curve.lengths)
    return float(np.max(np.linalg.norm(now.sample(64) - rest.sample(64), axis=1)))


def still(level):
    """The level with its anchors stopped: a moving anchor drives its rope for ever by design."""
    return dataclasses.replace(level, anchors=tuple(dataclasses.replace(a, motion=None) for a in level.anchors))


@dataclasses.dataclass(frozen=True)
class Settling:
    """What a released rope did: its largest departure (px) right after letting go and
    ``SETTLE_TIME`` later, and the highest any rope point reached against the top of the screen."""

    first: float
    last: float
    highest: float
    screen_top: float


def settling(level, inputs, ticks: int) -> Settling | None:
    """Play ``inputs`` (a tick -> TickInput function) on the still ``level`` up to the let-go, then watch the ropes.

    None when the input never lets go within ``ticks``.
    """
    world = World(still(level))
    for tick in range(ticks):
        if any(event.kind == "let_go" for event in world.step(inputs(tick))):
            break
    else:
        return None
    departures, heights = [], []
    for _ in range(round(SETTLE_TIME / TICK)):
        world.step()
        departures.append(max((departure(rope) for rope in world.ropes.values()), default=0.0))
        heights.append(max((float(rope.shape().sample(32)[:, 1].max()) for rope in world.ropes.values()), default=0.0))
    top = float(Camera(level.bounds, SCREEN).to_world((SCREEN[0] / 2, 0.0))[1])
    return Settling(departures[0], departures[-1], max(heights), top)


def settles(result: Settling | None) -> bool:
    """Whether a watched rope settled in time and stayed on screen."""
    return result is not None and result.last < SETTLED and result.highest < result.screen_top
