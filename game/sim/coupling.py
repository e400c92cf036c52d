"""Coupling of super-circle ropes with pymunk bodies: the clamp and the hand.

Two joints tie a rope to the rigid world:

- :class:`AnchorPoint`, the clamp: the rope's start point and tangent angle are
  a point and an angle fixed in a body (static, kinematic or dynamic). Each
  substep it reads the clamp's position, angle, velocities and accelerations
  from the body, and predicts them at the substep's end (exactly for static
  and kinematic bodies, which pymunk moves at their velocity); for a dynamic
  body the rope's clamp reaction goes back onto the body (two-way coupling).
- :class:`TipLink`, the hand: a point constraint between the rope's tip and a
  point of a body. The rope engine solves it inside the rope's implicit step
  (:mod:`game.sim.rope_step`); the link keeps the constraint force found so
  far, which the next substep starts from.

Every substep reads every anchor twice (its predicted end, then where pymunk
put it): :func:`predicted_motions` and :func:`current_motions` make a clamp
from each body, in the same floating-point operations as Chipmunk's own
``cpBodyLocalToWorld`` and ``cpBodyGetVelocityAtWorldPoint`` (the same bits,
tested). The rope stepper makes its awake ropes' clamps through an
:class:`AnchorSet` (what never changes for its anchors found once, the
predicted clamps left one array): from :data:`BATCH_FROM` moving anchors on,
one call of ``pymunk.batch`` reads their bodies (:class:`BodyReader`; pinned
with pymunk: replays depend on its exact version) and numpy makes the clamps
(100 anchors: 250 us a substep against 575 asked one by one), in the same bits
as those functions (tested); fewer are asked one by one.

Vectors are numpy arrays of shape (2,), px and s.
"""

from __future__ import annotations

import functools
import itertools
import math
import operator
from typing import NamedTuple, Sequence

import numpy as np
import pymunk
import pymunk.batch


class ClampMotion(NamedTuple):
    """The clamp's motion at one instant (px, rad, s): nine floats.

    Every rope's clamp is made twice a substep, so it is a named tuple of
    plain floats (made at half a frozen dataclass's cost), and the vectors
    are made when asked.

    Attributes
    ----------
    x, y, angle, vx, vy, angular_velocity, ax, ay, angular_acceleration : float
    position, velocity, acceleration : ndarray (2,) (properties)
    """

    x: float
    y: float
    angle: float
    vx: float
    vy: float
    angular_velocity: float
    ax: float
    ay: float
    angular_acceleration: float

    @property
    def position(self) -> np.ndarray:
        return np.array((self.x, self.y))

    @property
    def velocity(self) -> np.ndarray:
        return np.array((self.vx, self.vy))

    @property
    def acceleration(self) -> np.ndarray:
        return np.array((self.ax, self.ay))

    @property
    def still(self) -> bool:
        """No velocity and no acceleration: a rope on it may sleep."""
        _, _, _, vx, vy, w, ax, ay, alpha = self
        return vx == 0.0 and vy == 0.0 and ax == 0.0 and ay == 0.0 and w == 0.0 and alpha == 0.0


def motion_rows(motions: Sequence[ClampMotion]) -> np.ndarray:
    """(R, 9) the fields of R clamp motions, a row each (read as one stream of floats: a third of the cost
    of ``np.array`` of the tuples)."""
    return np.fromiter(itertools.chain.from_iterable(motions), dtype=float, count=9 * len(motions)).reshape(-1, 9)


def _pair(v) -> tuple[float, float]:
    return float(v[0]), float(v[1])


def _vec(v) -> np.ndarray:
    return np.array(_pair(v))


#: the fields of one batched read, in this order per body: x, y, angle, vx, vy, angular velocity
_FIELDS = (pymunk.batch.BodyFields.BODY_ID | pymunk.batch.BodyFields.POSITION | pymunk.batch.BodyFields.ANGLE
           | pymunk.batch.BodyFields.VELOCITY | pymunk.batch.BodyFields.ANGULAR_VELOCITY)
#: from this many moving anchors on, one batched read of the space and numpy; below, each body is
#: asked and the same formulas run on floats (measured: the batch's fixed cost of some 40 numpy calls
#: equals about 16 anchors asked one by one)
BATCH_FROM = 16


