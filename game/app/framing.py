"""What the play camera frames: the level's bounds, pulled back while a rope flies past them.

A rope let go can fling itself past the level's bounds (in the solution search, 33 of
306 wins had a rope above the screen's top within 5 s of the let-go), and a camera
that framed the bounds alone would lose it off the screen or under the HUD. Each
frame the framed rectangle is the bounds grown on each side just enough to hold
every rope point with :data:`PAD` to spare: at once when a rope goes out, so it is
never drawn off screen, and back at :data:`RELAX` once the ropes are inside again, so
the view eases in instead of jumping. No side grows by more than :data:`MAX_GROWTH`
of the bounds' size: a rope farther out than that is left to leave the view.

Only the app frames: the world never sees the camera, so a headless run and a
windowed one step the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: world px kept between the farthest rope point and the edge of the framed rectangle
PAD = 30.0
#: world px per second the view comes back towards the bounds once the ropes are inside
RELAX = 240.0
#: most any side grows, as a fraction of the bounds' size along it
MAX_GROWTH = 1.0


@dataclass(frozen=True)
class Framing:
    """How far the framed rectangle reaches past each side of the bounds (world px, >= 0).

    Attributes
    ----------
    growth : tuple of 4 floats
        ``(left, bottom, right, top)``.
    """

    growth: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def rect(self, bounds) -> tuple[float, float, float, float]:
        """The framed rectangle ``(x_min, y_min, x_max, y_max)`` (world px) for the level's ``bounds``."""
        x0, y0, x1, y1 = bounds
        left, bottom, right, top = self.growth
        return (x0 - left, y0 - bottom, x1 + right, y1 + top)

    def follow(self, bounds, points: np.ndarray, dt: float) -> Framing:
        """The framing ``dt`` s later, with the ropes' points ``points`` (k, 2) (world px) to hold."""
        x0, y0, x1, y1 = bounds
        width, height = x1 - x0, y1 - y0
        limit = np.array([width, height, width, height]) * MAX_GROWTH
        if len(points):
            low, high = points.min(axis=0) - PAD, points.max(axis=0) + PAD
            need = np.array([x0 - low[0], y0 - low[1], high[0] - x1, high[1] - y1])
        else:
            need = np.zeros(4)
        need = np.clip(need, 0.0, limit)
        eased = np.maximum(need, np.asarray(self.growth) - RELAX * dt)
        return Framing(tuple(float(v) for v in eased))
