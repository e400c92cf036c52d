"""How far a free rope is from its rest shape, and how long it takes to get back (the settle tests' tools).

Used by the settle test and by ``tests/replays/find_solutions.py``, which keeps
only solutions whose rope settles: the shipped levels then settle by
construction, and the test checks it again from the committed replays.

A rope settles when, 5 s after letting go, it is back within 2 px of its rest
shape, or (with contact) it has come to rest against a block: it touches one
(its capsule within :data:`TOUCHING` px) and no point of it moved more than
:data:`STILL` px over the last second. Its drawn shape is then out of reach: a
rope that springs back from below the climber's ledge catches under it, and
contact holds it there (measured: 21 of the 27 shipped solutions' ropes end so
once contact is on, 3 to 80 px from their drawn shapes).
"""

import dataclasses
import math

import numpy as np

from game.app.camera import Camera
from game.sim.contact_query import ROPE_RADII
from game.sim.level import TICK
from game.sim.world import World
from game.solver.curve import ArcCurve
from game.solver.dynamics import contact

#: a settled rope is this close (px) to its rest shape everywhere ...
SETTLED = 2.0
#: ... this long (s) after letting go
SETTLE_TIME = 5.0
#: ... or still: no point moved more than this (px) over the last second ...
STILL = 0.5
#: ... while touching a block: its capsule within this (px) of one
TOUCHING = 1.0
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


def let_go(level, inputs, ticks: int) -> World | None:
    """The world of ``level`` played by ``inputs`` (a tick -> TickInput function) up to the tick it lets go,
    its moving anchors then stopped where they are (:meth:`World.stop_anchors`: a moving anchor drives
    its rope for ever by design); None when ``inputs`` never lets go within ``ticks``."""
    world = World(level)
    for tick in range(ticks):
        if any(event.kind == "let_go" for event in world.step(inputs(tick))):
            world.stop_anchors()
            return world
    return None


@dataclasses.dataclass(frozen=True)
class Settling:
    """What a released rope did: its largest departure (px) right after letting go and
    ``SETTLE_TIME`` later, and the highest any rope point reached against the top of the screen;
    ``drift``, the farthest any rope point moved over the last second (px), and ``gap``, the
    least distance of a rope's capsule to a block at the end (px, negative inside; inf without
    blocks or ropes); ``snapped``, whether a rope was put back in its drawn shape by the engine's
    last resort meanwhile (a ``rope_snapped`` event: back at rest by a reset, not by settling)."""

    first: float
    last: float
    highest: float
    screen_top: float
    drift: float = math.inf
    gap: float = math.inf
    snapped: bool = False


#: points each rope is watched at, evenly in arc length from the clamp to the tip
WATCHED = 64


def _points(world) -> np.ndarray:
    """(P, 2) points along every rope of ``world`` (px), :data:`WATCHED` per rope."""
    shapes = [rope.shape().sample(WATCHED) for rope in world.ropes.values()]
    return np.concatenate(shapes) if shapes else np.zeros((0, 2))


def _gap(level, world) -> float:
    """Least distance (px) of the ropes' tapered capsules to the level's blocks.

    Each rope is sampled every :data:`~game.solver.dynamics.contact.SAMPLE_SPACING` px, as the
    contact samples it: a rope draped over a corner touches it between sparser points.
    """
    if not world.ropes or not level.blocks:
        return math.inf
    blocks = contact.Obstacles.of([b.vertices for b in level.blocks], [b.friction for b in level.blocks])
    start, tip = ROPE_RADII
    gaps = []
    for rope in world.ropes.values():
        count = max(2, math.ceil(float(np.sum(rope.rod.curve.lengths)) / contact.SAMPLE_SPACING) + 1)
        distance, _, _ = contact.distances(blocks, np.arange(len(blocks)), rope.shape().sample(count))
        gaps.append(float((distance.min(axis=1) - np.linspace(start, tip, count)).min()))
    return min(gaps)


def settling(level, inputs, ticks: int) -> Settling | None:
    """Play ``inputs`` (a tick -> TickInput function) on ``level`` up to the let-go (:func:`let_go`), then watch the ropes.

    None when the input never lets go within ``ticks``.
    """
    world = let_go(level, inputs, ticks)
    if world is None:
        return None
    departures, heights = [], []
    ticks = round(SETTLE_TIME / TICK)
    second = ticks - round(1.0 / TICK)
    before = None
    snapped = False
    for tick in range(ticks):
        snapped |= any(event.kind == "rope_snapped" for event in world.step())
        departures.append(max((departure(rope) for rope in world.ropes.values()), default=0.0))
        heights.append(max((float(rope.shape().sample(32)[:, 1].max()) for rope in world.ropes.values()), default=0.0))
        if tick == second:
            before = _points(world)
    top = float(Camera(level.bounds, SCREEN).to_world((SCREEN[0] / 2, 0.0))[1])
    after = _points(world)
    drift = float(np.hypot(*(after - before).T).max()) if len(after) and len(after) == len(before) else math.inf
    return Settling(departures[0], departures[-1], max(heights), top, drift, _gap(level, world), snapped)


def settles(result: Settling | None, margin: float = 1.0) -> bool:
    """Whether a watched rope settled in time (back at rest, or still against a block), stayed on screen
    and was never reset; ``margin`` scales the rest tolerances (:data:`SETTLED`, :data:`STILL`)."""
    if result is None or result.highest >= result.screen_top or result.snapped:
        return False
    return result.last < margin * SETTLED or (result.drift < margin * STILL and result.gap < TOUCHING)


def loaded(result: Settling) -> bool:
    """Whether the rope left its rest shape by more than a few settle tolerances when let go: a settle
    test of a rope hardly moved would prove nothing."""
    return result.first > 5 * SETTLED