class BodyReader:
    """The rows of K bodies in batched reads of a space: (K, 6) x, y, angle, vx, vy, angular velocity.

    The bodies' own numbers (``position``, ``angle``, ``velocity``, ``angular_velocity``), copied out of
    pymunk, without sorting every read: pymunk lists a space's bodies in an order that changes only when bodies are added or removed, fall
    asleep or wake, so where the K bodies are in that list is found again only when a read lists other
    ids than the last one did (the whole list compared, so the rows are always the bodies' own). The
    bodies' ids are asked then too: a copied body has another id (a copied world's reader finds its own).
    """

    def __init__(self, bodies: Sequence[pymunk.Body]):
        self.bodies = list(bodies)
        self._listed: bytes | None = None  # the last read's ids, as pymunk listed them
        self._at = np.zeros(0, dtype=np.intp)  # where the K bodies are in that list

    def read(self, space: pymunk.Space) -> np.ndarray:
        """(K, 6) the bodies' values now, in one call of ``pymunk.batch.get_space_bodies``; KeyError for a body
        not in ``space``."""
        buffer = pymunk.batch.Buffer()
        pymunk.batch.get_space_bodies(space, _FIELDS, buffer)
        listed = buffer.int_buf()[:]
        if listed != self._listed:
            ids = np.array([body.id for body in self.bodies], dtype=np.int64)
            self._at = _places(np.frombuffer(listed, dtype=np.int64), ids)
            self._listed = listed
        # taken out of the buffer's memory (a copy), which pymunk frees with it
        return np.frombuffer(buffer.float_buf(), dtype=float).reshape(-1, 6)[self._at]


def _places(listed: np.ndarray, ids: np.ndarray) -> np.ndarray:
    """(K,) where each of ``ids`` (K,) is in ``listed`` (L,) (distinct ids); KeyError for one not listed."""
    order = np.argsort(listed)
    at = np.searchsorted(listed, ids, sorter=order)
    if len(ids) and (not len(listed) or (listed[order.take(at, mode="clip")] != ids).any()):
        raise KeyError("a body was not read: it is not in the space")
    return order[at]


def _body_state(body: pymunk.Body) -> tuple:
    """(x, y, angle, vx, vy, angular velocity) of one body: the numbers of a :class:`BodyReader` row."""
    (x, y), (vx, vy) = body.position, body.velocity
    return x, y, body.angle, vx, vy, body.angular_velocity


def _ahead(state, constants, trig, h: float) -> tuple:
    """The clamp ``h`` s ahead, the body moving at its velocity: (x, y, angle, vx, vy, w).

    ``state`` and ``constants`` (see :meth:`AnchorPoint.frame`) are floats or arrays, ``trig``
    ``math`` or ``numpy``: the same operations either way.
    """
    x0, y0, a0, bvx, bvy, omega = state
    lx, ly, local_angle, gx, gy = constants
    angle = a0 + omega * h
    px, py = x0 + bvx * h, y0 + bvy * h
    c, s = trig.cos(angle), trig.sin(angle)
    x, y = px + c * lx - s * ly, py + s * lx + c * ly
    cx, cy = px + c * gx - s * gy, py + s * gx + c * gy
    return x, y, angle + local_angle, bvx - omega * (y - cy), bvy + omega * (x - cx), omega


def _now(state, constants, trig) -> tuple:
    """The clamp now, as Chipmunk computes a point of a body and its velocity: (x, y, angle, vx, vy, w).

    ``cpBodyLocalToWorld`` is the body's transform, ``(cos a lx + (-sin a) ly + x, sin a lx + cos a ly + y)``
    with ``(x, y)`` the body's position; ``cpBodyGetVelocityAtWorldPoint`` adds ``perp(r) w`` to the
    body's velocity, ``r`` from the centre of gravity (through the same transform) to the point.
    Floats or arrays, as :func:`_ahead`.
    """
    x0, y0, a0, bvx, bvy, omega = state
    lx, ly, local_angle, gx, gy = constants
    c, s = trig.cos(a0), trig.sin(a0)
    x, y = c * lx + (-s) * ly + x0, s * lx + c * ly + y0
    rx, ry = x - (c * gx + (-s) * gy + x0), y - (s * gx + c * gy + y0)
    return x, y, a0 + local_angle, bvx + (-ry) * omega, bvy + rx * omega, omega


