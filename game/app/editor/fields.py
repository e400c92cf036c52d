"""The property panel's fields: a label, the value as text, and how typed text becomes a command.

:func:`level_fields` are the level's settings (name, par time, gravity, arcs
allowed, the rope's stiffness margin, density ``rho_s`` and damping, longest
rope, size); :func:`selection_fields` are those of the one selected thing
(position, size, angle; an anchor's clamp angle and motion; the climber's
mass; goal corners). Angles are shown and typed in degrees, lengths in world
pixels, times in seconds; "none" clears an optional value (par time, longest
rope) and "free" frees an anchor's clamp; an anchor moves once it has an
amplitude. Values outside their range (:mod:`.limits`) are refused. A bad
entry raises ValueError with a one-line message for the status line. No
pygame here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from game.sim.level import AnchorMotion, Level

from .limits import LIMITS
from .model import (
    ANCHOR, BLOCK, CHARACTER, GOAL, Command, Move, PlaceCharacter, Ref, SetAnchorAngle, SetAnchorMotion, SetBox,
    SetGoal, SetSetting,
)

NONE_WORDS = ("", "none", "-", "off")


@dataclass(frozen=True)
class Field:
    """One editable line of the panel."""

    key: str
    label: str
    text: str
    parse: Callable[[str], Command]


def _number(text: str, what: str, limit: str) -> float:
    """The typed number, inside the range ``LIMITS[limit]``."""
    try:
        value = float(text.strip())
    except ValueError:
        raise ValueError(f"{what}: type a number, not {text.strip()!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{what}: type a finite number")
    return LIMITS[limit].check(value, what)


def _whole(text: str, what: str, limit: str) -> int:
    value = _number(text, what, limit)
    if value != int(value):
        raise ValueError(f"{what}: type a whole number")
    return int(value)


def _optional(text: str, what: str, limit: str) -> float | None:
    return None if text.strip().lower() in NONE_WORDS else _number(text, what, limit)


def fmt(value: float | None, none: str = "none") -> str:
    """A number as the panel shows it: up to 2 decimals, no trailing zeros."""
    if value is None:
        return none
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text == "-0" else text


def level_fields(level: Level) -> list[Field]:
    """The level's own settings."""
    g = level.gravity
    arcs = (level.min_arcs, level.max_arcs, level.default_arcs)
    b = level.bounds

    def arcs_field(slot: int, label: str) -> Field:
        def parse(text: str) -> Command:
            values = list(arcs)
            values[slot] = _whole(text, label, "arcs")
            return SetSetting("arcs", tuple(values))

        return Field(f"arcs.{slot}", label, str(arcs[slot]), parse)

    def name(text: str) -> Command:
        if not text.strip():
            raise ValueError("name: the level needs a name")
        return SetSetting("name", text.strip())

    return [
        Field("name", "Name", level.name, name),
        Field("par_time", "Par time (s)", fmt(level.par_time),
              lambda t: SetSetting("par_time", _optional(t, "par time", "par_time"))),
        Field("gravity.x", "Gravity x", fmt(g[0]),
              lambda t: SetSetting("gravity", (_number(t, "gravity x", "gravity"), g[1]))),
        Field("gravity.y", "Gravity y", fmt(g[1]),
              lambda t: SetSetting("gravity", (g[0], _number(t, "gravity y", "gravity")))),
        arcs_field(0, "Arcs min"),
        arcs_field(1, "Arcs max"),
        arcs_field(2, "Arcs default"),
        Field("margin", "Stiffness margin", fmt(level.rope.margin),
              lambda t: SetSetting("margin", _number(t, "margin", "margin"))),
        Field("rho_s", "Rope density", f"{level.rope.rho_s:g}",
              lambda t: SetSetting("rho_s", _number(t, "rope density", "rho_s"))),
        Field("damping", "Rope damping", f"{level.rope.damping:g}",
              lambda t: SetSetting("damping", _number(t, "rope damping", "damping"))),
        Field("drag", "Rope air drag", f"{level.rope.drag:g}",
              lambda t: SetSetting("drag", _number(t, "rope air drag", "drag"))),
        Field("max_length", "Longest rope (px)", fmt(level.rope.max_length),
              lambda t: SetSetting("max_length", _optional(t, "longest rope", "max_length"))),
        Field("bounds.w", "Level width", fmt(b[2] - b[0]),
              lambda t: SetSetting("bounds", (b[0], b[1], b[0] + _number(t, "width", "level size"), b[3]))),
        Field("bounds.h", "Level height", fmt(b[3] - b[1]),
              lambda t: SetSetting("bounds", (b[0], b[1], b[2], b[1] + _number(t, "height", "level size")))),
    ]


