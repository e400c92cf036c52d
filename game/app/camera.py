"""World-to-screen mapping: the world is in pixels with y up, the screen y down.

A :class:`Camera` frames a world rectangle in a window of any size, keeping
the aspect ratio (letterboxed, centred). On resize or fullscreen a new camera
is made with :meth:`Camera.resized`; nothing else holds screen geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Camera:
    """A uniform scale and offset from world to screen, y flipped.

    Attributes
    ----------
    world_rect : tuple of 4 floats
        ``(x_min, y_min, x_max, y_max)`` of the world region to frame (world px).
    screen_size : tuple of 2 ints
        Window size ``(width, height)`` (screen px).
    margin : float
        Free border kept around the framed region (screen px).
    """

    world_rect: tuple[float, float, float, float]
    screen_size: tuple[int, int]
    margin: float = 24.0

    def __post_init__(self) -> None:
        x0, y0, x1, y1 = (float(v) for v in self.world_rect)
        if not (x1 > x0 and y1 > y0):
            raise ValueError(f"camera needs a non-empty world rectangle, got {self.world_rect}")
        width, height = (max(1, int(v)) for v in self.screen_size)
        object.__setattr__(self, "world_rect", (x0, y0, x1, y1))
        object.__setattr__(self, "screen_size", (width, height))
        usable_w = max(1.0, width - 2.0 * self.margin)
        usable_h = max(1.0, height - 2.0 * self.margin)
        scale = min(usable_w / (x1 - x0), usable_h / (y1 - y0))
        object.__setattr__(self, "_scale", scale)
        # screen position of the world point (x_min, y_max): the framed
        # region is centred in the window
        object.__setattr__(self, "_offset", ((width - scale * (x1 - x0)) / 2.0, (height - scale * (y1 - y0)) / 2.0))

    @property
    def scale(self) -> float:
        """Screen pixels per world pixel."""
        return self._scale

    def to_screen(self, points) -> np.ndarray:
        """World points ``(..., 2)`` to screen points of the same shape (floats)."""
        p = np.asarray(points, dtype=float)
        ox, oy = self._offset
        scale = self._scale
        x0, _, _, y1 = self.world_rect
        out = np.empty_like(p)
        out[..., 0] = ox + scale * (p[..., 0] - x0)
        out[..., 1] = oy + scale * (y1 - p[..., 1])
        return out

    def to_world(self, points) -> np.ndarray:
        """Screen points ``(..., 2)`` to world points (inverse of :meth:`to_screen`)."""
        p = np.asarray(points, dtype=float)
        ox, oy = self._offset
        scale = self._scale
        x0, _, _, y1 = self.world_rect
        out = np.empty_like(p)
        out[..., 0] = x0 + (p[..., 0] - ox) / scale
        out[..., 1] = y1 - (p[..., 1] - oy) / scale
        return out

    def point(self, xy) -> tuple[int, int]:
        """One world point to integer screen coordinates (for blits): :meth:`screen_xy` rounded."""
        sx, sy = self.screen_xy(xy)
        return int(round(sx)), int(round(sy))

    def screen_xy(self, xy) -> tuple[float, float]:
        """One world point to screen coordinates: :meth:`to_screen`'s arithmetic on plain floats (the same bits,
        without numpy's cost per call)."""
        ox, oy = self._offset
        x0, _, _, y1 = self.world_rect
        return ox + self._scale * (float(xy[0]) - x0), oy + self._scale * (y1 - float(xy[1]))

    def length(self, world_length: float) -> float:
        """A world length in screen pixels."""
        return float(world_length) * self.scale

    def resized(self, screen_size: tuple[int, int]) -> "Camera":
        """The same framing in a window of another size."""
        return Camera(self.world_rect, screen_size, self.margin)