#: the last velocities of an anchor that has none yet (its first motion has no acceleration)
_NO_VELOCITY = (math.nan, math.nan, math.nan)


def _float_rows(anchors: Sequence["AnchorPoint"], formula, h: float) -> list[tuple]:
    """``formula`` (``_ahead`` or ``_now``) for each anchor's body asked alone, in floats, with the accelerations
    from its last motion: a 9-tuple (the fields of :class:`ClampMotion`) per anchor."""
    rows = []
    for anchor in anchors:
        columns = formula(_body_state(anchor.body), anchor.frame(), math)
        last = anchor.last
        rows.append((*columns, *(
            (0.0, 0.0, 0.0) if last is None else
            ((columns[3] - last[3]) / h, (columns[4] - last[4]) / h, (columns[5] - last[5]) / h))))
    return rows


def _batched_rows(state: np.ndarray, constants: np.ndarray, last: np.ndarray, formula, h: float) -> np.ndarray:
    """(M, 9) ``formula`` for M anchors in numpy, the fields of :class:`ClampMotion` per row.

    ``state`` (6, M) their bodies' rows of a :class:`BodyReader`, transposed; ``constants`` (5, M) their
    frames (:meth:`AnchorPoint.frame`); ``last`` (M, 3) the velocities of their last motions, NaN where
    there is none (no acceleration then).
    """
    columns = formula(state, constants, np)
    rates = np.array(columns[3:6]).T
    # no last motion: no acceleration
    last = np.where(np.isnan(last), rates, last)
    return np.array((*columns, *((rates - last) / h).T)).T


def _clamps(anchors: Sequence["AnchorPoint"], formula, h: float) -> list[ClampMotion]:
    """``formula`` (``_ahead`` or ``_now``) for every anchor's body asked alone, with the accelerations from its
    last motion (:class:`AnchorSet` makes the same bits for many anchors from one read)."""
    return list(map(ClampMotion._make, _float_rows(anchors, formula, h)))


def predicted_motions(anchors: Sequence["AnchorPoint"], h: float) -> list[ClampMotion]:
    """Each anchor's clamp ``h`` s from now, its body moving at its velocity (pymunk's position update).

    A static anchor's motion is the one it always has (the same object, so
    that a rope on it sees a clamp that did not move); the others from their bodies, one by one.
    """
    result = [anchor.motion(h) if anchor.static else None for anchor in anchors]
    moving = [k for k, anchor in enumerate(anchors) if not anchor.static]
    if moving:
        movers = [anchors[k] for k in moving]
        # an anchor never read starts its accelerations from where it is now
        current_motions([anchor for anchor in movers if anchor.last is None], h)
        for k, motion in zip(moving, _clamps(movers, functools.partial(_ahead, h=h), h)):
            result[k] = motion
    return result


def current_motions(anchors: Sequence["AnchorPoint"], h: float) -> list[ClampMotion]:
    """Each anchor's clamp now (``h``: the substep just taken, for the accelerations), from each body; a
    static anchor's is read once."""
    moving = [k for k, anchor in enumerate(anchors) if not anchor.static or anchor.last is None]
    result = [anchor.last for anchor in anchors]
    if moving:
        movers = [anchors[k] for k in moving]
        for k, motion in zip(moving, _clamps(movers, _now, h)):
            anchors[k].last = result[k] = motion
    return result


