"""The broad phase of rope contact: which of a pymunk space's shapes each rope may reach in a step.

The solver takes obstacles as arrays (:class:`game.solver.dynamics.contact.Obstacles`);
this module finds them with pymunk's bounding-box queries and turns the shapes
into convex polygons: a polygon grown by its rounding radius (sharp corners), a
segment as the rectangle of its thickness, a circle as the regular
:data:`CIRCLE_SIDES`-gon around it. A rope's reach is the box of everything within
its length (and a step's travel) of its clamp; where that meets a shape, the box
of its element ends grown by half its longest element, its capsule radius and
the step's travel. First one query of the box around every rope's reach: ropes
far from every shape cost that one query and no engine work.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np
import pymunk

from game.solver.dynamics import contact as rope_contact
from game.solver.dynamics.model import frozen
from game.solver.errors import SolverInputError

ROPE_RADII = (4.5, 1.5)
"""px: a level rope's capsule radius against the blocks at its clamp and at its tip, linear in arc
length between: the drawn strip's half widths (it tapers from 9 to 3 px)."""

STRAND_RADII = (3.5, 1.25)
"""px: a sandbox strand's capsule radius at its clamp and at its tip (the sandbox draws it 7 to 2.5 px wide)."""

HAIR_RADII = (1.6, 0.45)
"""px: the same for a strand on a head, hair (drawn 3.2 to 0.9 px wide): the samples are then as
fine as :data:`game.solver.dynamics.contact.MIN_SPACING` allows."""

BODY_SPEED = 3000.0
"""px/s: the fastest a body may close on a rope, for the broad phase's boxes."""

GRAVITY_BOUND = 10_000.0
"""px/s^2: more than any level's gravity (the broad phase's boxes grow by what it adds in a step)."""

WAKE_SPEED = 1.0
"""px/s: a dynamic body moving slower than this (its centre, and its spin times its size) does not
wake a sleeping rope near it: a body resting on a block jitters by less."""

CIRCLE_SIDES = 16
"""Sides of the polygon a circle becomes (around it: the rope never enters the circle)."""

_NONE = np.zeros(0, dtype=int)


class Reaches(NamedTuple):
    """R ropes for the broad phase.

    Attributes
    ----------
    lengths, curvatures, rates : sequences of R (N_i,) arrays: elements (px), curvatures (1/px), rates (1/(px s))
    position : (R, 2) the clamps at the step's end (px); angle : (R,) rad
    velocity : (R, 2) the clamps' velocities (px/s); spin : (R,) their angular velocities (rad/s)
    bodies : sequence of R pymunk bodies (or None) the ropes are clamped to (never touched)
    active : (R,) bool, the ropes looked at (awake, free)
    """

    lengths: Sequence
    curvatures: Sequence
    rates: Sequence
    position: np.ndarray
    angle: np.ndarray
    velocity: np.ndarray
    spin: np.ndarray
    bodies: Sequence
    active: np.ndarray


def polygon(shape: pymunk.Shape) -> list | None:
    """The world vertices of the convex polygon standing for ``shape``, or None for a shape ropes ignore."""
    body = shape.body
    if isinstance(shape, pymunk.Poly):
        vertices = np.array([tuple(body.local_to_world(v)) for v in shape.get_vertices()])
        return [tuple(v) for v in _grow(vertices, shape.radius)] if shape.radius > 0.0 else [tuple(v) for v in vertices]
    if isinstance(shape, pymunk.Segment):
        a, b = body.local_to_world(shape.a), body.local_to_world(shape.b)
        d = b - a
        if d.length == 0.0:
            return None
        n = d.perpendicular_normal() * shape.radius
        return [tuple(a - n), tuple(b - n), tuple(b + n), tuple(a + n)]
    if isinstance(shape, pymunk.Circle):
        centre = body.local_to_world(shape.offset)
        r = shape.radius / math.cos(math.pi / CIRCLE_SIDES)
        return [(centre.x + r * math.cos(2.0 * math.pi * k / CIRCLE_SIDES), centre.y + r * math.sin(2.0 * math.pi * k / CIRCLE_SIDES))
                for k in range(CIRCLE_SIDES)]
    return None


