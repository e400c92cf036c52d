"""The editing model: commands on an immutable :class:`~game.sim.level.Level`, with undo and redo.

Every edit is a :class:`Command`, a frozen value whose :meth:`Command.apply`
maps one level to the next; the result is re-validated by the world's
format (:func:`game.sim.level.level_from_dict`), so an edit that would make
an unloadable level raises :class:`~game.sim.level.LevelError` and changes
nothing. :class:`History` keeps the levels before each applied command, so
undo and redo are exact (no inverse commands to get wrong). Nothing here
imports pygame: the model is tested without a window.

Things on a level are named by :class:`Ref` (a kind and an index): blocks and
anchors by their index in the level's tuples, the character and the goal
(one each) by index 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable

from game.sim.level import Anchor, AnchorMotion, Block, Level, level_from_dict

BLOCK, ANCHOR, CHARACTER, GOAL = "block", "anchor", "character", "goal"
KINDS = (BLOCK, ANCHOR, CHARACTER, GOAL)


@dataclass(frozen=True, order=True)
class Ref:
    """One thing on the level: ``kind`` in :data:`KINDS` and its ``index``."""

    kind: str
    index: int = 0


CHARACTER_REF = Ref(CHARACTER)
GOAL_REF = Ref(GOAL)

Point = tuple[float, float]


def checked(level: Level) -> Level:
    """``level`` round-tripped through the file format's validation (raises LevelError)."""
    return level_from_dict(level.to_dict())


def _rotate(point: Point, pivot: Point, angle: float) -> Point:
    c, s = math.cos(angle), math.sin(angle)
    x, y = point[0] - pivot[0], point[1] - pivot[1]
    return (pivot[0] + c * x - s * y, pivot[1] + s * x + c * y)


def _scale(point: Point, pivot: Point, factor: float) -> Point:
    return (pivot[0] + factor * (point[0] - pivot[0]), pivot[1] + factor * (point[1] - pivot[1]))


def _shift(point: Point, delta: Point) -> Point:
    return (point[0] + delta[0], point[1] + delta[1])


def _anchor_at(level: Level, index: int) -> Anchor:
    if not 0 <= index < len(level.anchors):
        raise IndexError(f"there is no anchor {index}")
    return level.anchors[index]


def _block_at(level: Level, index: int) -> Block:
    if not 0 <= index < len(level.blocks):
        raise IndexError(f"there is no block {index}")
    return level.blocks[index]


def _with_block(level: Level, index: int, block: Block) -> Level:
    blocks = list(level.blocks)
    blocks[index] = block
    return replace(level, blocks=tuple(blocks))


def _with_anchor(level: Level, index: int, anchor: Anchor) -> Level:
    anchors = list(level.anchors)
    anchors[index] = anchor
    return replace(level, anchors=tuple(anchors))


def _map_points(level: Level, refs: Iterable[Ref], fn, angle: float = 0.0, factor: float = 1.0) -> Level:
    """Apply the point map ``fn`` to every referenced thing (rotating boxes by ``angle``, scaling by ``factor``)."""
    for ref in sorted(set(refs)):
        if ref.kind == BLOCK:
            block = _block_at(level, ref.index)
            if block.shape == "polygon":
                block = replace(block, points=tuple(fn(p) for p in block.points))
            else:
                size = (block.size[0] * factor, block.size[1] * factor)
                block = replace(block, center=fn(block.center), size=size, angle=block.angle + angle)
            level = _with_block(level, ref.index, block)
        elif ref.kind == ANCHOR:
            anchor = _anchor_at(level, ref.index)
            clamp = None if anchor.angle is None else anchor.angle + angle
            level = _with_anchor(level, ref.index, replace(anchor, position=fn(anchor.position), angle=clamp))
        elif ref.kind == CHARACTER:
            level = replace(level, character=replace(level.character, start=fn(level.character.start)))
        elif ref.kind == GOAL:
            goal = level.goal
            centre = fn(((goal.min[0] + goal.max[0]) / 2.0, (goal.min[1] + goal.max[1]) / 2.0))
            half = ((goal.max[0] - goal.min[0]) * factor / 2.0, (goal.max[1] - goal.min[1]) * factor / 2.0)
            level = replace(level, goal=replace(
                goal, min=(centre[0] - half[0], centre[1] - half[1]), max=(centre[0] + half[0], centre[1] + half[1])
            ))
        else:
            raise ValueError(f"unknown kind {ref.kind!r}")
    return level


