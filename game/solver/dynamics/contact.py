"""Rope contact: ropes against convex obstacles, unilateral with Coulomb friction, inside the implicit step.

A rope is a capsule around its centreline whose radius ``r`` may taper linearly
along the arc, from the clamp to the tip (:func:`radii`), as the rope is drawn. An obstacle is a
convex polygon (:class:`Obstacles`, arrays only: the solver never sees
pymunk) that may move and, for a dynamic body, take impulses.

One contact step of a rope (:func:`contact_step`), in the engine's linearly
implicit Euler step ``A q'_1 = b``:

1. **Points.** The centreline is sampled every :data:`SAMPLE_SPACING` radii
   of arc (the element's least radius; each element at least twice, the tip
   included), from one clamp radius off the clamp on (:func:`contact_samples`);
   each sample's signed distance to every candidate obstacle (exact for a convex
   polygon: the deepest face inside, the nearest edge point outside) less the
   radius there is its
   gap ``g``. Samples closer than a speculative margin (what the rope and the
   obstacle can travel in the step, :func:`speculative_margin`) are
   candidates; of those, per element and obstacle, the sample of least gap
   and the element's end samples where they are a local minimum are
   contacts (a flat run of an element needs no more: its neighbours have
   their own), refined between their neighbouring samples by a parabola.
2. **Rows.** Each contact ``c`` has the point Jacobian ``J_c = d x(s_c)/d q``
   (:func:`point_jacobians`) and a frame (normal ``n`` out of the obstacle,
   tangent ``t``). With ``Y = A^-1 J^T`` (one solve with 2C columns) the
   Delassus matrix is ``D = J A^-1 J^T + W``, ``W`` the dynamic bodies'
   inverse effective masses between the contacts.
3. **Complementarity.** The gap at the step's end, to first order,
   ``g + h n.(J q'_1 - u_obstacle)``, must be >= 0, the normal impulse >= 0
   and zero where the gap opens, and the tangential impulse within
   ``mu`` times the normal one (Coulomb, ``mu`` the obstacle's friction),
   opposing the slip. Solved by projected Gauss-Seidel over 2 x 2 contact
   blocks (:func:`solve_contacts`). The contact is speculative and
   perfectly inelastic: a point that arrives ends the step touching, with no
   bounce, so nothing tunnels that the margin saw coming, however fast.
4. **Position level.** The new shape ``q0 + h q'_1`` is checked at every
   sample: where the linearization left a point deeper than
   :data:`DEPTH_TOLERANCE` (a long lever turning), the rows are made again
   at the new shape and the normal impulses needed to lift it are added
   (up to :data:`CORRECTIONS` times).
5. **Already inside.** A sample that starts the step inside (a rope drawn
   through a block, a body pushed into it) may end it as deep less
   :data:`RECOVERY` ``h`` (and its clamp's travel): it is lifted out at that
   speed, not thrown out in one step; each sample has its own floor. Where
   the rope cannot lift a point at all (its clamp holds it inside), the normal
   impulse is bounded (:data:`IMPULSE_SPEED`), and the position-level passes
   only keep such a point from ending deeper than it started.

The step is stateless like the engine's: nothing is warm-started.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

from ..errors import SolverInputError
from ..special import sinc
from . import small_linalg
from .model import Clamp, RopeModel, RopeState, frozen

SAMPLE_SPACING = 1.0
"""Arc length between centreline samples, in rope radii: a sharp corner between two samples pokes
into the capsule by at most ``r (1 - sqrt(1 - spacing^2 / 4))`` (0.13 r) before refinement."""

MIN_SPACING = 1.0
"""px: the finest sampling, whatever the radius."""

DEPTH_TOLERANCE = 0.25
"""px: a sample deeper than this after the step makes a correction pass."""

CORRECTIONS = 3
"""Position-level correction passes at most."""

RECOVERY = 60.0
"""px/s: a rope that starts a step deeper than ``RECOVERY h`` inside (drawn through a block, or a
block moved into it) is lifted out at this speed, not in one step (which would throw it)."""

IMPULSE_SPEED = 5000.0
"""px/s: no contact's normal impulse in one step exceeds the rope's mass times this (where the rope
cannot lift a point, one its clamp holds inside a block, its impulse stays bounded)."""

ITERATIONS = 60
"""Projected Gauss-Seidel sweeps at most."""

CONVERGED = 1e-4
"""px/s: a sweep that corrects no row's velocity by more than this ends the iteration."""

SERIES_BELOW = 0.25
"""|phi / 2| below which the arc integrals use a power series (the closed form cancels)."""


