"""Levels: the model, its versioned JSON format, validation, atomic load and save.

Units and frame (a project decision, shared by every ``game.sim`` module)
------------------------------------------------------------------------
- World units are **pixels** in a **y-up** frame: ``x`` to the right, ``y``
  up, gravity typically ``(0, -900)`` px/s^2. Angles are radians,
  counter-clockwise from ``+x``. Masses are in an arbitrary mass unit
  ("kg"); the rope's lineic mass ``rho_s`` is mass per pixel.
- The world advances at a fixed step of 1/60 s (one *tick*), split into
  substeps (a :class:`~game.sim.world.World` parameter, :data:`DEFAULT_SUBSTEPS`
  = 4 of 1/240 s unless asked); pymunk and every rope advance together on each
  substep. pymunk runs single-threaded.
- The app layer draws through a camera transform (y flips there); nothing here
  knows about the screen.

File format (``"format": "springline-level"``, ``"version": "1.0"``)
--------------------------------------------------------------------
One JSON object; keys not listed are an error unless the file's minor version
is newer than :data:`FORMAT_VERSION`, in which case they are kept and written
back on save (at any depth of the objects below). A newer *major* version is
refused.

``name`` (str), ``gravity`` [gx, gy], ``bounds`` [xmin, ymin, xmax, ymax]
(leaving them loses), ``arcs`` {``min``, ``max``, ``default``} (the number of
arcs a stroke may be fitted with), ``rope`` {``rho_s``, ``margin``,
``bound`` ("exact" | "paper"), ``damping``, ``max_length`` (px or null)},
``blocks`` [{``shape``: "box", ``center``, ``size``, ``angle``} or
{``shape``: "polygon", ``points``: [[x, y], ...] convex, counter-clockwise or
not}], each with an optional ``friction``; ``anchors`` [{``position``,
``angle`` (clamp angle, rad) or null (free: the stroke chooses),
``motion`` null or {``amplitude``: [ax, ay], ``period`` s, ``phase`` rad}
(a kinematic anchor moving by ``amplitude * sin(2 pi t / period + phase)``)}];
``character`` {``start`` (centre), ``size`` [w, h], ``mass``, ``hand``
(offset of the hand from the centre), ``walk_speed`` px/s, ``grip`` (largest
horizontal force of the feet, in units of the character's weight)};
``goal`` {``min`` [x, y], ``max`` [x, y]}; ``par_time`` (s or null).

Every number must lie in its range of :data:`RANGES` (inclusive; the editor's
fields use the same table): a level that parses but holds, say, a gravity of
1e308 or a ``rho_s`` of 1e-300 is refused instead of blowing up the physics.
The number of arcs is at most :data:`MAX_ARCS`; a level has at most
:data:`MAX_BLOCKS` blocks and :data:`MAX_ANCHORS` anchors, a polygon at most
:data:`MAX_POLYGON_POINTS` points.

Optional, for stars and teaching (see :class:`Teaching`): ``world`` (1, 2, 3 ...:
which world of the level select the level belongs to, default 1),
``arc_budget`` (the third star: win with a rope of at most this many arcs, or
null), ``ghost`` (a stroke to trace, [[x, y], ...] from an anchor to the hand,
or null), ``walk_to`` (x, px: where to walk the character to before letting the
ropes pull, or null) and ``release_cue`` (seconds after the ropes start
pulling at which to let go, or null). ``rope.drag`` is the rope's air drag as a fraction of
the drag that critically damps its pendulum swing (default 0, none; see
:mod:`game.sim.settling`): internal friction cannot calm the slow,
gravity-held swing of a long rope, drag does. :data:`SHIPPED_ROPE` are the
settings a new level gets and most shipped levels use (ropes settle within 5 s of letting go);
a few keep :data:`SOFT_ROPE`.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import pathlib
import re
import types
from dataclasses import dataclass, field, replace
from typing import Any, Mapping

from ..resources import data_dir
from ..solver.limits import MAX_ARCS
from .atomic_io import write_text_atomic
from ..json_file import load_json, parse_json

FORMAT_NAME = "springline-level"
FORMAT_VERSION = (1, 0)
#: substeps per tick of a World built without ``substeps``
DEFAULT_SUBSTEPS = 4
#: the sandbox's substep count (it has no parameter for it)
SUBSTEPS = DEFAULT_SUBSTEPS
TICK = 1.0 / 60.0

#: most vertices of a polygon block, most blocks and most anchors of a level
MAX_POLYGON_POINTS = 64
MAX_BLOCKS = 1000
MAX_ANCHORS = 100

#: (low, high) of every number of a level, inclusive; several times what a
#: playable level uses, far from where the physics loses its precision
RANGES: Mapping[str, tuple[float, float]] = types.MappingProxyType({
    "coordinate": (-100_000.0, 100_000.0),  # px: bounds, positions, polygon points, goal corners
    "gravity": (-10_000.0, 10_000.0),  # px/s^2, each component (levels use 900)
    "size": (1.0, 20_000.0),  # px: box and character sizes
    "angle": (-1_000.0, 1_000.0),  # rad: block and clamp angles, motion phase
    "friction": (0.0, 10.0),
    "amplitude": (-2_000.0, 2_000.0),  # px: anchor motion, each component
    "period": (0.1, 600.0),  # s: anchor motion
    "rho_s": (1e-6, 10.0),  # mass/px: the rope's lineic mass
    "margin": (1.0, 1_000.0),  # stiffness over the stability threshold (> 1 strictly)
    "damping": (0.0, 100.0),  # the rope's internal friction
    "drag": (0.0, 100.0),  # the rope's air drag, in units of the critical drag of its swing
    "max_length": (1.0, 100_000.0),  # px
    "mass": (0.001, 1_000.0),  # the character's
    "hand": (-1_000.0, 1_000.0),  # px: the hand's offset from the character's centre
    "walk_speed": (0.0, 5_000.0),  # px/s
    "grip": (0.0, 100.0),  # in units of the character's weight
    "par_time": (0.1, 3_600.0),  # s
    "release_cue": (0.001, 60.0),  # s after the ropes start pulling
})

_EMPTY = types.MappingProxyType({})


class LevelError(ValueError):
    """A level that cannot be used; the message is one line naming the problem."""


def _frozen_extra(values: Mapping[str, Any]) -> Mapping[str, Any]:
    return types.MappingProxyType(copy.deepcopy(dict(values))) if values else _EMPTY


# ------------------------------------------------------------------ model
@dataclass(frozen=True)
class Block:
    """A static block: a box (``center``, ``size``, ``angle``) or a convex polygon (``points``)."""

    shape: str = "box"
    center: tuple[float, float] = (0.0, 0.0)
    size: tuple[float, float] = (100.0, 20.0)
    angle: float = 0.0
    points: tuple[tuple[float, float], ...] = ()
    friction: float = 0.9
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)

    @property
    def vertices(self) -> tuple[tuple[float, float], ...]:
        """World vertices (px), counter-clockwise for boxes."""
        if self.shape == "polygon":
            return self.points
        hw, hh = self.size[0] / 2.0, self.size[1] / 2.0
        c, s = math.cos(self.angle), math.sin(self.angle)
        cx, cy = self.center
        return tuple(
            (cx + c * x - s * y, cy + s * x + c * y) for x, y in ((-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh))
        )

    def contains(self, point: tuple[float, float]) -> bool:
        """Whether ``point`` lies strictly inside the block."""
        return _inside_convex(self.vertices, point)


@dataclass(frozen=True)
class AnchorMotion:
    """Sinusoidal motion of a kinematic anchor: ``amplitude * sin(2 pi t / period + phase)``."""

    amplitude: tuple[float, float] = (0.0, 0.0)
    period: float = 2.0
    phase: float = 0.0
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)


@dataclass(frozen=True)
class Anchor:
    """Where a rope may start; ``angle`` None lets the stroke choose the clamp angle."""

    position: tuple[float, float] = (0.0, 0.0)
    angle: float | None = None
    motion: AnchorMotion | None = None
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)


@dataclass(frozen=True)
class Character:
    """The player's body, a box that never rotates."""

    start: tuple[float, float] = (0.0, 0.0)
    size: tuple[float, float] = (28.0, 40.0)
    mass: float = 1.0
    hand: tuple[float, float] = (0.0, 10.0)
    walk_speed: float = 120.0
    grip: float = 1.5
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)


