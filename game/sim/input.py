"""Per-tick input: the only thing that drives the world.

A :class:`TickInput` is what the player did during one tick: the keys held at
its end, the keys that went down during it (a tap shorter than a tick still
counts once), and the strokes finished during it. Keys are the names in
:data:`KEYS`; the app layer maps its keyboard onto them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from game.solver.curve import ArcCurve
from game.solver.errors import SolverInputError

KEYS = ("left", "right", "action", "retry")


class InputError(ValueError):
    """Input that cannot drive the world (one-line message)."""


@dataclass(frozen=True)
class ArcFit:
    """The arcs a stroke was fitted with, kept so that the same stroke makes the same rope everywhere.

    A fit is an optimisation: where two of its candidates nearly tie, another
    processor's rounding can pick the other one (a 443 px rope here, 444 px
    there) and everything after differs. So a replay records the fit the game
    made, and playing it back builds the rope from these arcs instead of
    fitting again. The rope starts at the stroke's anchor (wherever the
    anchor is when the stroke is made): the curve is moved there from
    ``origin``; a clamp angle still bends the first arc.

    Attributes
    ----------
    origin : tuple of 2 float
        Where the fit started the curve (px): within rounding of the anchor.
        Kept so that moving it to the anchor rounds as it did when the game
        made the rope.
    theta0 : float
        Tangent angle at the start (rad).
    curvatures : tuple of float, length N
        Each arc's curvature (1/px).
    lengths : tuple of float, length N
        Each arc's length (px), all positive.
    """

    origin: tuple[float, float]
    theta0: float
    curvatures: tuple[float, ...]
    lengths: tuple[float, ...]

    def __post_init__(self) -> None:
        # the curve's own checks (finite numbers, one origin, matching counts, positive lengths)
        curve = self.curve()
        object.__setattr__(self, "origin", tuple(curve.origin.tolist()))
        object.__setattr__(self, "theta0", curve.theta0)
        object.__setattr__(self, "curvatures", tuple(curve.curvatures.tolist()))
        object.__setattr__(self, "lengths", tuple(curve.lengths.tolist()))

    @classmethod
    def of(cls, curve: ArcCurve) -> "ArcFit":
        """The fit that ``curve`` (what :func:`game.solver.fit_arcs` returned) is."""
        return cls(tuple(curve.origin.tolist()), curve.theta0, tuple(curve.curvatures.tolist()),
                   tuple(curve.lengths.tolist()))

    def curve(self) -> ArcCurve:
        """The fitted curve, where the fit started it (InputError, one line, for numbers no curve has)."""
        try:
            return ArcCurve(self.origin, self.theta0, self.curvatures, self.lengths)
        except (SolverInputError, TypeError, ValueError) as error:
            raise InputError(f"a stroke's fit: {error}") from None

    @property
    def n_arcs(self) -> int:
        """Number of arcs N."""
        return len(self.lengths)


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
    fit : ArcFit or None
        The arcs this stroke was already fitted with (a replay's record);
        None fits the points. A fit must have the stroke's number of arcs.
    """

    points: tuple[tuple[float, float], ...]
    n_arcs: int | None = None
    fit: ArcFit | None = None

    def __post_init__(self) -> None:
        points = tuple((float(x), float(y)) for x, y in self.points)
        if not all(math.isfinite(v) for p in points for v in p):
            raise InputError("stroke points must be finite numbers")
        if self.n_arcs is not None and (isinstance(self.n_arcs, bool) or not isinstance(self.n_arcs, int)):
            raise InputError("a stroke's number of arcs must be a whole number")
        if self.fit is not None and self.n_arcs is not None and self.fit.n_arcs != self.n_arcs:
            raise InputError(f"a stroke of {self.n_arcs} arcs cannot carry a fit of {self.fit.n_arcs}")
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