@dataclass(frozen=True, eq=False)
class Obstacles:
    """K convex polygons the ropes touch, at the step's end, and how they move.

    Attributes
    ----------
    vertices : (K, V, 2) counter-clockwise vertices (px), padded (``count`` real ones)
    count : (K,) int, vertices of each polygon (>= 3)
    friction : (K,) Coulomb coefficient with the rope, >= 0
    velocity : (K, 2) linear velocity of each polygon's body at the step's end (px/s)
    angular_velocity : (K,) its angular velocity (rad/s)
    centre : (K, 2) its body's centre of mass (px)
    inverse_mass : (K,) 1/mass of a dynamic body, 0 for static and kinematic ones
    inverse_moment : (K,) 1/moment of inertia, 0 likewise
    body : (K,) int, the body of each polygon (polygons of one body couple), -1 for none
    """

    vertices: np.ndarray
    count: np.ndarray
    friction: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    centre: np.ndarray
    inverse_mass: np.ndarray
    inverse_moment: np.ndarray
    body: np.ndarray

    @classmethod
    def of(cls, polygons: Any, friction: Any, *, velocity: Any = None, angular_velocity: Any = None,
           centre: Any = None, inverse_mass: Any = None, inverse_moment: Any = None, body: Any = None) -> "Obstacles":
        """Obstacles from a list of K polygons (each (V_k, 2), any orientation, convex) and their friction (K,)."""
        polygons = [np.array(p, dtype=float).reshape(-1, 2) for p in polygons]
        k = len(polygons)
        if any(len(p) < 3 for p in polygons):
            raise SolverInputError("an obstacle needs at least 3 vertices")
        width = max((len(p) for p in polygons), default=3)
        vertices = np.zeros((k, width, 2))
        for i, p in enumerate(polygons):
            x, y = p[:, 0], p[:, 1]
            if (x * np.roll(y, -1) - np.roll(x, -1) * y).sum() < 0.0:
                p = p[::-1]
            vertices[i, : len(p)] = p
            vertices[i, len(p):] = p[0]
        def column(value, shape, default=0.0):
            array = np.full(shape, default, dtype=float) if value is None else np.array(value, dtype=float)
            return frozen(np.broadcast_to(array, shape).copy())
        centres = np.array([p.mean(axis=0) for p in polygons]).reshape(k, 2) if centre is None else centre
        result = cls(
            vertices=frozen(vertices),
            count=frozen(np.array([len(p) for p in polygons], dtype=int)),
            friction=column(friction, (k,)),
            velocity=column(velocity, (k, 2)),
            angular_velocity=column(angular_velocity, (k,)),
            centre=column(centres, (k, 2)),
            inverse_mass=column(inverse_mass, (k,)),
            inverse_moment=column(inverse_moment, (k,)),
            body=frozen(np.full(k, -1, dtype=int) if body is None else np.array(body, dtype=int).reshape(k)),
        )
        if not (np.isfinite(result.vertices).all() and np.isfinite(result.friction).all()):
            raise SolverInputError("obstacle vertices and friction must be finite numbers")
        if np.any(result.friction < 0.0) or np.any(result.inverse_mass < 0.0) or np.any(result.inverse_moment < 0.0):
            raise SolverInputError("obstacle friction and inverse masses must be >= 0")
        return result

    def __len__(self) -> int:
        return len(self.count)

    @cached_property
    def edges(self) -> tuple[np.ndarray, ...]:
        """(K, V, 2) edge starts, edge vectors, outward unit normals; (K, V) 1/|edge|^2 and 0 (-inf on padding)."""
        start = self.vertices
        following = np.roll(start, -1, axis=1)
        k = np.arange(len(self.count))
        following[k, self.count - 1] = start[:, 0]
        real = np.arange(start.shape[1])[None, :] < self.count[:, None]
        edge = np.where(real[..., None], following - start, 0.0)
        square = (edge * edge).sum(axis=2)
        inverse = np.where(square > 0.0, 1.0 / np.where(square > 0.0, square, 1.0), 0.0)
        normal = np.stack((edge[..., 1], -edge[..., 0]), axis=-1) * np.sqrt(inverse)[..., None]
        pad = np.where(real & (square > 0.0), 0.0, -np.inf)
        return tuple(frozen(x) for x in (start, edge, normal, inverse, pad))

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(K, 2) lower and upper corners of each polygon's bounding box."""
        return self.vertices.min(axis=1), self.vertices.max(axis=1)

    def point_velocity(self, which: np.ndarray, points: np.ndarray) -> np.ndarray:
        """(C, 2) velocity of the body of obstacle ``which`` (C,) at ``points`` (C, 2)."""
        arm = points - self.centre[which]
        w = self.angular_velocity[which]
        return self.velocity[which] + w[:, None] * np.stack((-arm[:, 1], arm[:, 0]), axis=1)


@dataclass(frozen=True, eq=False)
class Contacts:
    """What the ropes of a step may touch: a :class:`Drive`'s ``contacts``.

    Attributes
    ----------
    obstacles : Obstacles (K)
    radius : (R, 2) each rope's capsule radius at its clamp and at its tip (px), > 0 (:func:`radii`)
    near : tuple of R int arrays, the obstacles each rope may reach in the step (the caller's
        broad phase; an empty array: the rope is stepped as without contact, bit for bit)
    """

    obstacles: Obstacles
    radius: np.ndarray
    near: tuple

    @classmethod
    def of(cls, obstacles: Obstacles, radius: Any, near: Any = None) -> "Contacts":
        """Contacts of R ropes; ``radius`` (R,) one radius per rope or (R, 2) tapering ones; ``near``
        defaults to every obstacle for every rope."""
        radius = np.array(radius, dtype=float)
        radius = radius if radius.ndim == 2 and radius.shape[1] == 2 else np.repeat(radius.reshape(-1, 1), 2, axis=1)
        if not (np.isfinite(radius).all() and np.all(radius > 0.0)):
            raise SolverInputError("rope radii must be finite and > 0")
        every = np.arange(len(obstacles))
        near = tuple(every for _ in radius) if near is None else tuple(np.array(n, dtype=int).reshape(-1) for n in near)
        if len(near) != len(radius) or any(len(n) and (n.min() < 0 or n.max() >= len(obstacles)) for n in near):
            raise SolverInputError("contacts need one list of obstacle indices per rope")
        return cls(obstacles, frozen(radius), near)


class ContactImpulses(NamedTuple):
    """The impulses the ropes' contacts gave in one step (the obstacles' bodies take minus these).

    Attributes
    ----------
    rope : (C,) int, the rope of each contact
    obstacle : (C,) int
    point : (C, 2) where it acted (px), on the obstacle's surface
    impulse : (C, 2) on the rope (mass px / s)
    """

    rope: np.ndarray
    obstacle: np.ndarray
    point: np.ndarray
    impulse: np.ndarray


NO_IMPULSES = ContactImpulses(np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros((0, 2)), np.zeros((0, 2)))