def _position_fields(ref: Ref, position, make) -> list[Field]:
    x, y = position
    return [
        Field("x", "x", fmt(x), lambda t: make((_number(t, "x", "position"), y))),
        Field("y", "y", fmt(y), lambda t: make((x, _number(t, "y", "position")))),
    ]


def selection_fields(level: Level, selection: tuple[Ref, ...]) -> list[Field]:
    """Fields of the selected thing (none for an empty or multiple selection)."""
    if len(selection) != 1:
        return []
    ref = selection[0]
    if ref.kind == BLOCK:
        block = level.blocks[ref.index]
        if block.shape == "polygon":
            xs, ys = zip(*block.points)
            centre = (sum(xs) / len(xs), sum(ys) / len(ys))
            return _position_fields(ref, centre, lambda p: Move((ref,), (p[0] - centre[0], p[1] - centre[1])))
        c, s, a = block.center, block.size, block.angle
        fields = _position_fields(ref, c, lambda p: SetBox(ref.index, p, s, a))
        return fields + [
            Field("w", "width", fmt(s[0]), lambda t: SetBox(ref.index, c, (_number(t, "width", "size"), s[1]), a)),
            Field("h", "height", fmt(s[1]), lambda t: SetBox(ref.index, c, (s[0], _number(t, "height", "size")), a)),
            Field("angle", "angle (deg)", fmt(math.degrees(a)),
                  lambda t: SetBox(ref.index, c, s, math.radians(_number(t, "angle", "angle")))),
        ]
    if ref.kind == ANCHOR:
        anchor = level.anchors[ref.index]
        p = anchor.position

        def clamp(text: str) -> Command:
            if text.strip().lower() in ("free", "none", ""):
                return SetAnchorAngle(ref.index, None)
            return SetAnchorAngle(ref.index, math.radians(_number(text, "clamp angle", "angle")))

        move = lambda q: Move((ref,), (q[0] - p[0], q[1] - p[1]))  # noqa: E731
        clamp_text = "free" if anchor.angle is None else fmt(math.degrees(anchor.angle))
        return _position_fields(ref, p, move) + [Field("clamp", "clamp (deg)", clamp_text, clamp)] + \
            _motion_fields(ref.index, anchor.motion)
    if ref.kind == CHARACTER:
        character = level.character
        return _position_fields(ref, character.start, PlaceCharacter) + [
            Field("mass", "mass", f"{character.mass:g}", lambda t: SetSetting("mass", _number(t, "mass", "mass")))]
    if ref.kind == GOAL:
        lo, hi = level.goal.min, level.goal.max
        return [
            Field("min.x", "left", fmt(lo[0]), lambda t: SetGoal((_number(t, "left", "position"), lo[1]), hi)),
            Field("min.y", "bottom", fmt(lo[1]), lambda t: SetGoal((lo[0], _number(t, "bottom", "position")), hi)),
            Field("max.x", "right", fmt(hi[0]), lambda t: SetGoal(lo, (_number(t, "right", "position"), hi[1]))),
            Field("max.y", "top", fmt(hi[1]), lambda t: SetGoal(lo, (hi[0], _number(t, "top", "position")))),
        ]
    return []


def _motion_fields(index: int, motion: AnchorMotion | None) -> list[Field]:
    """An anchor's motion ``amplitude * sin(2 pi t / period + phase)``: zero amplitude holds it still."""
    shown = motion or AnchorMotion()
    (ax, ay), period, phase = shown.amplitude, shown.period, shown.phase

    def amplitude(new: tuple[float, float]) -> Command:
        moving = new != (0.0, 0.0)
        return SetAnchorMotion(index, AnchorMotion(new, period, phase) if moving else None)

    def timing(what: str, period: float, phase: float) -> Command:
        if motion is None:
            raise ValueError(f"{what}: give the anchor an amplitude first (moves x or moves y)")
        return SetAnchorMotion(index, AnchorMotion(motion.amplitude, period, phase))

    return [
        Field("motion.x", "moves x (px)", fmt(ax), lambda t: amplitude((_number(t, "moves x", "amplitude"), ay))),
        Field("motion.y", "moves y (px)", fmt(ay), lambda t: amplitude((ax, _number(t, "moves y", "amplitude")))),
        Field("motion.period", "period (s)", fmt(period),
              lambda t: timing("period", _number(t, "period", "period"), phase)),
        Field("motion.phase", "phase (deg)", fmt(math.degrees(phase)),
              lambda t: timing("phase", period, math.radians(_number(t, "phase", "angle")))),
    ]