def _grow(vertices: np.ndarray, radius: float) -> np.ndarray:
    """A convex polygon's vertices (V, 2) moved out so that every edge moves out by ``radius`` (a rounded
    pymunk polygon's corners become sharp ones just outside them)."""
    x, y = vertices[:, 0], vertices[:, 1]
    area = float((x * np.roll(y, -1) - np.roll(x, -1) * y).sum())
    edge = np.roll(vertices, -1, axis=0) - vertices
    normal = np.stack((edge[:, 1], -edge[:, 0]), axis=1) / np.hypot(edge[:, 0], edge[:, 1])[:, None]
    normal = normal if area > 0.0 else -normal  # outward for either orientation
    before = np.roll(normal, 1, axis=0)  # the edge ending at each vertex
    bisector = before + normal
    # the vertex moves along the bisector until both edges are ``radius`` further out
    return vertices + radius * bisector / (1.0 + (before * normal).sum(axis=1))[:, None]


def obstacles_of(shapes: Sequence[pymunk.Shape], polygons: Sequence | None = None) -> rope_contact.Obstacles:
    """The solver's obstacles of pymunk shapes (:func:`polygon` unless ``polygons`` are given, friction, the
    bodies' motion and inverse masses)."""
    polygons = [polygon(shape) for shape in shapes] if polygons is None else list(polygons)
    friction, velocity, spin, centre, inverse_mass, inverse_moment, bodies = [], [], [], [], [], [], []
    order: dict = {}
    for shape in shapes:
        body = shape.body
        friction.append(shape.friction)
        velocity.append(tuple(body.velocity))
        spin.append(body.angular_velocity)
        centre.append(tuple(body.local_to_world(body.center_of_gravity)))
        dynamic = body.body_type == pymunk.Body.DYNAMIC
        inverse_mass.append(1.0 / body.mass if dynamic else 0.0)
        inverse_moment.append(1.0 / body.moment if dynamic and math.isfinite(body.moment) else 0.0)
        bodies.append(order.setdefault(id(body), len(order)) if dynamic else -1)
    return rope_contact.Obstacles.of(
        polygons, friction, velocity=velocity, angular_velocity=spin, centre=centre,
        inverse_mass=inverse_mass, inverse_moment=inverse_moment, body=bodies,
    )