class AnchorPoint:
    """A clamp fixed in a body: ``local_point`` (px, body frame) and ``local_angle`` (rad).

    Accelerations are the change of the clamp's velocity over the last
    substep (exact for the piecewise-constant velocities pymunk integrates).

    Attributes
    ----------
    static, dynamic : bool, the body's type (read once: a body carrying an anchor
        keeps its type, and every rope asks every substep)
    last : ClampMotion or None, the clamp's motion when last read (None before the first read)
    """

    def __init__(self, body: pymunk.Body, local_point, local_angle: float):
        self.body = body
        self.local_point = (float(local_point[0]), float(local_point[1]))
        self.local_angle = float(local_angle)
        self.static = body.body_type == pymunk.Body.STATIC
        self.dynamic = body.body_type == pymunk.Body.DYNAMIC
        # a dynamic body's centre of gravity moves with the shapes given to it: read in frame()
        self._frame = None if self.dynamic else (*self.local_point, self.local_angle, *_pair(body.center_of_gravity))
        self.last: ClampMotion | None = None  # the clamp when last read (the accelerations' start)

    @classmethod
    def at_world(cls, body: pymunk.Body, point, angle: float) -> "AnchorPoint":
        """The anchor at world ``point`` and world clamp ``angle``, fixed in ``body`` from now on."""
        local = body.world_to_local((float(point[0]), float(point[1])))
        return cls(body, (local.x, local.y), float(angle) - body.angle)

    def frame(self) -> tuple:
        """(lx, ly, local angle, cog x, cog y): the anchor in its body and the body's centre of gravity (px, rad)."""
        if self._frame is not None:
            return self._frame
        return (*self.local_point, self.local_angle, *_pair(self.body.center_of_gravity))

    def motion(self, h: float) -> ClampMotion:
        """The clamp's motion now; ``h`` is the substep just taken (for the accelerations)."""
        return current_motions([self], h)[0]

    def apply_reaction(self, force, torque: float) -> None:
        """Apply the rope's pull on the clamp (force px*mass/s^2 at the clamp, torque) to a dynamic body."""
        if not self.dynamic:
            return
        point = self.body.local_to_world(self.local_point)
        self.body.apply_force_at_world_point((float(force[0]), float(force[1])), point)
        self.body.torque += float(torque)


class AnchorSet:
    """R anchors whose clamps are made together every substep: a rope stepper's awake ropes', in order.

    What does not change while the anchors are the same objects is found once: which of them move,
    their bodies' ids and, unless one is on a dynamic body (whose centre of gravity moves with its
    shapes), their frames. The clamps have the bits :func:`predicted_motions` and
    :func:`current_motions` give them (tested), from one array of the anchors' last motions instead of a
    look at each, and a prediction is left an array (R, 9) rather than made into R :class:`ClampMotion`.

    Parameters
    ----------
    anchors : sequence of R AnchorPoint

    Attributes
    ----------
    anchors : tuple of the R anchors; bodies : list of their R bodies
    """

    def __init__(self, anchors: Sequence["AnchorPoint"]):
        self.anchors = tuple(anchors)
        self.bodies = [anchor.body for anchor in self.anchors]
        self._moving = [k for k, anchor in enumerate(self.anchors) if not anchor.static]
        self._movers = [self.anchors[k] for k in self._moving]
        self._reader = BodyReader([anchor.body for anchor in self._movers])
        self._dynamic = [k for k, anchor in enumerate(self.anchors) if anchor.dynamic]
        self._frames = None if self._dynamic else self._read_frames()

    def _read_frames(self) -> np.ndarray:
        """(5, M) the moving anchors' frames (:meth:`AnchorPoint.frame`)."""
        return np.array([anchor.frame() for anchor in self._movers], dtype=float).reshape(-1, 5).T

    @property
    def dynamic(self) -> list[int]:
        """The indices of the anchors on dynamic bodies."""
        return self._dynamic

    def same(self, anchors: Sequence["AnchorPoint"]) -> bool:
        """``anchors`` are this set's anchors: the same objects in the same order."""
        return len(anchors) == len(self.anchors) and all(map(operator.is_, anchors, self.anchors))

    def read(self, space: pymunk.Space) -> np.ndarray | None:
        """(M, 6) the moving anchors' bodies (:class:`BodyReader`) read at once when :data:`BATCH_FROM` or more
        anchors move, else None (each body is then asked)."""
        return self._reader.read(space) if len(self._movers) >= BATCH_FROM else None

    def last(self, h: float) -> list[ClampMotion]:
        """Each anchor's last motion; an anchor never read is read now (``h``: as :meth:`AnchorPoint.motion`)."""
        current_motions([anchor for anchor in self.anchors if anchor.last is None], h)
        return [anchor.last for anchor in self.anchors]

    def _rows(self, last: np.ndarray, bodies: np.ndarray | None, formula, h: float) -> list | np.ndarray:
        """``formula`` for the moving anchors: M rows of :class:`ClampMotion` fields, ``last`` (R, 9) the anchors'
        last motions, ``bodies`` from :meth:`read`."""
        if bodies is None:
            return _float_rows(self._movers, formula, h)
        frames = self._read_frames() if self._frames is None else self._frames
        return _batched_rows(bodies.T, frames, last[self._moving, 3:6], formula, h)

    def predicted(self, last: np.ndarray, h: float, bodies: np.ndarray | None) -> np.ndarray:
        """(R, 9) every clamp ``h`` s from now, as :func:`predicted_motions`: ``last`` (R, 9) the anchors' last
        motions (:meth:`last`), itself when no anchor moves; ``bodies`` from :meth:`read`, before the step."""
        if not self._movers:
            return last
        if bodies is None:
            rows = predicted_motions(self._movers, h)
        else:
            rows = self._rows(last, bodies, functools.partial(_ahead, h=h), h)
        if len(self._movers) == len(self.anchors):
            return np.asarray(rows, dtype=float)
        values = np.array(last, dtype=float)  # a static anchor's clamp ends where it starts
        values[self._moving] = rows
        return values

    def current(self, last: np.ndarray, h: float, bodies: np.ndarray | None) -> tuple[list[ClampMotion], np.ndarray | None]:
        """Every clamp now, as :func:`current_motions` (each moving anchor's ``last`` set to it): ``last`` (R, 9)
        the anchors' last motions, ``h`` the substep just taken, ``bodies`` from :meth:`read`, after the step.

        Returns the R motions, and their fields (R, 9) when they were made in one array (every anchor
        moving, read at once; else None).
        """
        if not self._movers:
            return [anchor.last for anchor in self.anchors], None
        rows = self._rows(last, bodies, _now, h)
        made = list(map(ClampMotion._make, rows if bodies is None else rows.tolist()))
        for anchor, motion in zip(self._movers, made):
            anchor.last = motion
        if len(made) < len(self.anchors):
            return [anchor.last for anchor in self.anchors], None
        return made, None if bodies is None else rows