@dataclass(frozen=True)
class Goal:
    """The zone the character's centre must reach."""

    min: tuple[float, float] = (0.0, 0.0)
    max: tuple[float, float] = (50.0, 50.0)
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)

    def contains(self, point: tuple[float, float]) -> bool:
        return self.min[0] <= point[0] <= self.max[0] and self.min[1] <= point[1] <= self.max[1]


@dataclass(frozen=True)
class Teaching:
    """What a level shows and scores beyond its physics (none of it changes the simulation).

    Attributes
    ----------
    world : int
        The world of the level select it belongs to (1, 2, 3 ...).
    arc_budget : int or None
        The third star: a win with a rope of at most this many arcs.
    ghost : tuple of (x, y)
        A stroke to trace (px, from an anchor to the hand); empty for none.
    walk_to : float or None
        Where (x, px) to walk the character to, loading the rope, before the pull (shown on screen).
    release_cue : float or None
        Seconds after the ropes start pulling at which to let go (shown on screen).
    """

    world: int = 1
    arc_budget: int | None = None
    ghost: tuple[tuple[float, float], ...] = ()
    walk_to: float | None = None
    release_cue: float | None = None


@dataclass(frozen=True)
class RopeSettings:
    """How strokes become ropes on this level."""

    rho_s: float = 0.01
    margin: float = 1.5
    bound: str = "exact"
    damping: float = 0.02
    max_length: float | None = None
    drag: float = 0.0
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)