# ---------------------------------------------------------------- kinematics
def _arc_integrals(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``E1 = int_0^1 exp(i phi x) dx`` and ``E2 = int_0^1 x exp(i phi x) dx`` (complex, phi's shape).

    With ``x = phi / 2`` and ``S(x) = sin(x) / x``: ``E1 = exp(i x) S(x)`` and
    ``E2 = -i dE1/dphi = exp(i x) (S(x) - i S'(x)) / 2``; ``S'(x) = (x cos x - sin x) / x^2``
    cancels for small x, so below :data:`SERIES_BELOW` it is its odd power series.
    """
    x = 0.5 * np.asarray(phi, dtype=float)
    turn = np.exp(1j * x)
    sine = sinc(x)
    small = np.abs(x) < SERIES_BELOW
    safe = np.where(small, 1.0, x)
    x2 = x * x
    series = x * (-1.0 / 3.0 + x2 * (1.0 / 30.0 + x2 * (-1.0 / 840.0 + x2 * (1.0 / 45360.0 - x2 / 3991680.0))))
    slope = np.where(small, series, (safe * np.cos(safe) - np.sin(safe)) / (safe * safe))
    return turn * sine, 0.5 * turn * (sine - 1j * slope)


def _first_integral(phi: np.ndarray) -> np.ndarray:
    """``E1`` of :func:`_arc_integrals` alone (what positions need)."""
    x = 0.5 * phi
    return np.exp(1j * x) * sinc(x)


def point_jacobians(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: float,
                    element: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions (P, 2) and Jacobians ``d x / d q`` (P, 2, N) of points of one rope.

    Parameters
    ----------
    lengths, curvatures : (N,) the rope's element lengths (px) and curvatures (1/px)
    position : (2,) clamp position (px); angle : clamp angle (rad)
    element : (P,) int, each point's element; u : (P,) its arc length into the element (px)

    Element e is a circular arc from ``r_e`` at angle ``theta_e``; its point at
    ``u`` is ``r_e + exp(i theta_e) u E1(q_e u)``. A curvature q_j of an element
    before the point's turns everything beyond element j by ``l_j dq_j`` about
    ``r_{j+1}`` and moves ``r_{j+1}`` by ``i exp(i theta_j) l_j^2 E2(q_j l_j)``:
    ``J_j = i l_j (x - r_{j+1}) + i exp(i theta_j) l_j^2 E2(q_j l_j)``; the own
    element's column is ``i exp(i theta_e) u^2 E2(q_e u)``, later ones are zero.
    """
    lengths = np.asarray(lengths, dtype=float)
    curvatures = np.asarray(curvatures, dtype=float)
    n = len(lengths)
    turn = curvatures * lengths
    start = angle + np.cumsum(turn) - turn
    eps = np.exp(1j * start)
    # the elements' and the points' integrals in one call (elementwise: the same numbers)
    first, second = _arc_integrals(np.concatenate((turn, curvatures[element] * u)))
    e1, e2, p1, p2 = first[:n], second[:n], first[n:], second[n:]
    chord = eps * lengths * e1
    after = np.cumsum(chord)  # r_{e+1} - r0
    gate = after - chord
    moved = 1j * eps * lengths * lengths * e2
    rho = gate[element] + eps[element] * u * p1
    columns = 1j * lengths[None, :] * (rho[:, None] - after[None, :]) + moved[None, :]
    columns = np.where(np.arange(n)[None, :] < element[:, None], columns, 0.0)
    columns[np.arange(len(element)), element] = 1j * eps[element] * u * u * p2
    points = np.stack((rho.real + position[0], rho.imag + position[1]), axis=1)
    return points, np.stack((columns.real, columns.imag), axis=1)


def radii(radius: Any) -> tuple[float, float]:
    """A rope's capsule radius (px) at its clamp and at its tip from one radius or such a pair.

    Between the two it changes linearly with arc length, as the drawn strip's half width does.
    """
    start, tip = np.broadcast_to(np.asarray(radius, dtype=float), (2,)).tolist()
    return start, tip


def radius_along(lengths: np.ndarray, radius: Any, element: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(P,) the capsule radius (px) at points ``(element, u)`` of a rope of element ``lengths`` (N,)."""
    start, tip = radii(radius)
    if start == tip:
        return np.full(len(element), start)
    return start + (tip - start) * (((np.cumsum(lengths) - lengths)[element] + u) / lengths.sum())


def samples(lengths: np.ndarray, spacing: Any, skip: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Points along a rope every ``spacing`` px or less (one spacing, or one per element (N,); each
    element at least twice, the tip included), from ``skip`` px of arc on: element (P,) and arc
    length into it (P,) (px)."""
    per = np.maximum(np.ceil(lengths / spacing).astype(int), 2)
    element = np.repeat(np.arange(len(lengths)), per)
    first = np.cumsum(per) - per
    fraction = (np.arange(len(element)) - first[element]) / per[element]
    element, u = np.append(element, len(lengths) - 1), np.append(fraction * lengths[element], lengths[-1])
    if skip > 0.0:
        keep = (np.cumsum(lengths) - lengths)[element] + u >= skip
        element, u = element[keep], u[keep]
    return element, u


def _least_radii(lengths: np.ndarray, radius: Any) -> Any:
    """Each element's least capsule radius (N,) (px), or the one radius of a rope that does not taper."""
    start, tip = radii(radius)
    if start == tip:
        return start
    ends = np.concatenate(([0.0], np.cumsum(lengths))) / lengths.sum()
    along = start + (tip - start) * ends
    return np.minimum(along[:-1], along[1:])


def contact_samples(lengths: np.ndarray, radius: Any) -> tuple[np.ndarray, np.ndarray]:
    """The samples contacts are looked for at (see :func:`samples`): every :data:`SAMPLE_SPACING` of
    each element's least radii, not within the clamp's radius of the clamp (the clamp holds that part,
    and an anchor may sit on a block's face). ``radius``: one radius or (clamp, tip) (:func:`radii`)."""
    return samples(lengths, np.maximum(SAMPLE_SPACING * np.asarray(_least_radii(lengths, radius)), MIN_SPACING),
                   skip=radii(radius)[0])


class ContactSamples(NamedTuple):
    """A rope's contact samples (:func:`contact_samples`) and what detection reads of them (P samples, E elements).

    All fixed by the rope's element lengths and radii (:func:`sampling`): a caller stepping a rope
    many times makes them once.

    Attributes
    ----------
    element : (P,) int; u : (P,) arc length into it (px)
    radius : (P,) the capsule radius at each (px) (:func:`radius_along`)
    first, last : (P,) bool, the first and the last sample of its element
    starts : (E,) int, the first sample of each sampled element; group : (P,) int, each sample's place in ``starts``
    """

    element: np.ndarray
    u: np.ndarray
    radius: np.ndarray
    first: np.ndarray
    last: np.ndarray
    starts: np.ndarray
    group: np.ndarray


def sampling(lengths: np.ndarray, radius: Any) -> ContactSamples:
    """The :class:`ContactSamples` of a rope of element ``lengths`` (N,) and ``radius`` (one, or (clamp, tip))."""
    element, u = contact_samples(lengths, radius)
    change = element[1:] != element[:-1]
    first = np.concatenate(([True], change))
    last = np.concatenate((change, [True]))
    return ContactSamples(frozen(element), frozen(u), frozen(radius_along(lengths, radius, element, u)), frozen(first),
                          frozen(last), frozen(np.flatnonzero(first)), frozen(np.cumsum(first) - 1))


def distances(obstacles: Obstacles, which: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Signed distances (P, K') of ``points`` (P, 2) to obstacles ``which`` (K',), outward normals and surface points.

    Returns distance (P, K') (negative inside), normal (P, K', 2) and the nearest surface point
    (P, K', 2). Inside, the deepest face gives both; outside, the nearest point of the boundary.
    """
    edges = tuple(part[which] for part in obstacles.edges)
    return _nearest(points[:, 0, None, None], points[:, 1, None, None], points[:, None, :], *edges)


def signed_distances(obstacles: Obstacles, which: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The distances (P, K') of :func:`distances` alone (the same numbers), for screening."""
    start, edge, normal, inverse, pad = (part[which] for part in obstacles.edges)
    rx = points[:, 0, None, None] - start[..., 0]
    ry = points[:, 1, None, None] - start[..., 1]
    depth = (rx * normal[..., 0] + ry * normal[..., 1] + pad).max(axis=-1)
    along = np.minimum(np.maximum((rx * edge[..., 0] + ry * edge[..., 1]) * inverse, 0.0), 1.0)
    ox = rx - along * edge[..., 0]
    oy = ry - along * edge[..., 1]
    return np.where(depth <= 0.0, depth, np.sqrt((ox * ox + oy * oy).min(axis=-1)))


def paired_distances(obstacles: Obstacles, which: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`distances` of each point (C, 2) to its own obstacle ``which`` (C,): (C,), (C, 2), (C, 2).

    The same numbers as the diagonal of ``distances(obstacles, which, points)``, without the rest.
    """
    edges = tuple(part[which] for part in obstacles.edges)
    return _nearest(points[:, 0, None], points[:, 1, None], points, *edges)


def _nearest(px, py, points, start, edge, normal, inverse, pad):
    """Signed distances, normals and surface points of points against polygons, over their last axis (V).

    ``px``, ``py`` broadcast against the polygons' (..., V) edge arrays (:attr:`Obstacles.edges`);
    ``points`` (..., 2) against the result's (..., 2). x and y apart, and flat indices: on these
    small arrays einsum, take_along_axis and clip cost more than the arithmetic.
    """
    rx = px - start[..., 0]
    ry = py - start[..., 1]
    plane = rx * normal[..., 0] + ry * normal[..., 1] + pad
    along = np.minimum(np.maximum((rx * edge[..., 0] + ry * edge[..., 1]) * inverse, 0.0), 1.0)
    ox = rx - along * edge[..., 0]  # from the edge's nearest point to the point
    oy = ry - along * edge[..., 1]
    square = ox * ox + oy * oy
    shape, width = plane.shape[:-1], plane.shape[-1]
    depth = plane.max(axis=-1)
    face = plane.argmax(axis=-1)
    closest = (square.argmin(axis=-1) + width * np.arange(square.size // width).reshape(shape)).ravel()
    away = np.stack((ox.ravel()[closest], oy.ravel()[closest]), axis=1).reshape(shape + (2,))
    outside = np.sqrt(square.ravel()[closest]).reshape(shape)
    # the polygon of each result is its last index (the obstacles of a (P, K') result, the pairs of a (C,) one)
    face_normal = normal.reshape(-1, 2)[face + width * np.arange(shape[-1])]
    inside = depth <= 0.0
    flat = inside | (outside <= 0.0)
    outward = np.divide(away, outside[..., None], out=np.zeros_like(away), where=~flat[..., None])
    normals = np.where(flat[..., None], face_normal, outward)
    surface = np.where(inside[..., None], points - depth[..., None] * face_normal, points - away)
    return np.where(inside, depth, outside), normals, surface


def speculative_margin(model: RopeModel, rates: np.ndarray, clamp: Clamp, obstacles: Obstacles, which: np.ndarray, h: float) -> float:
    """px: how far any point of a rope (model (1,), rates (N,)) and the obstacles ``which`` can close in one step.

    The shape speed bound ``L max |cumsum(l q')|`` plus the clamp's motion and
    gravity's pull over the step, and the obstacles' fastest point, doubled for
    the rates' change within the step, plus a pixel.
    """
    lengths = model.lengths[0]
    total = float(lengths.sum())
    own = float(np.abs(np.cumsum(lengths * rates)).max()) * total
    own += float(np.hypot(*clamp.velocity[0])) + abs(float(clamp.angular_velocity[0])) * total
    own += h * float(np.hypot(*model.gravity[0]))
    if len(which):
        low, high = obstacles.bounds
        reach = np.hypot(*(high[which] - low[which]).T)
        own += float((np.hypot(*obstacles.velocity[which].T) + np.abs(obstacles.angular_velocity[which]) * reach).max())
    return 2.0 * h * own + 1.0



# ------------------------------------------------------------------ detection
class Found(NamedTuple):
    """The contacts of one rope at one shape (C of them).

    Attributes
    ----------
    element : (C,) int; u : (C,) arc length into it (px)
    obstacle : (C,) int, index into the :class:`Obstacles`
    gap : (C,) distance less the radius, less the sample's floor (px, negative: deeper than allowed)
    normal : (C, 2) out of the obstacle; surface : (C, 2) the obstacle's nearest point
    samples : (P, K') every sample's distance less the radius to each obstacle (px)
    """

    element: np.ndarray
    u: np.ndarray
    obstacle: np.ndarray
    gap: np.ndarray
    normal: np.ndarray
    surface: np.ndarray
    samples: np.ndarray


def positions(lengths, curvatures, position, angle, element, u) -> np.ndarray:
    """(P, 2) the points of one rope at ``(element, u)`` (the positions of :func:`point_jacobians` alone)."""
    turn = curvatures * lengths
    eps = np.exp(1j * (angle + np.cumsum(turn) - turn))
    n = len(lengths)
    integrals = _first_integral(np.concatenate((turn, curvatures[element] * u)))
    chord = eps * lengths * integrals[:n]
    gate = np.cumsum(chord) - chord
    p1 = integrals[n:]
    rho = gate[element] + eps[element] * u * p1
    return np.stack((rho.real + position[0], rho.imag + position[1]), axis=1)


def joints(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: Any) -> np.ndarray:
    """The element ends of ropes (px): every point of element e is within ``l_e / 2`` of one of its ends.

    One rope: lengths, curvatures (N,), position (2,), angle -> (N + 1, 2); B ropes of one N:
    (B, N), (B, N), (B, 2), (B,) -> (B, N + 1, 2).
    """
    turn = curvatures * lengths
    middle = np.asarray(angle)[..., None] + np.cumsum(turn, axis=-1) - 0.5 * turn
    chord = lengths * sinc(0.5 * turn) * np.exp(1j * middle)
    ends = np.cumsum(chord, axis=-1)
    ends = np.concatenate((np.zeros(ends.shape[:-1] + (1,)), ends), axis=-1)
    position = np.asarray(position)
    return np.stack((ends.real + position[..., 0:1], ends.imag + position[..., 1:2]), axis=-1)


def closest_bound(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: np.ndarray,
                  obstacles: Obstacles, near: np.ndarray) -> np.ndarray:
    """(B,) a lower bound (px) on the signed distance from any centreline point of B ropes of one N to their obstacles.

    Parameters
    ----------
    lengths, curvatures : (B, N) px, 1/px; position : (B, 2) clamps (px); angle : (B,) rad
    near : (B, K) bool, the obstacles each rope may touch (+inf where it may touch none)

    Every point of element e is within ``l_e / 2`` of one of its ends (:func:`joints`) and a
    convex polygon's signed distance changes by at most the distance moved, so
    ``min(d(end_e), d(end_e+1)) - l_e / 2`` bounds element e from below. A rope whose bound less
    its radius is at least its speculative margin has no contact: its :func:`find_contacts` would
    find none, which lets a caller skip the per-rope detection of ropes merely near a shape.
    """
    count, n = lengths.shape
    used = np.flatnonzero(near.any(axis=0))
    if not len(used):
        return np.full(count, np.inf)
    ends = joints(lengths, curvatures, position, angle)  # (B, N + 1, 2)
    distance = signed_distances(obstacles, used, ends.reshape(-1, 2))
    distance = np.where(near[:, None, used], distance.reshape(count, n + 1, len(used)), np.inf).min(axis=2)
    return (np.minimum(distance[:, :-1], distance[:, 1:]) - 0.5 * lengths).min(axis=1)


def speculative_margins(lengths: np.ndarray, gravity: np.ndarray, rates: np.ndarray, clamp: Clamp, obstacles: Obstacles,
                        near: np.ndarray, h: float) -> np.ndarray:
    """(B,) :func:`speculative_margin` of B ropes of one N at once, to rounding.

    ``lengths``, ``rates`` (B, N) and ``gravity`` (B, 2) are the ropes' model rows; ``near`` (B, K) bool.
    """
    total = lengths.sum(axis=1)
    own = np.abs(np.cumsum(lengths * rates, axis=1)).max(axis=1) * total
    own += np.hypot(clamp.velocity[:, 0], clamp.velocity[:, 1]) + np.abs(clamp.angular_velocity) * total
    own += h * np.hypot(gravity[:, 0], gravity[:, 1])
    low, high = obstacles.bounds
    reach = np.hypot(*(high - low).T)
    speed = np.hypot(*obstacles.velocity.T) + np.abs(obstacles.angular_velocity) * reach
    own += np.where(near, speed[None, :], 0.0).max(axis=1, initial=0.0)
    return 2.0 * h * own + 1.0


#: px: room for rounding between the batched contact screen and the per-rope detection it spares
SCREEN_SLACK = 1e-6
#: the screen bounds each element as this many equal pieces: the bound's loss, half a piece, is what
#: lets a rope near a block through to the detection (level 1's held pull: 437 detections of 588
#: bounds at one piece, 100 at four, 68 at eight; none found a contact)
SCREEN_PIECES = 4


def may_touch(lengths: np.ndarray, curvatures: np.ndarray, rates: np.ndarray, gravity: np.ndarray, clamp: Clamp,
              radius: float, obstacles: Obstacles, near: np.ndarray, h: float) -> np.ndarray:
    """(B,) bool: which of B ropes of one N may have a contact in the step (the others surely have none).

    ``lengths``, ``curvatures``, ``rates`` (B, N) and ``gravity`` (B, 2) are the ropes' rows, ``clamp``
    their B clamps, ``radius`` their largest capsule radius (px) and ``near`` (B, K) bool the obstacles each may
    touch. A rope screened out is one whose :func:`closest_bound` less its radius is at least its
    :func:`speculative_margins`: its :func:`find_contacts` would find nothing.
    """
    pieces = np.repeat(lengths / SCREEN_PIECES, SCREEN_PIECES, axis=1)
    bound = closest_bound(pieces, np.repeat(curvatures, SCREEN_PIECES, axis=1), clamp.position, clamp.angle, obstacles, near)
    margins = speculative_margins(lengths, gravity, rates, clamp, obstacles, near, h)
    return bound - radius < margins + SCREEN_SLACK


def sample_gaps(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: float, radius: Any,
                obstacles: Obstacles, which: np.ndarray, sampled: ContactSamples | None = None) -> np.ndarray:
    """(P, K') each contact sample's distance less the radius there to the obstacles ``which`` (px): the depth check alone.

    ``sampled``: the rope's :func:`sampling`, if the caller has it.
    """
    sampled = sampling(lengths, radius) if sampled is None else sampled
    distance = signed_distances(obstacles, which, positions(lengths, curvatures, position, angle, sampled.element, sampled.u))
    return distance - sampled.radius[:, None]


def passes_through(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: float, radius: Any,
                   obstacles: Obstacles, tolerance: float = 1.0) -> bool:
    """Whether a rope's capsule (``radius``: one, or (clamp, tip)) lies inside any obstacle by more than ``tolerance`` px.

    Sampled every half of its least radius (at most 1 px apart), from the clamp's radius off the
    clamp on: a rope may rest touching a block, and start on its face.
    """
    if not len(obstacles):
        return False
    start, tip = radii(radius)
    element, u = samples(lengths, min(0.5 * min(start, tip), 1.0), skip=start)
    distance = signed_distances(obstacles, np.arange(len(obstacles)), positions(lengths, curvatures, position, angle, element, u))
    return bool((distance - radius_along(lengths, radius, element, u)[:, None]).min() < -tolerance)


def find_contacts(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: float, radius: Any,
                  obstacles: Obstacles, which: np.ndarray, margin: float, floor: np.ndarray | None = None,
                  sampled: ContactSamples | None = None) -> Found:
    """The contacts (see the module docstring, step 1) of one rope against obstacles ``which`` within ``margin`` px.

    ``radius``: the rope's capsule radius, one or (clamp, tip) (:func:`radii`).

    ``floor`` (P, K'), if given, is how deep (<= 0, px) each sample may end the step: the gaps are
    measured from it. ``sampled``: the rope's :func:`sampling`, if the caller has it.
    """
    sampled = sampling(lengths, radius) if sampled is None else sampled
    element, u = sampled.element, sampled.u
    points = positions(lengths, curvatures, position, angle, element, u)
    distance = signed_distances(obstacles, which, points)
    raw = distance - sampled.radius[:, None]  # (P, K')
    gap = raw if floor is None else raw - floor
    near = gap < margin
    if not near.any():
        return Found(np.zeros(0, dtype=int), np.zeros(0), np.zeros(0, dtype=int), np.zeros(0),
                     np.zeros((0, 2)), np.zeros((0, 2)), raw)
    p = len(element)
    previous = np.vstack((np.full((1, gap.shape[1]), np.inf), gap[:-1]))
    following = np.vstack((gap[1:], np.full((1, gap.shape[1]), np.inf)))
    first, last, starts, group = sampled.first, sampled.last, sampled.starts, sampled.group
    local = (gap <= previous) & (gap <= following)
    least = np.minimum.reduceat(gap, starts, axis=0)[group]  # (P, K') the element's least gap
    order = np.arange(p)[:, None]
    # the first sample of each element attaining its least gap
    lowest = order == np.minimum.reduceat(np.where(gap == least, order, p), starts, axis=0)[group]
    keep = near & (lowest | (local & (first | last)[:, None]))
    rows, columns = np.nonzero(keep)
    # a parabola through the neighbouring samples of the same element places an interior minimum
    u_kept = u[rows].copy()
    inner = (rows > 0) & (rows < p - 1) & ~first[rows] & ~last[rows]
    if inner.any():
        i, k = rows[inner], columns[inner]
        g0, g1, g2 = gap[i - 1, k], gap[i, k], gap[i + 1, k]
        curve = g0 - 2.0 * g1 + g2
        step = 0.5 * (u[i + 1] - u[i - 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            shift = np.where(curve > 0.0, 0.5 * step * (g0 - g2) / curve, 0.0)
        u_kept[inner] = u[i] + np.clip(np.nan_to_num(shift), -step, step)
    elements = element[rows]
    refined = positions(lengths, curvatures, position, angle, elements, u_kept)
    obstacle = which[columns]
    d, normal, surface = paired_distances(obstacles, obstacle, refined)
    refined_gap = d - radius_along(lengths, radius, elements, u_kept) - (0.0 if floor is None else floor[rows, columns])
    return Found(elements, u_kept, obstacle, refined_gap, normal, surface, raw)


# ------------------------------------------------------------------ the solve
def body_coupling(obstacles: Obstacles, obstacle: np.ndarray, surface: np.ndarray, directions: np.ndarray) -> np.ndarray | None:
    """(2C, 2C) the dynamic bodies' part ``W`` of the Delassus matrix, or None where no body is dynamic.

    ``directions`` (2C, 2) are the rows' directions (normal, tangent per contact);
    an impulse ``P`` on the rope at contact b is ``-P`` on the body, which
    changes the body's velocity at contact a by ``-(P/m + (r_b x P)/I r_a^perp)``:
    the rope-minus-body velocity changes by ``W P``.
    """
    which = np.repeat(obstacle, 2)
    body = obstacles.body[which]
    inverse_mass, inverse_moment = obstacles.inverse_mass[which], obstacles.inverse_moment[which]
    dynamic = (body >= 0) & ((inverse_mass > 0.0) | (inverse_moment > 0.0))
    if not dynamic.any():
        return None
    arm = np.repeat(surface, 2, axis=0) - obstacles.centre[which]
    cross = arm[:, 0] * directions[:, 1] - arm[:, 1] * directions[:, 0]  # r x d
    same = (body[:, None] == body[None, :]) & dynamic[:, None] & dynamic[None, :]
    linear = directions @ directions.T
    return np.where(same, inverse_mass[:, None] * linear + inverse_moment[:, None] * np.outer(cross, cross), 0.0)


def solve_contacts(delassus: np.ndarray, bias: np.ndarray, friction: np.ndarray, limit: float = np.inf) -> np.ndarray:
    """Impulses (2C,) (normal, tangent per contact) of the complementarity problem, by projected Gauss-Seidel.

    ``u = D lambda + bias`` (2C,): ``u_n >= 0``, ``lambda_n >= 0``, ``u_n lambda_n = 0``;
    ``|lambda_t| <= mu lambda_n`` with ``lambda_t`` opposing ``u_t`` when it slides
    (``friction`` (C,) the mu), ``lambda_n <= limit`` (a contact the rope cannot satisfy, a point
    the clamp holds inside, gets a bounded impulse). Sweeps contact by contact, the normal row then the
    tangent row, until no row's velocity is off by more than :data:`CONVERGED` px/s.
    The problems are small (a few contacts): plain Python floats beat numpy calls here.
    """
    size = len(bias)
    matrix = delassus.tolist()
    velocity = bias.astype(float).tolist()
    diagonal = [d if d > 0.0 else np.inf for d in np.diagonal(delassus).tolist()]
    bounds = np.repeat(friction, 2).tolist()
    impulse = [0.0] * size
    for _ in range(ITERATIONS):
        worst = 0.0
        for i in range(size):
            row_velocity = sum(map(float.__mul__, matrix[i], impulse)) + velocity[i]
            old = impulse[i]
            new = old - row_velocity / diagonal[i]
            if i % 2 == 0:
                new = new if new > 0.0 else 0.0
                new = new if new < limit else limit
            else:
                bound = bounds[i] * impulse[i - 1]
                new = bound if new > bound else (-bound if new < -bound else new)
            if new != old:
                impulse[i] = new
                worst = max(worst, abs(new - old) * diagonal[i])
        if worst <= CONVERGED:
            break
    return np.array(impulse)


# ------------------------------------------------------------------ the step
class RopeContactStep(NamedTuple):
    """One rope's step with contact (:func:`rope_step`).

    Attributes
    ----------
    state : RopeState (1, N) after the step
    ok : bool, finite and no faster than the engine's limit
    energy : float, the energy after the step where guarded, else NaN
    impulses : ContactImpulses of this rope (its ``rope`` column 0)
    """

    state: Any
    ok: bool
    energy: float
    impulses: ContactImpulses


def _rows(lengths, q, end, found: Found):
    """The contact rows (2C, N) (normal then tangent per contact) and their directions (2C, 2)."""
    _, jacobian = point_jacobians(lengths, q, end.position[0], float(end.angle[0]), found.element, found.u)
    nx, ny = found.normal[:, 0, None], found.normal[:, 1, None]
    jx, jy = jacobian[:, 0], jacobian[:, 1]
    # the normal row n.J and the tangent row t.J, t = (-n_y, n_x), interleaved
    rows = np.stack((nx * jx + ny * jy, -ny * jx + nx * jy), axis=1).reshape(-1, jacobian.shape[2])
    directions = np.stack((found.normal, np.stack((-found.normal[:, 1], found.normal[:, 0]), axis=1)), axis=1).reshape(-1, 2)
    return rows, directions


def _impulse(matrix, rhs, lengths, q, end, found: Found, obstacles: Obstacles, h: float, friction: np.ndarray, base_rates,
             limit: float = np.inf):
    """Rates after the contacts' impulses and the impulses (C, 2) on the rope, from the rates ``base_rates``.

    ``rhs`` is None for a correction pass (the rates so far are the base); otherwise the step's
    own right-hand side, solved here with the rows' columns.
    """
    rows, directions = _rows(lengths, q, end, found)
    if rhs is None:
        mobility = small_linalg.solve_columns(matrix[None], rows.T[None])[0]
        rates = base_rates
    else:
        solved = small_linalg.solve_columns(matrix[None], np.concatenate((rhs[:, None], rows.T), axis=1)[None])[0]
        rates, mobility = solved[:, 0], solved[:, 1:]
    delassus = rows @ mobility
    coupling = body_coupling(obstacles, found.obstacle, found.surface, directions)
    if coupling is not None:
        delassus = delassus + coupling
    if rhs is None:
        # a correction: the rates so far are in the shape already, the gaps hold the obstacles' motion
        bias = np.zeros(len(rows))
    else:
        obstacle_velocity = np.repeat(obstacles.point_velocity(found.obstacle, found.surface), 2, axis=0)
        bias = rows @ rates - (directions * obstacle_velocity).sum(axis=1)
    bias[0::2] += found.gap / h
    impulse = solve_contacts(delassus, bias, friction, limit)
    vectors = (directions * impulse[:, None]).reshape(-1, 2, 2).sum(axis=1)
    return rates + mobility @ impulse, vectors


def rope_step(model: RopeModel, state: RopeState, end: Clamp, h: float, force: np.ndarray | None, radius: Any,
              obstacles: Obstacles, which: np.ndarray, guarded: bool, settings: Any, found: Found | None = None,
              margin: float | None = None, sampled: ContactSamples | None = None) -> RopeContactStep:
    """The linearly implicit step of one free rope (model and state of one rope) with its contacts.

    Parameters
    ----------
    end : Clamp (1,) at the step's end (the system is assembled with it, as the engine's)
    force : (1, 2) or None, a tip force over the step
    radius : the rope's capsule radius (px): one, or (clamp, tip) (:func:`radii`)
    which : (K',) the obstacles it may touch
    guarded : the rope must not gain energy (still clamp, no tip force, still obstacles)
    settings : the engine's EngineSettings
    found, margin : its contacts at the step's start and the margin they were found with, if known
    sampled : its :func:`sampling`, if known
    """
    from . import engine
    from .assembly import energy_parts

    q0, v0 = state.curvatures[0], state.rates[0]
    lengths = model.lengths[0]
    sampled = sampling(lengths, radius) if sampled is None else sampled
    with np.errstate(all="ignore"):
        parts = engine.evaluate(model, state, end, force, gyroscopic=engine.spinning(model, state, end, h))
        system = engine.implicit_system(model, state, parts, h, end)
        matrix, rhs = system.matrix[0], system.rhs[0]
        position, angle = end.position[0], float(end.angle[0])
        margin = speculative_margin(model, v0, end, obstacles, which, h) if margin is None else margin
        if found is None:
            found = find_contacts(lengths, q0, position, angle, radius, obstacles, which, margin, sampled=sampled)
        # a sample already deeper than one step's recovery (and its clamp's travel in the step, which
        # the gaps at the end clamp hold) may end the step that deep, less RECOVERY h
        travel = float(np.hypot(*end.velocity[0])) + abs(float(end.angular_velocity[0])) * float(lengths.sum())
        floor = np.minimum(0.0, found.samples + h * (RECOVERY + travel))
        if floor.any():
            found = find_contacts(lengths, q0, position, angle, radius, obstacles, which, margin, floor, sampled)
        # the position-level passes only stop a sample ending deeper than it started (a point the rope
        # cannot lift would make them fail every step)
        held_depth = np.minimum(0.0, found.samples)
        limit = IMPULSE_SPEED * float(model.rho_s[0] * lengths.sum())
        records = []
        if len(found.gap):
            rates, vectors = _impulse(matrix, rhs, lengths, q0, end, found, obstacles, h, obstacles.friction[found.obstacle], None, limit)
            records.append((found, vectors))
        else:
            rates = small_linalg.solve(matrix[None], rhs[None])[0]
        q1 = q0 + h * rates
        for _ in range(CORRECTIONS):
            if not np.all(np.isfinite(q1)):
                break
            if (sample_gaps(lengths, q1, position, angle, radius, obstacles, which, sampled) - held_depth).min() >= -DEPTH_TOLERANCE:
                break
            deep = find_contacts(lengths, q1, position, angle, radius, obstacles, which, DEPTH_TOLERANCE, held_depth, sampled)
            # the obstacles' own motion over the step is already in the first pass's gaps
            moved = h * (deep.normal * obstacles.point_velocity(deep.obstacle, deep.surface)).sum(axis=1)
            deep = deep._replace(gap=deep.gap - moved)
            rates, vectors = _impulse(matrix, None, lengths, q1, end, deep, obstacles, h, np.zeros(len(deep.gap)), rates, limit)
            records.append((deep, vectors))
            q1 = q0 + h * rates
        new = RopeState(q1[None], rates[None])
        ok = bool(engine._healthy(new, model.lengths, settings.max_turn_rate)[0])
        total = np.nan
        if guarded and ok and settings.energy_guard:
            budget = parts.potential + parts.kinetic
            after = engine.Energies(*energy_parts(model, new, end))
            new, energies, _ = engine.guard_energy(model, state, new, end, budget, after)
            total = float(energies[0])
    if records:
        impulses = ContactImpulses(
            np.zeros(sum(len(f.gap) for f, _ in records), dtype=int),
            np.concatenate([f.obstacle for f, _ in records]),
            np.concatenate([f.surface for f, _ in records]),
            np.concatenate([v for _, v in records]),
        )
    else:
        impulses = NO_IMPULSES
    return RopeContactStep(new, ok, total, impulses)



def split_rope_step(model: RopeModel, state: RopeState, start: Clamp, end: Clamp, h: float, force: np.ndarray | None,
                    radius: Any, obstacles: Obstacles, which: np.ndarray, guarded: bool, settings: Any, found: Found,
                    sampled: ContactSamples, depth: int = 0) -> RopeContactStep:
    """:func:`rope_step`, and where it fails, the same in two halves (each finding its own contacts), down to
    ``2^settings.max_splits`` parts: a free rope with contacts is split as the engine splits one without.

    ``start``, ``end``: the clamp (1,) at the step's start and end (a half ends at their mean); ``found``,
    the contacts at the step's start. The obstacles stay where the step ends. A step that does not fail
    is the one :func:`rope_step` gives, bit for bit.
    """
    done = rope_step(model, state, end, h, force, radius, obstacles, which, guarded, settings, found=found, sampled=sampled)
    if done.ok or depth >= settings.max_splits:
        return done
    middle = start.between(end, 0.5)
    first = split_rope_step(model, state, start, middle, 0.5 * h, force, radius, obstacles, which, guarded, settings,
                            None, sampled, depth + 1)
    if not first.ok:
        return first
    second = split_rope_step(model, first.state, middle, end, 0.5 * h, force, radius, obstacles, which, guarded, settings,
                             None, sampled, depth + 1)
    both = ContactImpulses(*(np.concatenate((a, b)) for a, b in zip(first.impulses, second.impulses)))
    return second._replace(impulses=both)


# ------------------------------------------------------------ in the engine
class Clearance(NamedTuple):
    """What the screen found of one rope out of reach of still obstacles, for later steps to skip theirs.

    Attributes
    ----------
    curvatures : (N,) the rope's curvatures at the screen (1/px)
    position : (2,) its clamp there (px); angle : float, the clamp's angle (rad)
    which : tuple of K' ints, the obstacles near it then, all still
    obstacles : Obstacles, those the indices refer to
    room : px, a lower bound on the distance from the centreline to those obstacles, less the
        rope's largest radius (:func:`closest_bound` of :data:`SCREEN_PIECES` pieces per element)
    """

    curvatures: np.ndarray
    position: np.ndarray
    angle: float
    which: tuple
    obstacles: Obstacles
    room: float

    def covers(self, lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: float,
               obstacles: Obstacles, which: np.ndarray, margin: float) -> bool:
        """Whether a rope (lengths, curvatures (N,), clamp position (2,) and angle) is still surely out of reach.

        Between two shapes of one rope the tangent angle differs by at most
        ``dtheta = max |dangle + cumsum(l dq)|`` over the element ends
        (it is piecewise linear in arc length), so no point moves by more
        than ``|dposition| + L max(|dangle|, dtheta)`` (a chord is no longer
        than its arc). The rope is out of reach when the obstacles are the same
        still polygons (compared by value; the same object is a shortcut, as
        obstacles are read-only) and the room left after that move is at least
        the step's ``margin``: :func:`find_contacts` would find nothing, as at the screen.
        """
        if tuple(which.tolist()) != self.which:
            return False
        if obstacles is not self.obstacles and not _same_still(obstacles, which, self.obstacles, self.which):
            return False
        turn = float(angle) - self.angle
        drift = float(np.abs(turn + np.cumsum(lengths * (curvatures - self.curvatures))).max())
        moved = math.hypot(float(position[0] - self.position[0]), float(position[1] - self.position[1]))
        moved += float(lengths.sum()) * max(abs(turn), drift)
        return self.room - moved >= margin + SCREEN_SLACK


def _still(obstacles: Obstacles, which: np.ndarray) -> bool:
    return not (obstacles.velocity[which].any() or obstacles.angular_velocity[which].any())


def _same_still(obstacles: Obstacles, which: np.ndarray, before: Obstacles, which_before: tuple) -> bool:
    """Whether obstacles ``which`` are still and the same polygons as ``which_before`` of ``before``."""
    return _still(obstacles, which) and np.array_equal(obstacles.vertices[which], before.vertices[list(which_before)])


def touching(ropes: Any, state: Any, end: Clamp, contacts: Contacts, h: float, candidates: np.ndarray,
             touched: frozenset = frozenset(), clear: dict | None = None) -> tuple[dict, dict]:
    """``({rope: Found}, {rope: Clearance})``: the ropes among ``candidates`` (R,) bool that have a contact
    in the step, and what the screen leaves for the next steps of those it found out of reach.

    ``end`` (R,) the clamps at the step's end. A rope whose ``near`` list is empty is not looked at;
    one in ``touched`` (it had a contact in the last step) skips the screen: the screen only spares
    detections that would find nothing. The screen is the rope's :class:`Clearance` from ``clear``
    (an earlier step's) where it still covers the rope, else the bound of :func:`closest_bound`
    against the step's :func:`speculative_margin` (:func:`may_touch`, rope by rope). Either way the
    result is the one a detection of every rope would give.
    """
    result, clearances = {}, {}
    clear = {} if clear is None else clear
    obstacles = contacts.obstacles
    for rope in np.flatnonzero(candidates).tolist():
        which = contacts.near[rope]
        if not len(which):
            continue
        model = ropes.models[rope]
        clamp = end.take(np.array([rope]))
        radius = contacts.radius[rope]
        curvatures = state.curvatures[rope]
        margin = speculative_margin(model, state.rates[rope], clamp, obstacles, which, h)
        if rope not in touched:
            lengths = model.lengths[0]
            earlier = clear.get(rope)
            if earlier is not None and earlier.covers(lengths, curvatures, clamp.position[0], clamp.angle[0],
                                                      obstacles, which, margin):
                clearances[rope] = earlier
                continue
            near = np.zeros((1, len(obstacles)), dtype=bool)
            near[0, which] = True
            pieces = np.repeat(model.lengths / SCREEN_PIECES, SCREEN_PIECES, axis=1)
            bound = closest_bound(pieces, np.repeat(curvatures[None], SCREEN_PIECES, axis=1), clamp.position,
                                  clamp.angle, obstacles, near)
            room = float(bound[0]) - float(radius.max())
            if room >= margin + SCREEN_SLACK:
                if _still(obstacles, which):
                    clearances[rope] = Clearance(curvatures, clamp.position[0], float(clamp.angle[0]),
                                                 tuple(which.tolist()), obstacles, room)
                continue
        found = find_contacts(model.lengths[0], curvatures, clamp.position[0], float(clamp.angle[0]),
                              radius, obstacles, which, margin, sampled=ropes.contact_sampling(rope, radius))
        if len(found.gap):
            result[rope] = found
    return result, clearances


def step_touching(ropes: Any, state: Any, drive: Any, h: float, settings: Any, found: dict, quiet: np.ndarray,
                  new_q: list, new_v: list, speeds: np.ndarray, energies: np.ndarray, snapped: np.ndarray) -> ContactImpulses:
    """Step the ropes of ``found`` (from :func:`touching`) with their contacts, writing into the engine's lists.

    ``quiet`` (R,) the ropes on still clamps without tip force: guarded when their obstacles are
    still too. A rope that fails is put back in its drawn shape (``snapped``), as the engine does.
    Ropes are solved one after another: two ropes on one dynamic body do not see each other's
    impulses within the step.
    """
    from .engine import shape_speed

    contacts = drive.contacts
    obstacles = contacts.obstacles
    parts = []
    for rope, rope_found in found.items():
        model = ropes.models[rope]
        which = contacts.near[rope]
        index = np.array([rope])
        start, end = drive.start.take(index), drive.end.take(index)
        force = None if drive.tip_force is None or not drive.tip_force[rope].any() else drive.tip_force[index]
        still = not (obstacles.velocity[which].any() or obstacles.angular_velocity[which].any())
        done = split_rope_step(model, state.rope(rope), start, end, h, force, contacts.radius[rope], obstacles, which,
                               bool(quiet[rope]) and still, settings, rope_found, ropes.contact_sampling(rope, contacts.radius[rope]))
        if done.ok:
            new_q[rope] = frozen(np.array(done.state.curvatures[0]))
            new_v[rope] = frozen(np.array(done.state.rates[0]))
            speeds[rope] = shape_speed(model.lengths, done.state.rates)[0]
            energies[rope] = done.energy
            parts.append(done.impulses._replace(rope=np.full(len(done.impulses.rope), rope)))
        else:
            new_q[rope], new_v[rope] = ropes.rests[rope], frozen(np.zeros(model.n_arcs))
            snapped[rope] = True
            speeds[rope] = 0.0
    if not parts:
        return NO_IMPULSES
    return ContactImpulses(*(np.concatenate([getattr(p, f) for p in parts]) for f in ContactImpulses._fields))
