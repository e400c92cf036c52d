"""The rope-jump rules (paper section 7) as a small phase machine, and its events.

Phases: ``standing`` (the character stands on its block, holds its ropes,
left/right walk it and load the ropes; ropes may be drawn) -> first action
press -> ``pulled`` (the feet let go of the ground: the ropes pull the
character) -> second press -> ``flying`` (the hands let go of the ropes) ->
``won`` (the character's centre is in the goal zone) or ``lost`` (it left the
level's bounds, sideways or below, or came to rest outside the goal after
letting go). ``won`` and ``lost`` are final until a retry rebuilds the world.

The machine holds no physics: the world reports what happened and applies
what the machine decides.
"""

from __future__ import annotations

from dataclasses import dataclass

from .level import Level

STANDING, PULLED, FLYING, WON, LOST = "standing", "pulled", "flying", "won", "lost"
PHASES = (STANDING, PULLED, FLYING, WON, LOST)

#: speed (px/s) below which a flying character counts as at rest
REST_SPEED = 4.0
#: ticks at rest outside the goal, after letting go, before the level is lost
REST_TICKS = 90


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
    """

    kind: str
    tick: int
    detail: str = ""
    rope: int | None = None


class Rules:
    """Phase of one attempt at a level."""

    def __init__(self, level: Level):
        self.level = level
        self.phase = STANDING
        self.rest_ticks = 0
        self.outcome_tick: int | None = None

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

    def on_action(self, tick: int) -> list[Event]:
        """The action key went down."""
        if self.phase == STANDING:
            self.phase = PULLED
            return [Event("released", tick, "the ropes pull")]
        if self.phase == PULLED:
            self.phase = FLYING
            return [Event("let_go", tick, "let go")]
        return []

    def check(self, tick: int, centre: tuple[float, float], speed: float) -> list[Event]:
        """Win or lose from the character's centre (px) and speed (px/s) at the end of a tick."""
        if self.finished:
            return []
        if self.level.goal.contains(centre):
            return self._end(WON, tick, "reached the goal")
        xmin, ymin, xmax, _ = self.level.bounds
        if not (xmin <= centre[0] <= xmax) or centre[1] < ymin:
            return self._end(LOST, tick, "fell out of the level")
        if self.phase == FLYING:
            self.rest_ticks = self.rest_ticks + 1 if speed < REST_SPEED else 0
            if self.rest_ticks >= REST_TICKS:
                return self._end(LOST, tick, "came to rest short of the goal")
        return []

    def _end(self, phase: str, tick: int, detail: str) -> list[Event]:
        self.phase = phase
        self.outcome_tick = tick
        return [Event(phase, tick, detail)]