#: the rope settings of a new level in the editor and of most shipped levels (a new level's rope
#: settles within 5 s on them: tests/app/test_editor_defaults_settle.py)
SHIPPED_ROPE = RopeSettings(rho_s=0.0002, margin=60.0, damping=0.2, drag=1.0)
#: the springier rope of the first round, kept by the shipped levels whose searches found no win on
#: :data:`SHIPPED_ROPE` whose rope settles (their solutions need its longer pull; the list is in
#: game/sim/README.md)
SOFT_ROPE = RopeSettings(rho_s=0.0002, margin=20.0, damping=0.1, drag=1.0)


@dataclass(frozen=True)
class Level:
    """A whole level (see the module docstring for the file format)."""

    name: str = "Untitled"
    gravity: tuple[float, float] = (0.0, -900.0)
    bounds: tuple[float, float, float, float] = (0.0, 0.0, 1280.0, 720.0)
    min_arcs: int = 1
    max_arcs: int = 20
    default_arcs: int = 6
    rope: RopeSettings = RopeSettings()
    blocks: tuple[Block, ...] = ()
    anchors: tuple[Anchor, ...] = ()
    character: Character = Character()
    goal: Goal = Goal()
    par_time: float | None = None
    version: tuple[int, int] = FORMAT_VERSION
    teaching: Teaching = Teaching()
    extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)
    arcs_extra: Mapping[str, Any] = field(default_factory=lambda: _EMPTY, compare=False)

    def to_dict(self) -> dict:
        """The JSON object of this level, unknown keys of a newer minor version included."""
        rope = self.rope
        data = {
            "format": FORMAT_NAME,
            "version": f"{self.version[0]}.{self.version[1]}",
            "name": self.name,
            "gravity": list(self.gravity),
            "bounds": list(self.bounds),
            "arcs": _with_extra(
                {"min": self.min_arcs, "max": self.max_arcs, "default": self.default_arcs}, self.arcs_extra
            ),
            "rope": _with_extra(
                {
                    "rho_s": rope.rho_s,
                    "margin": rope.margin,
                    "bound": rope.bound,
                    "damping": rope.damping,
                    "max_length": rope.max_length,
                    # written only when set, so the files from before drag keep their hash
                    **({"drag": rope.drag} if rope.drag else {}),
                },
                rope.extra,
            ),
            "blocks": [_block_dict(block) for block in self.blocks],
            "anchors": [_anchor_dict(anchor) for anchor in self.anchors],
            "character": _with_extra(
                {
                    "start": list(self.character.start),
                    "size": list(self.character.size),
                    "mass": self.character.mass,
                    "hand": list(self.character.hand),
                    "walk_speed": self.character.walk_speed,
                    "grip": self.character.grip,
                },
                self.character.extra,
            ),
            "goal": _with_extra({"min": list(self.goal.min), "max": list(self.goal.max)}, self.goal.extra),
            "par_time": self.par_time,
        }
        data.update(_teaching_dict(self.teaching))
        return _with_extra(data, self.extra)

    def to_json(self) -> str:
        """Indented JSON text (what :func:`save_level` writes)."""
        return json.dumps(self.to_dict(), indent=2, allow_nan=False) + "\n"

    @property
    def content_hash(self) -> str:
        """SHA-256 (hex) of the canonical JSON of the level: what replays are recorded against."""
        canonical = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(canonical.encode("utf-8")).hexdigest()

    def with_changes(self, **changes: Any) -> "Level":
        """A copy with some fields replaced, validated."""
        return level_from_dict(replace(self, **changes).to_dict())


