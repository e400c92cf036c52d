"""Per-tick input: the only thing that drives the world.

A :class:`TickInput` is what the player did during one tick: the keys held at
its end, the keys that went down during it (a tap shorter than a tick still
counts once), and the strokes finished during it. Keys are the names in
:data:`KEYS`; the app layer maps its keyboard onto them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

KEYS = ("left", "right", "action", "retry")


class InputError(ValueError):
    """Input that cannot drive the world (one-line message)."""


@dataclass(frozen=True)
class Stroke:
    """A finished mouse stroke.

    Attributes
    ----------
    points : tuple of (x, y)
        World points (px, y-up) in drawing order; the first is where the
        stroke started.
    n_arcs : int or None
        Arcs the player chose for the fit; None takes the level's default.
    """

    points: tuple[tuple[float, float], ...]
    n_arcs: int | None = None

    def __post_init__(self) -> None:
        points = tuple((float(x), float(y)) for x, y in self.points)
        if not all(math.isfinite(v) for p in points for v in p):
            raise InputError("stroke points must be finite numbers")
        if self.n_arcs is not None and (isinstance(self.n_arcs, bool) or not isinstance(self.n_arcs, int)):
            raise InputError("a stroke's number of arcs must be a whole number")
        object.__setattr__(self, "points", points)


@dataclass(frozen=True)
class TickInput:
    """What the player did during one tick."""

    held: frozenset[str] = field(default_factory=frozenset)
    pressed: frozenset[str] = field(default_factory=frozenset)
    strokes: tuple[Stroke, ...] = ()

    def __post_init__(self) -> None:
        held, pressed = frozenset(self.held), frozenset(self.pressed)
        unknown = sorted((held | pressed) - set(KEYS))
        if unknown:
            raise InputError(f"unknown key {unknown[0]!r} (keys are {', '.join(KEYS)})")
        object.__setattr__(self, "held", held)
        object.__setattr__(self, "pressed", pressed)
        object.__setattr__(self, "strokes", tuple(self.strokes))

    @property
    def walk(self) -> int:
        """-1 (left), 0 or +1 (right): both held cancel out."""
        return int("right" in self.held) - int("left" in self.held)


NO_INPUT = TickInput()
