"""Keyframed motions: a kinematic body's offset from its home pose over time.

A :class:`Motion` passes through its keyframes ``(t, dx, dy, dangle)`` (s, px,
px, rad) with cubic Hermite segments whose tangents are Catmull-Rom's, so the
path and its velocity are continuous. A looping motion wraps around (its last
keyframe must equal the first); a one-shot motion starts and ends at rest
(zero tangents at both ends) and holds its last keyframe after the end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Sequence

import numpy as np


class MotionError(ValueError):
    """Keyframes that do not make a motion (one-line message)."""


@dataclass(frozen=True, eq=False)
class Motion:
    """A keyframed offset ``(dx, dy, dangle)`` from a home pose.

    Attributes
    ----------
    keys : ndarray, shape (K, 4)
        Rows ``(t, dx, dy, dangle)``, times strictly increasing from 0 (s, px, rad).
    loop : bool
        Repeat forever with period ``keys[-1, 0]``; else hold the last key.
    """

    keys: np.ndarray
    loop: bool = True

    def __post_init__(self) -> None:
        try:
            keys = np.array(self.keys, dtype=float).reshape(-1, 4)
        except (TypeError, ValueError):
            raise MotionError("keyframes must be rows [t, dx, dy, angle]") from None
        if keys.shape[0] < 2 or not np.all(np.isfinite(keys)):
            raise MotionError("a motion needs at least two finite keyframes")
        if keys[0, 0] != 0.0 or np.any(np.diff(keys[:, 0]) <= 0.0):
            raise MotionError("keyframe times must start at 0 and increase")
        if self.loop and not np.allclose(keys[0, 1:], keys[-1, 1:]):
            raise MotionError("a looping motion must end where it starts")
        keys.setflags(write=False)
        object.__setattr__(self, "keys", keys)
        object.__setattr__(self, "loop", bool(self.loop))

    @property
    def duration(self) -> float:
        """Time of the last keyframe (s): the period of a looping motion."""
        return float(self.keys[-1, 0])

    @cached_property
    def _tangents(self) -> np.ndarray:
        t, values = self.keys[:, 0], self.keys[:, 1:]
        tangents = np.zeros_like(values)
        if self.loop:
            period = self.duration
            before = np.vstack((values[-2], values[:-1]))
            after = np.vstack((values[1:], values[1]))
            t_before = np.append(t[-2] - period, t[:-1])
            t_after = np.append(t[1:], t[1] + period)
            tangents = (after - before) / (t_after - t_before)[:, None]
        else:
            tangents[1:-1] = (values[2:] - values[:-2]) / (t[2:] - t[:-2])[:, None]
        return tangents

    def offset(self, time: float) -> np.ndarray:
        """``(dx, dy, dangle)`` at ``time`` seconds (px, px, rad)."""
        t = self.keys[:, 0]
        time = float(time)
        if self.loop:
            time = math.fmod(time, self.duration)
            if time < 0.0:
                time += self.duration
        elif time >= self.duration:
            return self.keys[-1, 1:].copy()
        time = max(time, 0.0)
        i = min(int(np.searchsorted(t, time, side="right")) - 1, len(t) - 2)
        span = t[i + 1] - t[i]
        u = (time - t[i]) / span
        tangents = self._tangents
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        values = self.keys[:, 1:]
        return h00 * values[i] + h10 * span * tangents[i] + h01 * values[i + 1] + h11 * span * tangents[i + 1]

    def path(self, samples: int = 64) -> np.ndarray:
        """``samples`` offsets (samples, 3) evenly over one period (for drawing)."""
        return np.array([self.offset(t) for t in np.linspace(0.0, self.duration, samples)])

    def to_list(self) -> list[list[float]]:
        return [[float(v) for v in row] for row in self.keys]

    @classmethod
    def from_list(cls, rows: Sequence[Any], loop: bool) -> "Motion":
        return cls(np.array(rows, dtype=float), loop)


def figure_eight(width: float, height: float, period: float, tilt: float = 0.0, keys: int = 16) -> Motion:
    """A looping figure-of-eight path (px) of ``period`` seconds, tilting by up to ``tilt`` rad."""
    s = np.linspace(0.0, 2.0 * math.pi, keys + 1)
    rows = np.stack(
        (s / (2.0 * math.pi) * period, width / 2 * np.sin(s), height / 2 * np.sin(2 * s), tilt * np.sin(s)), axis=1
    )
    rows[-1, 1:] = rows[0, 1:]
    return Motion(rows, loop=True)


def head_turn(amplitude: float, duration: float, tilt: float = 0.0) -> Motion:
    """A one-shot head motion: swing left and right by ``amplitude`` px, tilting by ``tilt`` rad, then stop."""
    d, a = duration, amplitude
    rows = [
        (0.0, 0.0, 0.0, 0.0),
        (0.2 * d, -a, 0.1 * a, tilt),
        (0.45 * d, a, -0.05 * a, -tilt),
        (0.7 * d, -0.5 * a, 0.05 * a, 0.5 * tilt),
        (d, 0.0, 0.0, 0.0),
    ]
    return Motion(np.array(rows), loop=False)