def _with_extra(data: dict, extra: Mapping[str, Any]) -> dict:
    for key, value in extra.items():
        data.setdefault(key, copy.deepcopy(value))
    return data


def _teaching_dict(teaching: Teaching) -> dict:
    # only what differs from the default, so older level files keep their hash
    data: dict[str, Any] = {}
    if teaching.world != Teaching.world:
        data["world"] = teaching.world
    if teaching.arc_budget is not None:
        data["arc_budget"] = teaching.arc_budget
    if teaching.ghost:
        data["ghost"] = [list(p) for p in teaching.ghost]
    if teaching.walk_to is not None:
        data["walk_to"] = teaching.walk_to
    if teaching.release_cue is not None:
        data["release_cue"] = teaching.release_cue
    return data


def _read_teaching(r: "_Reader", max_arcs: int) -> Teaching:
    world = r.integer("world", 1)
    if not 1 <= world <= 9:
        raise LevelError("world must be a whole number from 1 to 9")
    budget = r.raw("arc_budget", None)
    if budget is not None:
        budget = r.integer_value(budget, "arc_budget")
        if not 1 <= budget <= max_arcs:
            raise LevelError(f"arc_budget must be from 1 to arcs.max ({max_arcs})")
    raw_ghost = r.raw("ghost", None)
    ghost: tuple = ()
    if raw_ghost is not None:
        if not isinstance(raw_ghost, list) or not 2 <= len(raw_ghost) <= 2000:
            raise LevelError("ghost must list 2 to 2000 points")
        ghost = tuple(_vector(p, f"ghost[{i}]", within="coordinate") for i, p in enumerate(raw_ghost))
    walk_to = r.number("walk_to", None, within="coordinate")
    cue = r.number("release_cue", None, within="release_cue")
    return Teaching(world, budget, ghost, walk_to, cue)


def _block_dict(block: Block) -> dict:
    if block.shape == "polygon":
        data = {"shape": "polygon", "points": [list(p) for p in block.points]}
    else:
        data = {"shape": "box", "center": list(block.center), "size": list(block.size), "angle": block.angle}
    data["friction"] = block.friction
    return _with_extra(data, block.extra)


def _anchor_dict(anchor: Anchor) -> dict:
    motion = None
    if anchor.motion is not None:
        m = anchor.motion
        motion = _with_extra({"amplitude": list(m.amplitude), "period": m.period, "phase": m.phase}, m.extra)
    return _with_extra({"position": list(anchor.position), "angle": anchor.angle, "motion": motion}, anchor.extra)


