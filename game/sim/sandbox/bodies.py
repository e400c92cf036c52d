"""The sandbox's bodies: frozen specs and the pymunk objects built from them.

Kinds (all positions in world px, y up; angles in rad):

- ``head``: a dynamic circle (the face is drawn by the app) on a soft neck: an
  isotropic damped spring (a force applied each substep: pymunk's
  ``DampedSpring`` damps only along its line, which for a zero rest length
  leaves sideways orbits undamped) and a damped rotary spring tie it to a
  kinematic neck body at its home pose. It feels no gravity itself (the neck carries
  it), so it rests exactly at home; its neck can play a one-shot keyframed
  head motion (a turn, the paper's Figure 8), and it can be dragged and thrown.
- ``box``: a dynamic box.
- ``pendulum``: a dynamic ball pinned at ``pivot`` by a massless rod.
- ``track``: a kinematic box following a looping keyframed motion from its home.

The floor and walls are static segments of the scene.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymunk

from .keyframes import Motion, head_turn

KINDS = ("head", "box", "pendulum", "track")

#: neck spring: natural frequency (Hz) and damping ratio of the head on its neck
NECK_FREQUENCY = 2.5
NECK_DAMPING_RATIO = 0.6
#: the head motion played by the neck: amplitude (px), duration (s) and tilt (rad)
HEAD_MOTION = (20.0, 3.0, 0.08)
FRICTION = 0.7


@dataclass(frozen=True, eq=False)
class BodySpec:
    """One body of a sandbox scene.

    Attributes
    ----------
    kind : str, one of :data:`KINDS`
    position : (2,) home position (px)
    angle : float, home angle (rad)
    size : (2,) box or track width and height (px); unused otherwise
    radius : float, head or pendulum ball radius (px)
    mass : float, for dynamic kinds
    pivot : (2,) or None, the pendulum's fixed pivot (px)
    motion : Motion or None, the track's looping motion (offsets from home)
    """

    kind: str
    position: tuple[float, float]
    angle: float = 0.0
    size: tuple[float, float] = (60.0, 60.0)
    radius: float = 30.0
    mass: float = 1.0
    pivot: tuple[float, float] | None = None
    motion: Motion | None = field(default=None)


class BuiltBody:
    """A spec's pymunk objects.

    Attributes
    ----------
    spec : BodySpec
    body : pymunk.Body, the body strands clamp to and the mouse drags
    shapes : list of pymunk.Shape
    neck : pymunk.Body or None, the head's kinematic neck
    clip_start : float or None, time the head motion started (s), None when idle
    """

    def __init__(self, spec: BodySpec, body: pymunk.Body, shapes, neck=None, joints=()):
        self.spec = spec
        self.body = body
        self.shapes = list(shapes)
        self.neck = neck
        self.joints = list(joints)
        self.clip_start: float | None = None
        self.clip = head_turn(*HEAD_MOTION) if spec.kind == "head" else None

    @property
    def draggable(self) -> bool:
        return self.body.body_type == pymunk.Body.DYNAMIC

    def outline_query(self, point) -> tuple[float, np.ndarray]:
        """Signed distance (px, negative inside) from ``point`` to the outline, and the nearest outline point."""
        best = None
        for shape in self.shapes:
            info = shape.point_query((float(point[0]), float(point[1])))
            if best is None or abs(info.distance) < abs(best.distance):
                best = info
        return float(best.distance), np.array((best.point.x, best.point.y))

    def inside(self, point) -> bool:
        return self.outline_query(point)[0] < 0.0

    def drive(self, time: float, h: float) -> None:
        """Set kinematic velocities so the body (or the head's neck) lands on its motion at ``time + h``."""
        spec = self.spec
        if spec.kind == "track" and spec.motion is not None:
            _land(self.body, spec, spec.motion.offset(time + h), h)
        elif self.neck is not None:
            self._pull_to_neck()
            if self.clip_start is None:
                return
            local = time + h - self.clip_start
            if local >= self.clip.duration + h:
                # one substep after landing home: stand exactly still there
                self.neck.velocity, self.neck.angular_velocity = (0.0, 0.0), 0.0
                self.neck.position, self.neck.angle = spec.position, spec.angle
                self.clip_start = None
            else:
                _land(self.neck, spec, self.clip.offset(local), h)

    def _pull_to_neck(self) -> None:
        body, neck = self.body, self.neck
        omega = 2.0 * math.pi * NECK_FREQUENCY
        k, c = body.mass * omega**2, 2.0 * NECK_DAMPING_RATIO * body.mass * omega
        force = -k * (body.position - neck.position) - c * (body.velocity - neck.velocity)
        body.apply_force_at_world_point(tuple(force), body.local_to_world(body.center_of_gravity))

    def pose(self) -> tuple[float, float, float]:
        b = self.body
        return float(b.position.x), float(b.position.y), float(b.angle)


def _land(body: pymunk.Body, spec: BodySpec, offset: np.ndarray, h: float) -> None:
    # Velocity chosen so the body lands exactly on the motion at the end of the
    # step: no drift however long it runs, and exactly zero once it stops.
    target = (spec.position[0] + offset[0], spec.position[1] + offset[1])
    body.velocity = ((target[0] - body.position.x) / h, (target[1] - body.position.y) / h)
    body.angular_velocity = (spec.angle + offset[2] - body.angle) / h


def _no_gravity(body, gravity, damping, dt):
    pymunk.Body.update_velocity(body, (0.0, 0.0), damping, dt)


def build(space: pymunk.Space, spec: BodySpec) -> BuiltBody:
    """Add the body of ``spec`` (and its joints) to ``space``."""
    if spec.kind == "head":
        moment = pymunk.moment_for_circle(spec.mass, 0.0, spec.radius)
        body = pymunk.Body(spec.mass, moment)
        body.position, body.angle = spec.position, spec.angle
        body.velocity_func = _no_gravity
        shape = pymunk.Circle(body, spec.radius)
        neck = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        neck.position, neck.angle = spec.position, spec.angle
        omega = 2.0 * math.pi * NECK_FREQUENCY
        turn = pymunk.DampedRotarySpring(neck, body, 0.0, moment * omega**2, 2.0 * NECK_DAMPING_RATIO * moment * omega)
        space.add(body, shape, neck, turn)
        built = BuiltBody(spec, body, [shape], neck, (turn,))
    elif spec.kind == "box":
        body = pymunk.Body(spec.mass, pymunk.moment_for_box(spec.mass, spec.size))
        body.position, body.angle = spec.position, spec.angle
        shape = pymunk.Poly.create_box(body, spec.size, radius=1.0)
        space.add(body, shape)
        built = BuiltBody(spec, body, [shape])
    elif spec.kind == "pendulum":
        if spec.pivot is None:
            raise ValueError("a pendulum needs a pivot")
        body = pymunk.Body(spec.mass, pymunk.moment_for_circle(spec.mass, 0.0, spec.radius))
        body.position, body.angle = spec.position, spec.angle
        shape = pymunk.Circle(body, spec.radius)
        pin = pymunk.PinJoint(space.static_body, body, spec.pivot, (0, 0))
        space.add(body, shape, pin)
        built = BuiltBody(spec, body, [shape], joints=(pin,))
    elif spec.kind == "track":
        body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body.position, body.angle = spec.position, spec.angle
        shape = pymunk.Poly.create_box(body, spec.size, radius=2.0)
        space.add(body, shape)
        built = BuiltBody(spec, body, [shape])
    else:
        raise ValueError(f"unknown body kind {spec.kind!r} (kinds: {', '.join(KINDS)})")
    for shape in built.shapes:
        shape.friction = FRICTION
    return built


def default_bodies() -> list[BodySpec]:
    """The sandbox's starting scene in a 1280 x 720 world: head, two boxes, a pendulum, a track."""
    from .keyframes import figure_eight

    return [
        BodySpec("head", (420.0, 400.0), radius=78.0, mass=400.0),
        BodySpec("box", (830.0, 95.0), size=(90.0, 90.0), mass=3.0),
        BodySpec("box", (960.0, 80.0), size=(60.0, 60.0), mass=1.5),
        BodySpec("pendulum", (1080.0, 420.0), radius=26.0, mass=2.0, pivot=(980.0, 600.0)),
        BodySpec("track", (150.0, 560.0), size=(70.0, 26.0), motion=figure_eight(160.0, 70.0, 6.0, tilt=0.4)),
    ]
