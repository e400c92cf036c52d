"""The editor's tools as a pointer state machine in world coordinates (no pygame).

The scene converts the mouse to world pixels and calls :meth:`Tools.press`,
:meth:`Tools.motion` and :meth:`Tools.release`; a finished gesture yields a
:class:`~game.sim.level.Level` :class:`~.model.Command` (or a new selection),
which the scene hands to the history. While a drag is under way
:meth:`Tools.preview` shows the level as it would be if the mouse were
released now; nothing is committed until then, so one drag is one undo step.

Tools: ``select`` (click, Shift+click to add or remove, drag on empty space for
a box selection, drag a thing to move the whole selection, drag handles to
resize, rotate, move a polygon vertex, set an anchor's clamp angle or a goal
corner), ``box`` (drag a rectangle; a click drops a default box), ``polygon``
(click vertices; Enter, a right click or a click on the first vertex closes it
as the convex hull), ``anchor`` (click), ``character`` (click: the start),
``goal`` (drag a rectangle; a click centres a default zone).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from game.sim.level import Anchor, Block, Level

from . import geometry as geo
from .model import (
    ANCHOR, BLOCK, GOAL, GOAL_REF, AddAnchor, AddBlock, Command, Move, PlaceCharacter, Ref, Rotate,
    SetAnchorAngle, SetBox, SetGoal, SetPolygon,
)

TOOLS = ("select", "box", "polygon", "anchor", "character", "goal")
#: a press and release closer than this (world px) is a click, not a drag
CLICK = 3.0
#: rotations and clamp angles snap to this step (rad) when the grid is on
ANGLE_STEP = math.radians(15.0)
#: how far (world px) the rotate handle sits above a selection, and the clamp handle from its anchor
ROTATE_OFFSET = 40.0
CLAMP_LENGTH = 48.0
DEFAULT_BOX = (160.0, 40.0)
DEFAULT_GOAL = (140.0, 140.0)


@dataclass(frozen=True)
class Handle:
    """A grip on the selection: ``kind`` in corner, vertex, rotate, clamp, goal; ``index`` which one."""

    kind: str
    index: int
    position: geo.Point


@dataclass
class Drag:
    mode: str
    start: geo.Point
    current: geo.Point
    refs: tuple[Ref, ...] = ()
    handle: Handle | None = None


@dataclass(frozen=True)
class Outcome:
    """What a gesture produced: a command to apply, and the selection after it.

    ``select`` is applied after the command; a callable ``select`` receives the
    level after the command (to name a thing just added).
    """

    command: Command | None = None
    select: object = None


@dataclass
class Tools:
    """Pointer state: the active tool, the gesture under way, polygon vertices placed so far."""

    tool: str = "select"
    grid: float = 20.0
    snapping: bool = True
    drag: Drag | None = None
    polygon: list[geo.Point] = field(default_factory=list)

    # ------------------------------------------------------------ helpers
    def snapped(self, point) -> geo.Point:
        return geo.snap_point(point, self.grid if self.snapping else 0.0)

    def snap_angle(self, angle: float) -> float:
        return geo.snap(angle, ANGLE_STEP) if self.snapping else angle

    def choose(self, tool: str) -> None:
        if tool not in TOOLS:
            raise ValueError(f"unknown tool {tool!r}")
        self.tool = tool
        self.drag = None
        self.polygon = []

    def handles(self, level: Level, selection: tuple[Ref, ...]) -> list[Handle]:
        """The grips shown on the current selection."""
        handles: list[Handle] = []
        if len(selection) == 1:
            ref = selection[0]
            if ref.kind == BLOCK:
                block = level.blocks[ref.index]
                kind = "vertex" if block.shape == "polygon" else "corner"
                handles += [Handle(kind, i, p) for i, p in enumerate(block.vertices)]
            elif ref.kind == ANCHOR:
                anchor = level.anchors[ref.index]
                angle = 0.0 if anchor.angle is None else anchor.angle
                p = anchor.position
                handles.append(Handle("clamp", 0, (p[0] + CLAMP_LENGTH * math.cos(angle),
                                                   p[1] + CLAMP_LENGTH * math.sin(angle))))
                return handles
            elif ref.kind == GOAL:
                handles += [Handle("goal", i, p) for i, p in enumerate(geo.box_vertices(level.goal.min,
                                                                                           level.goal.max))]
                return handles
            else:
                return handles
        if any(r.kind in (BLOCK, ANCHOR) for r in selection):
            (x0, _), (x1, y1) = geo.bounds_of(level, selection)
            handles.append(Handle("rotate", 0, ((x0 + x1) / 2.0, y1 + ROTATE_OFFSET)))
        return handles

    def handle_at(self, level, selection, point, radius: float) -> Handle | None:
        best = None
        for handle in self.handles(level, selection):
            distance = math.dist(handle.position, point)
            if distance <= radius and (best is None or distance < math.dist(best.position, point)):
                best = handle
        return best

    # ------------------------------------------------------------ gestures
    def press(self, level: Level, selection: tuple[Ref, ...], point, *, add: bool = False,
              handle_radius: float = 10.0) -> Outcome:
        """Left button down at world ``point``; ``add`` is Shift (extend the selection)."""
        point = (float(point[0]), float(point[1]))
        if self.tool == "select":
            handle = self.handle_at(level, selection, point, handle_radius)
            if handle is not None:
                self.drag = Drag(handle.kind, point, point, selection, handle)
                return Outcome()
            hit = geo.pick(level, point, max(handle_radius, geo.ANCHOR_PICK_RADIUS))
            if hit is None:
                self.drag = Drag("box-select", point, point, selection if add else ())
                return Outcome(select=selection if add else ())
            if add:
                chosen = tuple(r for r in selection if r != hit) if hit in selection else selection + (hit,)
            else:
                chosen = selection if hit in selection else (hit,)
            if hit in chosen:
                self.drag = Drag("move", point, point, chosen)
            return Outcome(select=chosen)
        if self.tool == "polygon":
            snapped = self.snapped(point)
            if len(self.polygon) >= 3 and math.dist(snapped, self.polygon[0]) <= handle_radius:
                return self.close_polygon()
            if not self.polygon or math.dist(snapped, self.polygon[-1]) > 0.0:
                self.polygon.append(snapped)
            return Outcome()
        self.drag = Drag(self.tool, self.snapped(point), self.snapped(point))
        return Outcome()

    def motion(self, point) -> None:
        """The mouse moved to world ``point`` (with or without the button down)."""
        if self.drag is not None:
            self.drag.current = (float(point[0]), float(point[1]))

    def release(self, level: Level, point) -> Outcome:
        """Left button up at world ``point``: finish the gesture."""
        if self.drag is None:
            return Outcome()
        self.motion(point)
        drag, self.drag = self.drag, None
        if drag.mode == "box-select":
            if math.dist(drag.start, drag.current) <= CLICK:
                return Outcome(select=drag.refs)
            found = geo.refs_in_rect(level, drag.start, drag.current)
            return Outcome(select=drag.refs + tuple(r for r in found if r not in drag.refs))
        return Outcome(self._command(level, drag), self._selection_after(drag))

    def cancel(self) -> bool:
        """Drop the gesture under way (Esc); True when there was one."""
        had = self.drag is not None or bool(self.polygon)
        self.drag = None
        self.polygon = []
        return had

    def close_polygon(self) -> Outcome:
        """Finish the polygon being placed (its convex hull)."""
        hull = geo.convex_hull(self.polygon)
        self.polygon = []
        if len(hull) < 3 or abs(geo.polygon_area(hull)) < 1.0:
            raise ValueError("a polygon needs 3 corners that are not in a line")
        return Outcome(AddBlock(Block("polygon", points=hull)), _last(BLOCK))

    def preview(self, level: Level) -> Level:
        """The level as it would be if the gesture ended now (the level itself when it would be invalid)."""
        if self.drag is None or self.drag.mode == "box-select":
            return level
        command = self._command(level, self.drag)
        if command is None:
            return level
        try:
            return command.apply(level)
        except (ValueError, IndexError):
            return level

    def _selection_after(self, drag: Drag):
        if drag.mode == "box":
            return _last(BLOCK)
        if drag.mode == "anchor":
            return _last(ANCHOR)
        if drag.mode == "character":
            return (Ref("character"),)
        if drag.mode == "goal":
            return (GOAL_REF,)
        return drag.refs or None

    def _command(self, level: Level, drag: Drag) -> Command | None:
        start, now = drag.start, drag.current
        clicked = math.dist(start, now) <= CLICK
        mode = drag.mode
        if mode == "move":
            delta = (now[0] - start[0], now[1] - start[1])
            if self.snapping:
                # the first selected thing lands on the grid; the rest keep their offsets
                origin = geo.thing_vertices(level, drag.refs[0])[0]
                target = self.snapped((origin[0] + delta[0], origin[1] + delta[1]))
                delta = (target[0] - origin[0], target[1] - origin[1])
            return Move(drag.refs, delta) if delta != (0.0, 0.0) else None
        if mode == "box":
            now = self.snapped(now)
            if clicked:
                return AddBlock(Block("box", center=start, size=DEFAULT_BOX))
            size = (abs(now[0] - start[0]), abs(now[1] - start[1]))
            if min(size) < 1.0:
                return None
            return AddBlock(Block("box", center=((start[0] + now[0]) / 2.0, (start[1] + now[1]) / 2.0), size=size))
        if mode == "anchor":
            return AddAnchor(Anchor(self.snapped(now)))
        if mode == "character":
            return PlaceCharacter(self.snapped(now))
        if mode == "goal":
            if drag.handle is not None:
                return self._goal_corner(level, drag)
            now = self.snapped(now)
            if clicked:
                half = (DEFAULT_GOAL[0] / 2.0, DEFAULT_GOAL[1] / 2.0)
                return SetGoal((start[0] - half[0], start[1] - half[1]), (start[0] + half[0], start[1] + half[1]))
            if abs(now[0] - start[0]) < 1.0 or abs(now[1] - start[1]) < 1.0:
                return None
            return SetGoal(start, now)
        ref = drag.refs[0] if drag.refs else None
        if mode == "corner":
            block = level.blocks[ref.index]
            centre, size = geo.resize_box(block.center, block.size, block.angle, drag.handle.index, self.snapped(now))
            return SetBox(ref.index, centre, size, block.angle)
        if mode == "vertex":
            points = list(level.blocks[ref.index].points)
            points[drag.handle.index] = self.snapped(now)
            return SetPolygon(ref.index, tuple(points))
        if mode == "rotate":
            pivot = geo.centre_of(level, drag.refs)
            before = math.atan2(start[1] - pivot[1], start[0] - pivot[0])
            after = math.atan2(now[1] - pivot[1], now[0] - pivot[0])
            angle = self.snap_angle(math.remainder(after - before, 2.0 * math.pi))
            return Rotate(drag.refs, angle, pivot) if angle else None
        if mode == "clamp":
            p = level.anchors[ref.index].position
            if math.dist(p, now) < 8.0:
                return SetAnchorAngle(ref.index, None) if level.anchors[ref.index].angle is not None else None
            return SetAnchorAngle(ref.index, self.snap_angle(math.atan2(now[1] - p[1], now[0] - p[0])))
        raise ValueError(f"unknown gesture {mode!r}")

    def _goal_corner(self, level: Level, drag: Drag) -> Command:
        corners = geo.box_vertices(level.goal.min, level.goal.max)
        opposite = corners[(drag.handle.index + 2) % 4]
        return SetGoal(opposite, self.snapped(drag.current))


def _last(kind: str):
    def select(level: Level) -> tuple[Ref, ...]:
        count = len(level.blocks) if kind == BLOCK else len(level.anchors)
        return (Ref(kind, count - 1),)

    return select