# ------------------------------------------------------------ validation
class _Reader:
    """Pops typed values out of one JSON object, naming the path in every error."""

    def __init__(self, data: Any, where: str, keep_unknown: bool):
        if not isinstance(data, Mapping):
            raise LevelError(f"{where} must be a JSON object")
        self.data = dict(data)
        self.where = where
        self.keep_unknown = keep_unknown

    def _name(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def raw(self, key: str, default: Any = ..., *, required: bool = False) -> Any:
        if key not in self.data:
            if required or default is ...:
                raise LevelError(f"{self._name(key)} is missing")
            return default
        return self.data.pop(key)

    def number(self, key: str, default: Any = ..., *, within: str) -> Any:
        value = self.raw(key, default)
        if value is None and default is None:
            return None
        return _number(value, self._name(key), within=within)

    def vector(self, key: str, default: Any = ..., *, within: str, size: int = 2) -> tuple:
        value = self.raw(key, default)
        return _vector(value, self._name(key), within=within, size=size)

    def integer(self, key: str, default: Any = ...) -> int:
        return self.integer_value(self.raw(key, default), key)

    def integer_value(self, value: Any, key: str) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise LevelError(f"{self._name(key)} must be a whole number")
        return value

    def text(self, key: str, default: Any = ...) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise LevelError(f"{self._name(key)} must be text")
        return value

    def child(self, key: str, default: Any = ...) -> "_Reader":
        return _Reader(self.raw(key, default), self._name(key), self.keep_unknown)

    def items(self, key: str, most: int) -> list["_Reader"]:
        value = self.raw(key, [])
        if not isinstance(value, list):
            raise LevelError(f"{self._name(key)} must be a list")
        if len(value) > most:
            raise LevelError(f"{self._name(key)} must list at most {most} items")
        return [_Reader(item, f"{self._name(key)}[{i}]", self.keep_unknown) for i, item in enumerate(value)]

    def rest(self) -> Mapping[str, Any]:
        """Unknown keys: kept for a newer minor version, an error otherwise."""
        if self.data and not self.keep_unknown:
            key = sorted(self.data)[0]
            raise LevelError(f"unknown key {self._name(key)!r}")
        return _frozen_extra(self.data)


def _number(value: Any, name: str, *, within: str) -> float:
    """``value`` as a float in ``RANGES[within]``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise LevelError(f"{name} must be a number")
    low, high = RANGES[within]
    # compared before float(): an integer too large for a float is out of range, not an OverflowError
    if not low <= value <= high:
        raise LevelError(f"{name} must be from {low:g} to {high:g}")
    return float(value)


def _vector(value: Any, name: str, *, within: str, size: int = 2) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != size:
        raise LevelError(f"{name} must be a list of {size} numbers")
    return tuple(_number(v, f"{name}[{i}]", within=within) for i, v in enumerate(value))


def _parse_version(value: Any) -> tuple[int, int]:
    # ASCII digits only: str.isdigit() also accepts "¹", which int() refuses
    if not isinstance(value, str) or not re.fullmatch(r"[0-9]{1,6}\.[0-9]{1,6}", value):
        raise LevelError('version must be text like "1.0"')
    major, minor = value.split(".")
    version = (int(major), int(minor))
    if version[0] != FORMAT_VERSION[0]:
        raise LevelError(
            f"level format {value} is not supported (this game reads {FORMAT_VERSION[0]}.x)"
        )
    return version


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _is_convex(points) -> bool:
    n = len(points)
    signs = set()
    for i in range(n):
        c = _cross(points[i], points[(i + 1) % n], points[(i + 2) % n])
        if c != 0.0:
            signs.add(c > 0.0)
    return len(signs) == 1


def _polygon_area(points) -> float:
    return 0.5 * sum(
        points[i][0] * points[(i + 1) % len(points)][1] - points[(i + 1) % len(points)][0] * points[i][1]
        for i in range(len(points))
    )


def _inside_convex(vertices, point) -> bool:
    n = len(vertices)
    signs = [_cross(vertices[i], vertices[(i + 1) % n], point) for i in range(n)]
    return all(s > 0.0 for s in signs) or all(s < 0.0 for s in signs)


def _read_block(r: _Reader) -> Block:
    shape = r.text("shape", "box")
    friction = r.number("friction", 0.9, within="friction")
    if shape == "box":
        block = Block(
            "box", r.vector("center", within="coordinate"), r.vector("size", within="size"),
            r.number("angle", 0.0, within="angle"), (), friction, r.rest(),
        )
    elif shape == "polygon":
        raw = r.raw("points")
        if not isinstance(raw, list) or len(raw) < 3:
            raise LevelError(f"{r.where}.points must list at least 3 points")
        if len(raw) > MAX_POLYGON_POINTS:
            raise LevelError(f"{r.where}.points must list at most {MAX_POLYGON_POINTS} points")
        points = tuple(_vector(p, f"{r.where}.points[{i}]", within="coordinate") for i, p in enumerate(raw))
        if not _is_convex(points) or abs(_polygon_area(points)) < 1.0:
            raise LevelError(f"{r.where}.points must form a convex polygon with some area")
        block = Block("polygon", (0.0, 0.0), (0.0, 0.0), 0.0, points, friction, r.rest())
    else:
        raise LevelError(f'{r.where}.shape must be "box" or "polygon", not {shape!r}')
    return block


def _read_anchor(r: _Reader) -> Anchor:
    position = r.vector("position", within="coordinate")
    angle = r.number("angle", None, within="angle")
    motion = None
    raw_motion = r.raw("motion", None)
    if raw_motion is not None:
        m = _Reader(raw_motion, f"{r.where}.motion", r.keep_unknown)
        motion = AnchorMotion(
            m.vector("amplitude", within="amplitude"), m.number("period", within="period"),
            m.number("phase", 0.0, within="angle"), m.rest(),
        )
    return Anchor(position, angle, motion, r.rest())


def level_from_dict(data: Any) -> Level:
    """Validate a parsed JSON object and build the :class:`Level`.

    Raises
    ------
    LevelError
        With a one-line message naming the first problem.
    """
    if not isinstance(data, Mapping):
        raise LevelError("a level must be a JSON object")
    if data.get("format") != FORMAT_NAME:
        raise LevelError(f'not a level file (expected "format": "{FORMAT_NAME}")')
    version = _parse_version(data.get("version"))
    r = _Reader(data, "", keep_unknown=version[1] > FORMAT_VERSION[1])
    r.raw("format")
    r.raw("version")
    name = r.text("name")
    if not name.strip():
        raise LevelError("name must not be empty")
    gravity = r.vector("gravity", within="gravity")
    bounds = r.vector("bounds", within="coordinate", size=4)
    if not (bounds[0] < bounds[2] and bounds[1] < bounds[3]):
        raise LevelError("bounds must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax")
    arcs = r.child("arcs")
    min_arcs, max_arcs = arcs.integer("min"), arcs.integer("max")
    default_arcs = arcs.integer("default", min_arcs)
    if not 1 <= min_arcs <= default_arcs <= max_arcs <= MAX_ARCS:
        raise LevelError(f"arcs must satisfy 1 <= min <= default <= max <= {MAX_ARCS}")
    arcs_extra = arcs.rest()
    rr = r.child("rope", {})
    bound = rr.text("bound", "exact")
    if bound not in ("exact", "paper"):
        raise LevelError(f'rope.bound must be "exact" or "paper", not {bound!r}')
    rope = RopeSettings(
        rho_s=rr.number("rho_s", RopeSettings.rho_s, within="rho_s"),
        margin=rr.number("margin", RopeSettings.margin, within="margin"),
        bound=bound,
        damping=rr.number("damping", RopeSettings.damping, within="damping"),
        max_length=rr.number("max_length", None, within="max_length"),
        drag=rr.number("drag", RopeSettings.drag, within="drag"),
    )
    if rope.margin <= 1.0:
        raise LevelError("rope.margin must be > 1 (a margin of 1 is only marginally stable)")
    rope = replace(rope, extra=rr.rest())
    blocks = tuple(_read_block(item) for item in r.items("blocks", MAX_BLOCKS))
    anchors = tuple(_read_anchor(item) for item in r.items("anchors", MAX_ANCHORS))
    cr = r.child("character")
    character = Character(
        start=cr.vector("start", within="coordinate"),
        size=cr.vector("size", Character.size, within="size"),
        mass=cr.number("mass", Character.mass, within="mass"),
        hand=cr.vector("hand", Character.hand, within="hand"),
        walk_speed=cr.number("walk_speed", Character.walk_speed, within="walk_speed"),
        grip=cr.number("grip", Character.grip, within="grip"),
    )
    character = replace(character, extra=cr.rest())
    gr = r.child("goal")
    goal_min, goal_max = gr.vector("min", within="coordinate"), gr.vector("max", within="coordinate")
    if not (goal_min[0] < goal_max[0] and goal_min[1] < goal_max[1]):
        raise LevelError("goal.min must be below and left of goal.max")
    goal = Goal(goal_min, goal_max, gr.rest())
    par_time = r.number("par_time", None, within="par_time")
    teaching = _read_teaching(r, max_arcs)
    return Level(
        name, gravity, bounds, min_arcs, max_arcs, default_arcs, rope, blocks, anchors, character, goal, par_time,
        version, teaching, r.rest(), arcs_extra,
    )


def goal_platform_problems(level: Level) -> list[str]:
    """Blocks the goal sits on whose top it does not cover (landing there would lose), one line each.

    Kept apart from :func:`level_problems` for the editor's checks, which call
    :func:`goal_platform_blocks` to mark the block (``game/app/editor/validation.py``);
    every shipped level passes it.
    """
    return [what.format(block=f"block {i}") for i, what in goal_platform_blocks(level)]


def goal_platform_blocks(level: Level) -> list[tuple[int, str]]:
    """(block index, what is wrong) for each block the goal sits on whose top it does not cover.

    A block is the goal's platform when its top lies under the goal (overlapping
    it sideways, at most one character height below its bottom). The goal must
    then reach half a character past each end of that top, and the centre of a
    character standing on it (the top plus half its height) must be inside.
    The text names the block as ``{block}`` (a format field: its caller numbers blocks its own way).
    """
    problems = []
    width, height = level.character.size
    low, high = level.goal.min, level.goal.max
    for i, block in enumerate(level.blocks):
        xs = [p[0] for p in block.vertices]
        top = max(p[1] for p in block.vertices)
        left, right = min(xs), max(xs)
        if right <= low[0] or left >= high[0] or not low[1] - height <= top <= high[1]:
            continue
        standing = top + height / 2
        if left - width / 2 < low[0] or right + width / 2 > high[0]:
            problems.append((i, "the goal does not cover the top of {block}: it should span x "
                                f"{left - width / 2:.0f} to {right + width / 2:.0f}"))
        elif not low[1] <= standing <= high[1]:
            problems.append((i, f"a character standing on {{block}} (centre y {standing:.0f}) is not in the goal"))
    return problems


def level_problems(level: Level) -> list[str]:
    """Design problems that still leave a loadable level (for the editor), one line each."""
    problems = []
    xmin, ymin, xmax, ymax = level.bounds
    inside = lambda p: xmin <= p[0] <= xmax and ymin <= p[1] <= ymax  # noqa: E731
    c = level.character
    if not inside(c.start):
        problems.append("the character starts outside the level bounds")
    corners = [(c.start[0] + sx * c.size[0] / 2, c.start[1] + sy * c.size[1] / 2) for sx in (-1, 1) for sy in (-1, 1)]
    for i, block in enumerate(level.blocks):
        if block.contains(c.start) or any(block.contains(p) for p in corners):
            problems.append(f"the character overlaps block {i}")
        for j, anchor in enumerate(level.anchors):
            if block.contains(anchor.position):
                problems.append(f"anchor {j} is inside block {i}")
    if not (inside(level.goal.min) and inside(level.goal.max)):
        problems.append("the goal is not inside the level bounds")
    if not level.anchors:
        problems.append("the level has no anchor to draw a rope from")
    hand = (c.start[0] + c.hand[0], c.start[1] + c.hand[1])
    if level.rope.max_length is not None and level.anchors:
        nearest = min(math.dist(a.position, hand) for a in level.anchors)
        if nearest > level.rope.max_length:
            problems.append("no rope of the allowed length can reach the character's hand")
    return problems


# ------------------------------------------------------------- load/save
def level_from_json(text: str) -> Level:
    """Parse and validate level JSON text."""
    return level_from_dict(parse_json(text, LevelError))


def load_level(path: str | os.PathLike) -> Level:
    """Read and validate a level file.

    Raises
    ------
    LevelError
        One line: ``<file>: <problem>``.
    """
    return load_json(path, LevelError, "level", level_from_dict)


def save_level(level: Level, path: str | os.PathLike) -> None:
    """Write ``level`` atomically (re-validated first); raises AtomicWriteError or LevelError."""
    level_from_dict(level.to_dict())
    write_text_atomic(path, level.to_json())


def default_levels_dir() -> pathlib.Path:
    """The game's ``levels/`` folder (the repository's, or the installed package's)."""
    return data_dir("levels")


def list_levels(folder: str | os.PathLike | None = None) -> list[pathlib.Path]:
    """Level files of ``folder`` (default :func:`default_levels_dir`), in play order (sorted names)."""
    root = pathlib.Path(folder) if folder is not None else default_levels_dir()
    return sorted(root.glob("*.json"))
