"""The rope-jump rules (paper section 7) as a small phase machine, and its events.

Phases: ``standing`` (the character stands on its block, holds its ropes,
left/right walk it and load the ropes; ropes may be drawn) -> first action
press -> ``pulled`` (the feet let go of the ground: the ropes pull the
character) -> second press -> ``flying`` (the hands let go of the ropes) ->
``won`` (the character's centre is in the goal zone) or ``lost`` (it left the
level's bounds, sideways or below, or came to rest outside the goal after
letting go). ``won`` and ``lost`` are final until a retry rebuilds the world.

The machine holds no physics: the world reports what happened and applies
what the machine decides. A loss names what went wrong (:func:`explain_loss`):
how the character left (fell off, flew out, came to rest short, and by how
far), when it let go against the level's release cue or, without a cue,
against the moment its swing was fastest towards the goal, and a rope that
was too straight or too short to store a spring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .input import Stroke
from .level import TICK, Level

STANDING, PULLED, FLYING, WON, LOST = "standing", "pulled", "flying", "won", "lost"
PHASES = (STANDING, PULLED, FLYING, WON, LOST)

#: speed (px/s) below which a flying character counts as at rest
REST_SPEED = 4.0
#: ticks at rest outside the goal, after letting go, before the level is lost
REST_TICKS = 90
#: a let-go this close (s) to the cue, or to the fastest moment of the swing, is on time
ON_TIME = 0.1
#: a rope turning less than this in all (rad) is "almost straight": it stores little spring
STRAIGHT_TURN = 1.0
#: a rope at most this many times the anchor-to-hand distance is "too short": no slack to load
SHORT_RATIO = 1.15


@dataclass(frozen=True)
class RopeNote:
    """What a loss hint needs to know about a rope: its total turning (rad), length and chord (px)."""

    turn: float
    length: float
    chord: float


def explain_loss(how: str, timing: str, ropes: list[RopeNote]) -> str:
    """One line: how the attempt ended, then what to change (timing first, then the rope)."""
    advice = [timing] if timing else []
    if ropes and all(note.turn < STRAIGHT_TURN for note in ropes):
        advice.append("the rope was almost straight: an arch or a loop stores more spring")
    elif ropes and all(note.length < SHORT_RATIO * note.chord for note in ropes):
        advice.append("the rope was too short: give it slack to load")
    return "; ".join([how, *advice])


@dataclass(frozen=True)
class Event:
    """Something the game layer may show or play a sound for.

    Attributes
    ----------
    kind : str
        One of ``rope_made``, ``rope_refused``, ``released`` (the ropes pull),
        ``let_go``, ``won``, ``lost``, ``retry``, ``rope_snapped`` (the solver could not follow
        a rope, which sprang back to its drawn shape and let go).
    tick : int
        World tick at which it happened.
    detail : str
        Player-facing text: the refusal's reason, why the level was lost, ...
    rope : int or None
        Index of the anchor whose rope it concerns.
    stroke : Stroke or None
        For ``rope_made`` and ``rope_refused``: the stroke, a made rope's
        with the fit it was made from (what a replay records, so that it
        makes the same rope on any processor).
    """

    kind: str
    tick: int
    detail: str = ""
    rope: int | None = None
    stroke: Stroke | None = None


class Rules:
    """Phase of one attempt at a level."""

    def __init__(self, level: Level):
        self.level = level
        self.phase = STANDING
        self.rest_ticks = 0
        self.outcome_tick: int | None = None
        self.ropes: dict[int, RopeNote] = {}
        self.pull_tick: int | None = None
        self.let_go_tick: int | None = None
        # towards-the-goal speed of the swing: the last centre, the fastest tick and speed
        self._last: tuple[float, float] | None = None
        self._fastest: tuple[int, float] | None = None
        self._speeding_up = False

    @property
    def finished(self) -> bool:
        return self.phase in (WON, LOST)

    @property
    def may_draw(self) -> bool:
        """Ropes can be drawn only before the jump."""
        return self.phase == STANDING

    @property
    def grip(self) -> bool:
        """Whether the feet hold the ground (walking, resisting the ropes)."""
        return self.phase == STANDING

    @property
    def holding(self) -> bool:
        """Whether the hands hold the ropes."""
        return self.phase in (STANDING, PULLED)

    def note_rope(self, key: int, curve) -> None:
        """Remember the shape of the rope under ``key`` (an ArcCurve) for the loss hints."""
        turn = float(sum(abs(k * length) for k, length in zip(curve.curvatures, curve.lengths)))
        chord = math.dist(tuple(curve.origin), tuple(curve.tip))
        self.ropes[key] = RopeNote(turn, float(curve.total_length), chord)

    def on_action(self, tick: int) -> list[Event]:
        """The action key went down."""
        if self.phase == STANDING:
            self.phase = PULLED
            self.pull_tick = tick
            return [Event("released", tick, "the ropes pull")]
        if self.phase == PULLED:
            self.phase = FLYING
            self.let_go_tick = tick
            return [Event("let_go", tick, "let go")]
        return []

    def _watch_swing(self, tick: int, centre: tuple[float, float]) -> None:
        """Track when, while the ropes pull, the character moves fastest towards the goal."""
        last, self._last = self._last, centre
        if self.phase != PULLED or last is None:
            return
        goal = self.level.goal
        aim = ((goal.min[0] + goal.max[0]) / 2 - centre[0], (goal.min[1] + goal.max[1]) / 2 - centre[1])
        distance = math.hypot(*aim) or 1.0
        speed = ((centre[0] - last[0]) * aim[0] + (centre[1] - last[1]) * aim[1]) / (distance * TICK)
        self._speeding_up = self._fastest is not None and speed > self._fastest[1]
        if self._fastest is None or speed > self._fastest[1]:
            self._fastest = (tick, speed)

    def timing(self) -> str:
        """What the let-go's timing says: against the cue if the level has one, else against the swing."""
        if self.pull_tick is None:
            return ""
        if self.let_go_tick is None:
            return "you never let go: press Space again while flying towards the flag"
        cue = self.level.teaching.release_cue
        if cue is not None:
            late = (self.let_go_tick - self.pull_tick) * TICK - cue
            if abs(late) > ON_TIME:
                return f"let go {abs(late):.1f} s too {'late' if late > 0 else 'early'} (watch the cue)"
            return ""
        if self._speeding_up or self._fastest is None:
            return "let go too early: the swing was still speeding up towards the flag"
        late = (self.let_go_tick - self._fastest[0]) * TICK
        if late > ON_TIME:
            return f"let go {late:.1f} s too late: the swing was fastest towards the flag before that"
        return ""

    def check(self, tick: int, centre: tuple[float, float], speed: float) -> list[Event]:
        """Win or lose from the character's centre (px) and speed (px/s) at the end of a tick."""
        if self.finished:
            return []
        self._watch_swing(tick, centre)
        if self.level.goal.contains(centre):
            return self._end(WON, tick, "reached the goal")
        xmin, ymin, xmax, _ = self.level.bounds
        if not (xmin <= centre[0] <= xmax) or centre[1] < ymin:
            side = "off the bottom" if xmin <= centre[0] <= xmax else "out of the side"
            return self._lose(tick, f"fell {side} of the level")
        if self.phase == FLYING:
            self.rest_ticks = self.rest_ticks + 1 if speed < REST_SPEED else 0
            if self.rest_ticks >= REST_TICKS:
                gap = _distance_to_box(centre, self.level.goal.min, self.level.goal.max)
                return self._lose(tick, f"came to rest {gap:.0f} px short of the goal")
        return []

    def _lose(self, tick: int, how: str) -> list[Event]:
        return self._end(LOST, tick, explain_loss(how, self.timing(), list(self.ropes.values())))

    def _end(self, phase: str, tick: int, detail: str) -> list[Event]:
        self.phase = phase
        self.outcome_tick = tick
        return [Event(phase, tick, detail)]


def _distance_to_box(point, low, high) -> float:
    dx = max(low[0] - point[0], 0.0, point[0] - high[0])
    dy = max(low[1] - point[1], 0.0, point[1] - high[1])
    return math.hypot(dx, dy)
