"""Coupling of super-circle ropes with pymunk bodies (solver notes section 4.3).

Two joints tie a rope to the rigid world:

- :class:`AnchorPoint`, the clamp: the rope's start point and tangent angle are
  a point and an angle fixed in a body (static, kinematic or dynamic). Each
  substep it reads the clamp's position, angle, velocities and accelerations
  from the body; for a dynamic body it applies the rope's clamp reaction back
  onto the body (two-way coupling).
- :class:`TipLink`, the hand: a point constraint between the rope's tip and a
  point of a body. Each substep the constraint force found so far (the
  accumulated impulse per second, "warm start") acts on both, equal and
  opposite: on the body before pymunk steps, on the rope as the tip force
  of its implicit step (so the rope's stiffness sees the load). Then one
  impulse, equal and opposite on both, through the summed inverse
  effective masses ``W = W_rope + W_body`` (``W_rope = J(L) M^-1 J(L)^T``),
  removes the relative velocity that is left: a perfectly inelastic
  projection, which can only take kinetic energy away; it is added to the
  force for the next substep. At rest the force is exactly the load and the
  impulses vanish, so damping sees no spurious motion and the body hangs
  where the loaded statics puts it. The drift that remains is removed by a
  position-only correction (a "split impulse": positions move, velocities
  do not), so no energy is pumped in through velocities the way a Baumgarte
  bias would.

A rope here is any object with the methods of the rope protocol used below
(``tip_position``, ``tip_velocity``, ``tip_inverse_mass``,
``apply_tip_impulse``, ``shift_tip``); :mod:`game.sim.rope` provides it on top of
the solver. Vectors are numpy arrays of shape (2,), px and s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

#: fraction of the tip's position error beyond the slop removed per substep
POSITION_CORRECTION = 0.5
#: tip position error (px) left alone: correcting positions does work against
#: the constraint force, so only drift beyond this is corrected
POSITION_SLOP = 0.2


@dataclass(frozen=True)
class ClampMotion:
    """The clamp's motion at one instant (px, rad, s).

    Attributes
    ----------
    position : ndarray (2,)
    angle : float
    velocity : ndarray (2,)
    angular_velocity : float
    acceleration : ndarray (2,)
    angular_acceleration : float
    """

    position: np.ndarray
    angle: float
    velocity: np.ndarray
    angular_velocity: float
    acceleration: np.ndarray
    angular_acceleration: float

    def as_row(self) -> tuple:
        """The nine numbers (x, y, angle, vx, vy, angular velocity, ax, ay, angular acceleration), as floats."""
        x, y = self.position.tolist()
        vx, vy = self.velocity.tolist()
        ax, ay = self.acceleration.tolist()
        return x, y, self.angle, vx, vy, self.angular_velocity, ax, ay, self.angular_acceleration

    @property
    def still(self) -> bool:
        """No velocity and no acceleration: a rope on it may sleep."""
        v, a = self.velocity, self.acceleration
        return (
            v[0] == 0.0 and v[1] == 0.0 and a[0] == 0.0 and a[1] == 0.0
            and self.angular_velocity == 0.0 and self.angular_acceleration == 0.0
        )


def _vec(v) -> np.ndarray:
    return np.array((float(v[0]), float(v[1])))


class AnchorPoint:
    """A clamp fixed in a body: ``local_point`` (px, body frame) and ``local_angle`` (rad).

    Accelerations are the change of the clamp's velocity over the last
    substep (exact for the piecewise-constant velocities pymunk integrates).
    """

    def __init__(self, body: pymunk.Body, local_point, local_angle: float):
        self.body = body
        self.local_point = (float(local_point[0]), float(local_point[1]))
        self.local_angle = float(local_angle)
        self._last: ClampMotion | None = None

    @classmethod
    def at_world(cls, body: pymunk.Body, point, angle: float) -> "AnchorPoint":
        """The anchor at world ``point`` and world clamp ``angle``, fixed in ``body`` from now on."""
        local = body.world_to_local((float(point[0]), float(point[1])))
        return cls(body, (local.x, local.y), float(angle) - body.angle)

    def motion(self, h: float) -> ClampMotion:
        """The clamp's motion now; ``h`` is the substep just taken (for the accelerations)."""
        body = self.body
        # every rope asks every substep: plain floats, one small array per field
        point = body.local_to_world(self.local_point)
        moving = body.velocity_at_world_point(point)
        x, y, vx, vy = float(point.x), float(point.y), float(moving.x), float(moving.y)
        angular_velocity = float(body.angular_velocity)
        last = self._last
        if last is None:
            ax = ay = angular_acceleration = 0.0
        else:
            ax, ay = (vx - float(last.velocity[0])) / h, (vy - float(last.velocity[1])) / h
            angular_acceleration = (angular_velocity - last.angular_velocity) / h
        motion = ClampMotion(
            np.array((x, y)), float(body.angle) + self.local_angle, np.array((vx, vy)), angular_velocity,
            np.array((ax, ay)), angular_acceleration,
        )
        self._last = motion
        return motion

    @property
    def dynamic(self) -> bool:
        return self.body.body_type == pymunk.Body.DYNAMIC

    @property
    def static(self) -> bool:
        return self.body.body_type == pymunk.Body.STATIC

    def apply_reaction(self, force, torque: float) -> None:
        """Apply the rope's pull on the clamp (force px*mass/s^2 at the clamp, torque) to a dynamic body."""
        if not self.dynamic:
            return
        point = self.body.local_to_world(self.local_point)
        self.body.apply_force_at_world_point((float(force[0]), float(force[1])), point)
        self.body.torque += float(torque)