# ------------------------------------------------------------- commands
@dataclass(frozen=True)
class Command:
    """An edit; subclasses implement :meth:`change`, :meth:`apply` validates its result."""

    @property
    def label(self) -> str:
        """What the edit did, for the status line ("moved 2 things")."""
        return type(self).__name__.lower()

    def change(self, level: Level) -> Level:
        raise NotImplementedError

    def apply(self, level: Level) -> Level:
        """The edited level (validated; raises LevelError or IndexError and changes nothing)."""
        return checked(self.change(level))


@dataclass(frozen=True)
class AddBlock(Command):
    block: Block

    @property
    def label(self) -> str:
        return f"added a {self.block.shape}"

    def change(self, level: Level) -> Level:
        return replace(level, blocks=level.blocks + (self.block,))


@dataclass(frozen=True)
class AddAnchor(Command):
    anchor: Anchor

    label = "added an anchor"

    def change(self, level: Level) -> Level:
        return replace(level, anchors=level.anchors + (self.anchor,))


@dataclass(frozen=True)
class Delete(Command):
    """Remove blocks and anchors (the character and the goal always exist and are skipped)."""

    refs: tuple[Ref, ...]

    @property
    def label(self) -> str:
        return f"deleted {_count(r for r in self.refs if r.kind in (BLOCK, ANCHOR))}"

    def change(self, level: Level) -> Level:
        gone = set(self.refs)
        if not any(r.kind in (BLOCK, ANCHOR) for r in gone):
            raise ValueError("the character and the goal cannot be deleted, only moved")
        for ref in gone:
            if ref.kind == BLOCK:
                _block_at(level, ref.index)
            elif ref.kind == ANCHOR:
                _anchor_at(level, ref.index)
        blocks = tuple(b for i, b in enumerate(level.blocks) if Ref(BLOCK, i) not in gone)
        anchors = tuple(a for i, a in enumerate(level.anchors) if Ref(ANCHOR, i) not in gone)
        return replace(level, blocks=blocks, anchors=anchors)


@dataclass(frozen=True)
class Duplicate(Command):
    """Copies of the selected blocks and anchors, shifted by ``offset`` (px), appended after the others."""

    refs: tuple[Ref, ...]
    offset: Point

    @property
    def label(self) -> str:
        return f"duplicated {_count(r for r in self.refs if r.kind in (BLOCK, ANCHOR))}"

    def change(self, level: Level) -> Level:
        blocks = [Ref(BLOCK, i) for i in sorted(r.index for r in set(self.refs) if r.kind == BLOCK)]
        anchors = [Ref(ANCHOR, i) for i in sorted(r.index for r in set(self.refs) if r.kind == ANCHOR)]
        if not blocks and not anchors:
            raise ValueError("only blocks and anchors can be duplicated")
        copies = _map_points(level, blocks + anchors, lambda p: _shift(p, self.offset))
        return replace(
            level,
            blocks=level.blocks + tuple(copies.blocks[r.index] for r in blocks),
            anchors=level.anchors + tuple(copies.anchors[r.index] for r in anchors),
        )

    def new_refs(self, level: Level) -> tuple[Ref, ...]:
        """The copies, in ``level`` after this command."""
        n_blocks = sum(1 for r in set(self.refs) if r.kind == BLOCK)
        n_anchors = sum(1 for r in set(self.refs) if r.kind == ANCHOR)
        return tuple(Ref(BLOCK, i) for i in range(len(level.blocks) - n_blocks, len(level.blocks))) + tuple(
            Ref(ANCHOR, i) for i in range(len(level.anchors) - n_anchors, len(level.anchors)))


