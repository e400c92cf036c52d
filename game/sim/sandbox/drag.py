"""Dragging and throwing bodies with the mouse: a pivot joint to a kinematic mouse body.

The mouse body follows the pointer given by the tick's input (no pygame here):
each substep its velocity is set so it lands on the pointer, interpolated
over the tick, at the substep's end. A grab pins the body's point under the
pointer to it with a :class:`pymunk.PivotJoint` of bounded force; on release
the joint goes and the body keeps its velocity: it is thrown.
"""

from __future__ import annotations

import numpy as np
import pymunk

#: the pivot's largest force, in multiples of the dragged body's weight
MAX_FORCE_WEIGHTS = 60.0
#: fraction of the pivot error left after one second (pymunk's error bias)
ERROR_BIAS = 1e-6


class MouseDrag:
    """The mouse body and the joint of the body being dragged, if any."""

    def __init__(self, space: pymunk.Space, gravity: float):
        self.space = space
        self.gravity = float(gravity)
        self.mouse = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        space.add(self.mouse)
        self.joint: pymunk.PivotJoint | None = None
        self.body: pymunk.Body | None = None
        self._start = np.zeros(2)
        self._target = np.zeros(2)

    @property
    def active(self) -> bool:
        return self.joint is not None

    def grab(self, body: pymunk.Body, point) -> None:
        """Start dragging ``body`` by its point under ``point`` (world px)."""
        self.release()
        point = (float(point[0]), float(point[1]))
        self.mouse.position = point
        self.mouse.velocity = (0.0, 0.0)
        self._start = self._target = np.array(point)
        joint = pymunk.PivotJoint(self.mouse, body, (0.0, 0.0), body.world_to_local(point))
        joint.max_force = MAX_FORCE_WEIGHTS * body.mass * max(self.gravity, 100.0)
        joint.error_bias = ERROR_BIAS
        self.space.add(joint)
        body.activate()
        self.joint, self.body = joint, body

    def aim(self, pointer) -> None:
        """Where the pointer is at the end of this tick (world px)."""
        self._start = np.array((self.mouse.position.x, self.mouse.position.y))
        self._target = np.array((float(pointer[0]), float(pointer[1])))

    def drive(self, fraction: float, h: float) -> None:
        """Velocity of the mouse body for a substep of ``h`` s ending at ``fraction`` of the tick."""
        if self.joint is None:
            return
        goal = self._start + fraction * (self._target - self._start)
        self.mouse.velocity = tuple((goal - np.array((self.mouse.position.x, self.mouse.position.y))) / h)

    def release(self) -> None:
        """Let go (the body keeps its velocity)."""
        if self.joint is not None:
            self.space.remove(self.joint)
        self.joint, self.body = None, None
        self.mouse.velocity = (0.0, 0.0)
