"""What the play camera frames: the level's bounds, pulled back while a rope flies past them.

A rope let go can fling itself past the level's bounds (in the solution search, 33 of
306 wins had a rope above the screen's top within 5 s of the let-go), and a camera
that framed the bounds alone would lose it off the screen or under the HUD. Each tick
a side of the framed rectangle whose bounds a rope point has passed grows at once to
hold it with :data:`PAD` to spare, in whole :data:`STEP` s, so the rope is never drawn
off screen; once the ropes have needed less for :data:`HOLD`, it eases back at
:data:`RELAX`. No side grows by more than :data:`MAX_GROWTH` of the bounds' size: a
rope farther out than that is left to leave the view. A rope that only comes near a
side moves nothing, and one hovering past it moves the view at most once per step
it crosses: the level's static picture is redrawn for every new view (about 1 ms).

Only the app frames: the world never sees the camera, so a headless run and a
windowed one step the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: world px kept between the farthest rope point and the edge of the framed rectangle
PAD = 30.0
#: the growth of a side is a whole number of these (world px)
STEP = 40.0
#: seconds the ropes must need less before a side eases back
HOLD = 1.0
#: world px per second a side eases back towards what the ropes need
RELAX = 240.0
#: most any side grows, as a fraction of the bounds' size along it
MAX_GROWTH = 1.0


@dataclass(frozen=True)
class Framing:
    """How far the framed rectangle reaches past each side of the bounds, and for how long it has reached too far.

    Attributes
    ----------
    growth : tuple of 4 floats
        ``(left, bottom, right, top)`` (world px, >= 0).
    calm : tuple of 4 floats
        Seconds each side's ropes have needed less than its growth.
    """

    growth: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    calm: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def rect(self, bounds) -> tuple[float, float, float, float]:
        """The framed rectangle ``(x_min, y_min, x_max, y_max)`` (world px) for the level's ``bounds``."""
        x0, y0, x1, y1 = bounds
        left, bottom, right, top = self.growth
        return (x0 - left, y0 - bottom, x1 + right, y1 + top)

    def follow(self, bounds, points: np.ndarray, dt: float) -> Framing:
        """The framing ``dt`` s later, with the ropes' points ``points`` (k, 2) (world px) to hold."""
        x0, y0, x1, y1 = bounds
        limits = (MAX_GROWTH * (x1 - x0), MAX_GROWTH * (y1 - y0)) * 2
        if len(points):
            # one column at a time: a reduction along the rows of a (k, 2) array costs ten times more
            xs, ys = points[:, 0], points[:, 1]
            past = (x0 - float(xs.min()), y0 - float(ys.min()), float(xs.max()) - x1, float(ys.max()) - y1)
        else:
            past = (0.0, 0.0, 0.0, 0.0)
        growth, calm = [], []
        # four sides: plain floats cost less than numpy's calls on arrays of four
        for side_past, limit, grown, waited in zip(past, limits, self.growth, self.calm):
            # capped before rounding: a point at infinity asks for the limit (a NaN one, for nothing)
            need = min(math.ceil((min(side_past, limit) + PAD) / STEP) * STEP, limit) if side_past > 0.0 else 0.0
            waited = waited + dt if need < grown else 0.0
            if need >= grown:
                grown = need
            elif waited > HOLD:
                grown = max(need, grown - RELAX * dt)
            growth.append(float(grown))
            calm.append(float(waited))
        return Framing(tuple(growth), tuple(calm))