@dataclass(frozen=True)
class Move(Command):
    """Move several things together by ``delta`` (px)."""

    refs: tuple[Ref, ...]
    delta: Point

    @property
    def label(self) -> str:
        return f"moved {_count(self.refs)}"

    def change(self, level: Level) -> Level:
        return _map_points(level, self.refs, lambda p: _shift(p, self.delta))


@dataclass(frozen=True)
class Rotate(Command):
    """Turn things by ``angle`` (rad, counter-clockwise) about ``pivot``; clamp angles turn with their anchors."""

    refs: tuple[Ref, ...]
    angle: float
    pivot: Point

    @property
    def label(self) -> str:
        return f"rotated {_count(self.refs)} by {math.degrees(self.angle):.0f} deg"

    def change(self, level: Level) -> Level:
        return _map_points(level, self.refs, lambda p: _rotate(p, self.pivot, self.angle), angle=self.angle)


@dataclass(frozen=True)
class Scale(Command):
    """Scale things by ``factor`` about ``pivot`` (blocks and the goal grow, points spread)."""

    refs: tuple[Ref, ...]
    factor: float
    pivot: Point

    @property
    def label(self) -> str:
        return f"scaled {_count(self.refs)} by {self.factor:.2f}"

    def change(self, level: Level) -> Level:
        if not self.factor > 0.0:
            raise ValueError("a scale factor must be > 0")
        return _map_points(level, self.refs, lambda p: _scale(p, self.pivot, self.factor), factor=self.factor)


@dataclass(frozen=True)
class SetBox(Command):
    """Give box ``index`` a new centre, size (px) and angle (rad): a resize or a rotation."""

    index: int
    center: Point
    size: Point
    angle: float

    label = "reshaped a box"

    def change(self, level: Level) -> Level:
        block = _block_at(level, self.index)
        if block.shape != "box":
            raise ValueError(f"block {self.index} is a polygon, not a box")
        return _with_block(level, self.index, replace(block, center=self.center, size=self.size, angle=self.angle))


@dataclass(frozen=True)
class SetPolygon(Command):
    """Give polygon ``index`` new vertices (must stay convex)."""

    index: int
    points: tuple[Point, ...]

    label = "reshaped a polygon"

    def change(self, level: Level) -> Level:
        block = _block_at(level, self.index)
        if block.shape != "polygon":
            raise ValueError(f"block {self.index} is a box, not a polygon")
        return _with_block(level, self.index, replace(block, points=tuple(self.points)))


@dataclass(frozen=True)
class SetAnchorAngle(Command):
    """Clamp anchor ``index`` at ``angle`` (rad), or free it (None: the stroke chooses)."""

    index: int
    angle: float | None

    @property
    def label(self) -> str:
        if self.angle is None:
            return "freed the anchor's clamp"
        return f"clamped the anchor at {math.degrees(self.angle):.0f} deg"

    def change(self, level: Level) -> Level:
        return _with_anchor(level, self.index, replace(_anchor_at(level, self.index), angle=self.angle))


@dataclass(frozen=True)
class SetAnchorMotion(Command):
    """Move anchor ``index`` by ``motion`` (an :class:`AnchorMotion`), or hold it still (None)."""

    index: int
    motion: AnchorMotion | None

    @property
    def label(self) -> str:
        return "stopped the anchor" if self.motion is None else "set the anchor's motion"

    def change(self, level: Level) -> Level:
        return _with_anchor(level, self.index, replace(_anchor_at(level, self.index), motion=self.motion))


@dataclass(frozen=True)
class PlaceCharacter(Command):
    start: Point

    label = "placed the character"

    def change(self, level: Level) -> Level:
        return replace(level, character=replace(level.character, start=self.start))


@dataclass(frozen=True)
class SetGoal(Command):
    """The goal zone spans the corners ``a`` and ``b`` (any order)."""

    a: Point
    b: Point

    label = "placed the goal"

    def change(self, level: Level) -> Level:
        low = (min(self.a[0], self.b[0]), min(self.a[1], self.b[1]))
        high = (max(self.a[0], self.b[0]), max(self.a[1], self.b[1]))
        return replace(level, goal=replace(level.goal, min=low, max=high))