class Broadphase:
    """Finds the obstacles near ropes in a space (see the module docstring).

    Parameters
    ----------
    exclude : int, collision categories ropes never touch
    radius : the ropes' capsule radius (px): one, or (at the clamp, at the tip)
        (:func:`game.solver.dynamics.contact.radii`); ``radius`` keeps the largest, the boxes' growth
    fixed : shapes that never move (a level's blocks): their obstacles are made once, here;
        ``(shape, vertices)`` gives such a shape another polygon (a thin floor segment as a
        thick slab, so that nothing passes through it in a long step)
    """

    def __init__(self, *, exclude: int = 0, radius=STRAND_RADII, fixed: Sequence = ()):
        self.radii = rope_contact.radii(radius)
        self.radius = max(self.radii)
        if not (math.isfinite(self.radius) and min(self.radii) > 0.0):
            raise SolverInputError("rope radii must be finite and > 0")
        self._tiled: dict = {}
        self._filter = pymunk.ShapeFilter(mask=pymunk.ShapeFilter.ALL_MASKS() ^ exclude)
        pairs = [item if isinstance(item, tuple) else (item, polygon(item)) for item in fixed]
        pairs = [(shape, vertices) for shape, vertices in pairs if vertices is not None]
        self._fixed = tuple(shape for shape, _ in pairs)
        self._fixed_index = {id(shape): k for k, shape in enumerate(self._fixed)}
        self._fixed_obstacles = obstacles_of(self._fixed, [v for _, v in pairs]) if pairs else None
        # a fixed shape's box never changes: read once, not in every step's filter
        self._fixed_boxes = {id(shape): _box(shape.cache_bb()) for shape in self._fixed}

    def gather(self, space: pymunk.Space, ropes: Reaches, h: float) -> tuple:
        """(Contacts or None, the shapes of its obstacles) for ``ropes`` over a step of ``h`` s."""
        count = len(ropes.lengths)
        if not count or not ropes.active.any():
            return None, ()
        sizes = [len(lengths) for lengths in ropes.lengths]
        flat = np.concatenate(ropes.lengths)
        starts = np.cumsum([0] + sizes[:-1])
        totals = np.add.reduceat(flat, starts)
        turning = np.add.reduceat(np.abs(flat * np.concatenate(ropes.rates)), starts)
        position = ropes.position
        # every point moves slower than L sum |l q'| relative to the clamp
        speed = totals * (turning + np.abs(ropes.spin)) + np.hypot(ropes.velocity[:, 0], ropes.velocity[:, 1]) + BODY_SPEED
        reaches = totals + 2.0 * h * (speed + h * GRAVITY_BOUND) + 1.0 + self.radius
        low, high = (position - reaches[:, None]).min(axis=0), (position + reaches[:, None]).max(axis=0)
        # each shape's polygon made once per step: the filter below and the obstacles share it
        fixed = self._fixed_boxes
        outlines = {
            id(shape): (shape, outline)
            for shape in space.bb_query(pymunk.BB(float(low[0]), float(low[1]), float(high[0]), float(high[1])), self._filter)
            if (outline := None if id(shape) in fixed else polygon(shape)) is not None or id(shape) in fixed
        }
        around = [shape for shape, _ in outlines.values()]
        if not around:
            return None, ()  # nothing near any rope: one query in all
        # every candidate shape's box grown by what its body travels in 2 h, against every rope's box
        boxes = np.array([fixed.get(id(shape)) or _grown(shape, h) for shape in around])  # (S, 4) left, bottom, right, top
        bodies: dict = {}
        shape_body = np.array([bodies.setdefault(id(shape.body), len(bodies)) for shape in around])
        # a rope does not touch the body it is clamped to, unless that is the space's static body, which
        # every block shares (a clamp on it touches the blocks: only its first radius is left out)
        rope_body = np.array([-1 if body is None or body.body_type == pymunk.Body.STATIC else bodies.get(id(body), -1)
                              for body in ropes.bodies])
        active = ropes.active
        own = (reaches - 2.0 * h * BODY_SPEED)[:, None]  # the ropes' reach without the bodies' travel
        meets = boxes_meeting(np.concatenate((position - own, position + own), axis=1), boxes)
        meets &= (shape_body[None, :] != rope_body[:, None]) & active[:, None]
        # the ropes left: the box of their element ends, in one batch per N
        left = np.flatnonzero(meets.any(axis=1))
        fine = np.zeros_like(meets)
        for n in sorted({sizes[k] for k in left.tolist()}):
            group = [k for k in left.tolist() if sizes[k] == n]
            lengths = np.array([ropes.lengths[k] for k in group])
            ends = rope_contact.joints(lengths, np.array([ropes.curvatures[k] for k in group]), position[group], ropes.angle[group])
            grow = (own[group, 0] - totals[group] + 0.5 * lengths.max(axis=1))[:, None]
            fine[group] = meets[group] & boxes_meeting(np.concatenate((ends.min(axis=1) - grow, ends.max(axis=1) + grow), axis=1), boxes)
        # shape -> obstacle index: the fixed shapes first, then others in the query's order (deterministic)
        found = dict(self._fixed_index)
        shapes, near = list(self._fixed), []
        for k in range(count):
            mine = []
            for j in np.flatnonzero(fine[k]).tolist():
                key = id(around[j])
                if key not in found:
                    found[key] = len(shapes)
                    shapes.append(around[j])
                mine.append(found[key])
            near.append(np.array(sorted(mine), dtype=int) if mine else _NONE)
        touched = bool(fine.any())
        if not touched:
            return None, ()
        if len(shapes) == len(self._fixed):
            obstacles = self._fixed_obstacles
        else:
            fixed = self._fixed_obstacles
            fixed_polygons = [] if fixed is None else [fixed.vertices[k, : fixed.count[k]] for k in range(len(fixed))]
            obstacles = obstacles_of(shapes, fixed_polygons + [outlines[id(shape)][1] for shape in shapes[len(self._fixed):]])
        # built here from checked parts (the radii once, the indices from the query): Contacts.of's checks cost more
        return rope_contact.Contacts(obstacles, self._radii(count), tuple(near)), tuple(shapes)

    def _radii(self, count: int) -> np.ndarray:
        """(count, 2) the ropes' radii, read-only, made once per count."""
        radii = self._tiled.get(count)
        if radii is None:
            radii = self._tiled[count] = frozen(np.tile(self.radii, (count, 1)))
        return radii


def _box(bb: pymunk.BB) -> tuple:
    return bb.left, bb.bottom, bb.right, bb.top


def _grown(shape: pymunk.Shape, h: float) -> tuple:
    """``shape``'s bounding box (left, bottom, right, top) grown by what its body can travel in ``2 h``."""
    bb, body = shape.bb, shape.body
    spread = 2.0 * h * (body.velocity.length + abs(body.angular_velocity) * math.hypot(bb.right - bb.left, bb.top - bb.bottom))
    return bb.left - spread, bb.bottom - spread, bb.right + spread, bb.top + spread