def hand_coupling(hands: list[tuple[pymunk.Body, np.ndarray]]) -> np.ndarray:
    """(H, H, 2, 2) the bodies' inverse effective masses between H hands (body, world point).

    Block (a, b) is the change of hand a's velocity per unit impulse at hand
    b: zero for hands on different bodies or on a static or kinematic body.
    """
    count = len(hands)
    coupling = np.zeros((count, count, 2, 2))
    for a, (body_a, point_a) in enumerate(hands):
        if body_a.body_type != pymunk.Body.DYNAMIC:
            continue
        inverse_mass, moment = 1.0 / body_a.mass, body_a.moment
        spins = math.isfinite(moment)
        if spins:
            centre = body_a.local_to_world(body_a.center_of_gravity)
            ra = (float(point_a[0]) - centre.x, float(point_a[1]) - centre.y)
        for b, (body_b, point_b) in enumerate(hands):
            if body_b is not body_a:
                continue
            if spins:
                # v_a += (omega x r_a), omega = (r_b x P) / I (in floats: a few numbers per hand)
                rb = (float(point_b[0]) - centre.x, float(point_b[1]) - centre.y)
                coupling[a, b] = (
                    (inverse_mass + ra[1] * rb[1] / moment, 0.0 + -ra[1] * rb[0] / moment),
                    (0.0 + -ra[0] * rb[1] / moment, inverse_mass + ra[0] * rb[0] / moment),
                )
            else:
                coupling[a, b, 0, 0] = coupling[a, b, 1, 1] = inverse_mass
    return coupling


class TipLink:
    """The rope's tip held at ``local_point`` (px, body frame) of ``body``.

    Attributes
    ----------
    force : (2,) the constraint force on the rope's tip found so far (the
        body feels minus it), the start of the next substep's solve
    """

    def __init__(self, rope, body: pymunk.Body, local_point):
        self.rope = rope
        self.body = body
        self.local_point = (float(local_point[0]), float(local_point[1]))
        self.force = np.zeros(2)

    def hand(self) -> np.ndarray:
        """World position of the held point (px)."""
        return _vec(self.body.local_to_world(self.local_point))

    def hand_velocity(self) -> np.ndarray:
        """Velocity of the held point (px/s)."""
        return _vec(self.body.velocity_at_world_point(self.body.local_to_world(self.local_point)))

    def error(self) -> float:
        """Distance between the rope's tip and the hand (px)."""
        return float(np.linalg.norm(self.rope.tip_position() - self.hand()))

    def release(self) -> None:
        """The hand lets go: no force on the rope any more."""
        self.force = np.zeros(2)