#: level settings a :class:`SetSetting` may change, with their labels
SETTINGS = {
    "name": "name",
    "gravity": "gravity",
    "bounds": "bounds",
    "par_time": "par time",
    "arcs": "arcs allowed",
    "margin": "stiffness margin",
    "max_length": "longest rope",
    "rho_s": "rope density",
    "damping": "rope damping",
    "drag": "rope air drag",
    "mass": "climber's mass",
}


@dataclass(frozen=True)
class SetSetting(Command):
    """Change one level setting (see :data:`SETTINGS`).

    ``arcs`` takes ``(min, max, default)``; ``margin``, ``max_length``,
    ``rho_s``, ``damping`` and ``drag`` live in the level's rope settings, ``mass`` in
    its character; ``par_time`` and ``max_length`` accept None.
    """

    key: str
    value: object

    @property
    def label(self) -> str:
        return f"set the {SETTINGS.get(self.key, self.key)}"

    def change(self, level: Level) -> Level:
        key, value = self.key, self.value
        if key == "arcs":
            low, high, default = value
            return replace(level, min_arcs=low, max_arcs=high, default_arcs=default)
        if key in ("margin", "max_length", "rho_s", "damping", "drag"):
            return replace(level, rope=replace(level.rope, **{key: value}))
        if key == "mass":
            return replace(level, character=replace(level.character, mass=value))
        if key in ("name", "gravity", "bounds", "par_time"):
            return replace(level, **{key: value})
        raise ValueError(f"unknown setting {key!r}")


def _count(refs: Iterable[Ref]) -> str:
    refs = list(refs)
    if len(refs) == 1:
        kind = refs[0].kind
        return "the " + kind if kind in (CHARACTER, GOAL) else f"{'an' if kind == ANCHOR else 'a'} {kind}"
    return f"{len(refs)} things"


# -------------------------------------------------------------- history
class History:
    """The level being edited, and the levels before (undo) and after (redo) it.

    Parameters
    ----------
    level : Level
        The starting level (also the "saved" state until :meth:`mark_saved`).
    limit : int
        Most undo steps kept.
    """

    def __init__(self, level: Level, limit: int = 1000) -> None:
        self.level = level
        self.limit = int(limit)
        self._undo: list[tuple[Command, Level]] = []
        self._redo: list[tuple[Command, Level]] = []
        self._hashed: tuple[Level, str] = (level, level.content_hash)
        self._saved_hash = self._hashed[1]
        self.revision = 0

    def apply(self, command: Command) -> Level:
        """Apply ``command``; an invalid edit raises (LevelError, ValueError, IndexError) and keeps the level."""
        after = command.apply(self.level)
        if after == self.level and after.to_dict() == self.level.to_dict():
            return self.level
        self._undo.append((command, self.level))
        del self._undo[: -self.limit]
        self._redo.clear()
        self.level = after
        self.revision += 1
        return after

    @property
    def undo_depth(self) -> int:
        return len(self._undo)

    @property
    def redo_depth(self) -> int:
        return len(self._redo)

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def undo(self) -> Command | None:
        """Go back one edit; returns the command undone (None when there is nothing to undo)."""
        if not self._undo:
            return None
        command, before = self._undo.pop()
        self._redo.append((command, self.level))
        self.level = before
        self.revision += 1
        return command

    def redo(self) -> Command | None:
        """Apply again the last undone edit; returns it (None when there is nothing to redo)."""
        if not self._redo:
            return None
        command, after = self._redo.pop()
        self._undo.append((command, self.level))
        self.level = after
        self.revision += 1
        return command

    @property
    def content_hash(self) -> str:
        """:attr:`Level.content_hash` of the current level (computed once per level)."""
        if self._hashed[0] is not self.level:
            self._hashed = (self.level, self.level.content_hash)
        return self._hashed[1]

    def mark_saved(self) -> None:
        """The current level is what the file now holds."""
        self._saved_hash = self.content_hash

    @property
    def dirty(self) -> bool:
        """Whether the level differs from the last saved one."""
        return self.content_hash != self._saved_hash