class MovingShapes(NamedTuple):
    r"""The shapes ropes touch whose bodies move (:func:`moving_shapes`): S of them.

    Attributes
    ----------
    shapes : list of S pymunk shapes; outlines : the polygon of each (:func:`polygon`)
    boxes : (S, 4) their boxes (left, bottom, right, top) grown by their travel in ``2 h``
    owner : (S,) int, the index of each one's body in the bodies asked about
    """

    shapes: list
    outlines: list
    boxes: np.ndarray
    owner: np.ndarray


def moving_shapes(bodies: Sequence, still_speed: float, h: float) -> MovingShapes:
    """The shapes of ``bodies`` (None for none) that move faster than ``still_speed`` (px/s at their
    farthest corner) over a step of ``h`` s."""
    shapes, outlines, boxes, owner = [], [], [], []
    for k, body in enumerate(bodies):
        if body is None:
            continue
        for shape in body.shapes:
            bb = shape.bb
            fast = body.velocity.length + abs(body.angular_velocity) * math.hypot(bb.right - bb.left, bb.top - bb.bottom)
            if fast > still_speed and (outline := polygon(shape)) is not None:
                shapes.append(shape)
                outlines.append(outline)
                boxes.append(_grown(shape, h))
                owner.append(k)
    return MovingShapes(shapes, outlines, np.array(boxes).reshape(-1, 4), np.array(owner, dtype=int))


def boxes_meeting(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(A, B) bool: boxes ``a`` (A, 4) meet boxes ``b`` (B, 4) (left, bottom, right, top)."""
    return ((a[:, None, 0] <= b[None, :, 2]) & (b[None, :, 0] <= a[:, None, 2])
            & (a[:, None, 1] <= b[None, :, 3]) & (b[None, :, 1] <= a[:, None, 3]))


def push_bodies(shapes: Sequence[pymunk.Shape], impulses: rope_contact.ContactImpulses) -> None:
    """Each dynamic body a rope touched takes minus the contact's impulse, at the contact."""
    for obstacle, point, impulse in zip(impulses.obstacle.tolist(), impulses.point.tolist(), impulses.impulse.tolist()):
        body = shapes[obstacle].body
        if body.body_type == pymunk.Body.DYNAMIC:
            body.apply_impulse_at_world_point((-impulse[0], -impulse[1]), tuple(point))


def woken(space: pymunk.Space, ropes: Sequence, exclude: int, radius: float, h: float) -> list[bool]:
    """Which of the sleeping ``ropes`` (:class:`game.sim.rope.Rope`) a moving dynamic body may touch in a step.

    A sleeping rope is not stepped, so it would not see a body coming at it. The shapes of the
    space's awake dynamic bodies that move (:data:`WAKE_SPEED`) and that ropes touch (not of the
    ``exclude`` categories) are found first, once: in a level with no such body (every shipped
    one: blocks are static, the character is excluded) that is all waking costs. A rope whose
    box of element ends (grown by half its longest element and ``radius``) meets one of their
    boxes, grown by what its body travels in two steps, wakes (not by its own body).
    """
    shapes = []
    for body in space.bodies:
        if body.body_type != pymunk.Body.DYNAMIC or body.is_sleeping:
            continue
        for shape in body.shapes:
            if not shape.filter.categories & ~exclude or not shape.filter.mask:
                continue
            size = math.hypot(shape.bb.right - shape.bb.left, shape.bb.top - shape.bb.bottom)
            if body.velocity.length + abs(body.angular_velocity) * size >= WAKE_SPEED:
                shapes.append((body, _grown(shape, h)))
    if not shapes:
        return [False] * len(ropes)
    result = []
    for rope in ropes:
        lengths = rope.model.lengths[0]
        motion = rope.motion
        ends = rope_contact.joints(lengths, rope.state.curvatures[0], np.asarray(motion.position, dtype=float),
                                   float(motion.angle))
        grow = 0.5 * float(lengths.max()) + radius
        low, high = ends.min(axis=0) - grow, ends.max(axis=0) + grow
        own = rope.clamp.body
        result.append(any(
            body is not own and left <= high[0] and low[0] <= right and bottom <= high[1] and low[1] <= top
            for body, (left, bottom, right, top) in shapes
        ))
    return result
