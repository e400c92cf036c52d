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

Vectors are numpy arrays of shape (2,), px and s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk


@dataclass(frozen=True)
class ClampMotion:
    """The clamp's motion at one instant (px, rad, s), as the nine floats of :attr:`row`.

    Every rope reads its clamp every substep: the numbers are kept as floats,
    and the vectors are made when asked.

    Attributes
    ----------
    row : tuple of 9 floats (x, y, angle, vx, vy, angular velocity, ax, ay, angular acceleration)
    position, velocity, acceleration : ndarray (2,) (properties)
    angle, angular_velocity, angular_acceleration : float (properties)
    """

    row: tuple

    @property
    def position(self) -> np.ndarray:
        return np.array(self.row[0:2])

    @property
    def angle(self) -> float:
        return self.row[2]

    @property
    def velocity(self) -> np.ndarray:
        return np.array(self.row[3:5])

    @property
    def angular_velocity(self) -> float:
        return self.row[5]

    @property
    def acceleration(self) -> np.ndarray:
        return np.array(self.row[6:8])

    @property
    def angular_acceleration(self) -> float:
        return self.row[8]

    def as_row(self) -> tuple:
        """The nine numbers (x, y, angle, vx, vy, angular velocity, ax, ay, angular acceleration), as floats."""
        return self.row

    @property
    def still(self) -> bool:
        """No velocity and no acceleration: a rope on it may sleep."""
        _, _, _, vx, vy, w, ax, ay, alpha = self.row
        return vx == 0.0 and vy == 0.0 and ax == 0.0 and ay == 0.0 and w == 0.0 and alpha == 0.0


def _vec(v) -> np.ndarray:
    return np.array((float(v[0]), float(v[1])))


class AnchorPoint:
    """A clamp fixed in a body: ``local_point`` (px, body frame) and ``local_angle`` (rad).

    Accelerations are the change of the clamp's velocity over the last
    substep (exact for the piecewise-constant velocities pymunk integrates).

    Attributes
    ----------
    static : bool, the body is static (read once: a body carrying an anchor
        keeps its type, and every sleeping rope asks every substep)
    """

    def __init__(self, body: pymunk.Body, local_point, local_angle: float):
        self.body = body
        self.local_point = (float(local_point[0]), float(local_point[1]))
        self.local_angle = float(local_angle)
        self.static = body.body_type == pymunk.Body.STATIC
        self._last: ClampMotion | None = None

    @classmethod
    def at_world(cls, body: pymunk.Body, point, angle: float) -> "AnchorPoint":
        """The anchor at world ``point`` and world clamp ``angle``, fixed in ``body`` from now on."""
        local = body.world_to_local((float(point[0]), float(point[1])))
        return cls(body, (local.x, local.y), float(angle) - body.angle)

    def motion(self, h: float) -> ClampMotion:
        """The clamp's motion now; ``h`` is the substep just taken (for the accelerations)."""
        body = self.body
        if self._last is not None and self.static:
            return self._last  # a static body never moves: the same numbers, so the same motion
        # every rope asks every substep: plain floats, one small array per field
        point = body.local_to_world(self.local_point)
        moving = body.velocity_at_world_point(point)
        x, y, vx, vy = float(point.x), float(point.y), float(moving.x), float(moving.y)
        angular_velocity = float(body.angular_velocity)
        last = self._last
        if last is None:
            ax = ay = angular_acceleration = 0.0
        else:
            _, _, _, last_vx, last_vy, last_w, _, _, _ = last.row
            ax, ay = (vx - last_vx) / h, (vy - last_vy) / h
            angular_acceleration = (angular_velocity - last_w) / h
        motion = ClampMotion((x, y, float(body.angle) + self.local_angle, vx, vy, angular_velocity, ax, ay, angular_acceleration))
        self._last = motion
        return motion

    def predicted(self, h: float) -> ClampMotion:
        """The clamp's motion ``h`` s from now, the body moving at its velocity (pymunk's position update)."""
        body = self.body
        if self.static:
            return self.motion(h) if self._last is None else self._last
        # each of pymunk's properties read once (a read is a foreign call and a new vector)
        omega = float(body.angular_velocity)
        angle = float(body.angle) + omega * h
        (x0, y0), (bvx, bvy) = body.position, body.velocity
        bvx, bvy = float(bvx), float(bvy)
        px, py = float(x0) + bvx * h, float(y0) + bvy * h
        c, s = math.cos(angle), math.sin(angle)
        lx, ly = self.local_point
        x, y = px + c * lx - s * ly, py + s * lx + c * ly
        gx, gy = body.center_of_gravity
        cx, cy = px + c * gx - s * gy, py + s * gx + c * gy
        vx, vy = bvx - omega * (y - cy), bvy + omega * (x - cx)
        last = self._last if self._last is not None else self.motion(h)
        _, _, _, last_vx, last_vy, last_w, _, _, _ = last.row
        return ClampMotion((x, y, angle + self.local_angle, vx, vy, omega, (vx - last_vx) / h, (vy - last_vy) / h, (omega - last_w) / h))

    @property
    def dynamic(self) -> bool:
        return self.body.body_type == pymunk.Body.DYNAMIC

    def apply_reaction(self, force, torque: float) -> None:
        """Apply the rope's pull on the clamp (force px*mass/s^2 at the clamp, torque) to a dynamic body."""
        if not self.dynamic:
            return
        point = self.body.local_to_world(self.local_point)
        self.body.apply_force_at_world_point((float(force[0]), float(force[1])), point)
        self.body.torque += float(torque)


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