def body_inverse_mass(body: pymunk.Body, point: np.ndarray) -> np.ndarray:
    """The body's 2x2 inverse effective mass at world ``point`` (zero for static and kinematic bodies)."""
    if body.body_type != pymunk.Body.DYNAMIC:
        return np.zeros((2, 2))
    centre = body.local_to_world(body.center_of_gravity)
    rx, ry = float(point[0]) - centre.x, float(point[1]) - centre.y
    linear = 1.0 / body.mass
    if not math.isfinite(body.moment):
        return np.array(((linear, 0.0), (0.0, linear)))
    turning = 1.0 / body.moment
    return np.array(((linear + ry * ry * turning, -rx * ry * turning), (-rx * ry * turning, linear + rx * rx * turning)))


def solve_2x2(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """``x`` (2,) with ``matrix x = vector`` by Cramer's rule (the tip's symmetric positive definite 2x2 systems).

    ``numpy.linalg.solve`` would wrap a 2x2 system in several microseconds of
    checks; this is a handful of float operations. A singular matrix gives
    NaN, which the rope's health check then catches.
    """
    (a, b), (c, d) = matrix.tolist()
    x, y = float(vector[0]), float(vector[1])
    determinant = a * d - b * c
    inverse = 1.0 / determinant if determinant != 0.0 else math.nan
    return np.array(((d * x - b * y) * inverse, (a * y - c * x) * inverse))


class TipLink:
    """The rope's tip held at ``local_point`` (px, body frame) of ``body``."""

    def __init__(self, rope, body: pymunk.Body, local_point):
        self.rope = rope
        self.body = body
        self.local_point = (float(local_point[0]), float(local_point[1]))
        self.force = np.zeros(2)

    def hand(self) -> np.ndarray:
        """World position of the held point (px)."""
        return _vec(self.body.local_to_world(self.local_point))

    def error(self) -> float:
        """Distance between the rope's tip and the hand (px)."""
        return float(np.linalg.norm(self.rope.tip_position() - self.hand()))

    def preload(self) -> None:
        """Before a substep: the constraint force so far acts on the body (here) and the rope (its step)."""
        self.rope.tip_force = self.force.copy()
        if self.body.body_type == pymunk.Body.DYNAMIC and np.any(self.force):
            self.body.apply_force_at_world_point((-self.force[0], -self.force[1]), tuple(self.hand()))

    def release(self) -> None:
        """The hand lets go: no force on the rope any more."""
        self.rope.tip_force = np.zeros(2)
        self.force = np.zeros(2)

    def solve(self, h: float) -> None:
        """After a substep of ``h`` seconds: the velocity impulse, the force update, the position correction."""
        body = self.body
        hand = self.hand()
        effective = self.rope.tip_inverse_mass() + body_inverse_mass(body, hand)
        relative = self.rope.tip_velocity() - _vec(body.velocity_at_world_point(tuple(hand)))
        impulse = -solve_2x2(effective, relative)
        self.rope.apply_tip_impulse(impulse)
        if body.body_type == pymunk.Body.DYNAMIC:
            body.apply_impulse_at_world_point((-impulse[0], -impulse[1]), tuple(hand))
        self.force = self.force + impulse / h
        self._correct_position(effective, hand)

    def _correct_position(self, effective: np.ndarray, hand: np.ndarray) -> None:
        error = self.rope.tip_position() - hand
        distance = float(np.hypot(*error))
        if distance <= POSITION_SLOP:
            return
        error = error * (1.0 - POSITION_SLOP / distance)
        # The position-level impulse moves both points as an impulse would
        # move them over one unit of time, without touching velocities.
        shift = -solve_2x2(effective, POSITION_CORRECTION * error)
        self.rope.shift_tip(shift)
        body = self.body
        if body.body_type == pymunk.Body.DYNAMIC:
            centre = _vec(body.local_to_world(body.center_of_gravity))
            body.position = tuple(_vec(body.position) - shift / body.mass)
            if math.isfinite(body.moment):
                rx, ry = hand - centre
                body.angle = body.angle - (rx * shift[1] - ry * shift[0]) / body.moment
