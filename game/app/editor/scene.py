"""The editor scene: canvas with zoom, pan and grid, tool bar, property panel, status line.

Events arrive in screen coordinates; the canvas converts them to world
pixels with the app's :class:`~game.app.camera.Camera` framing a view
rectangle (centre and zoom) of the level. Gestures go to
:class:`~.tools.Tools`, edits to the :class:`~.model.History`; every edit is
autosaved (:mod:`.autosave`) at the next tick. Saving checks the level first
(:mod:`.validation`): with problems listed, a second Ctrl+S saves anyway. A
failed save (full disk, read-only file) is a red status line and the level
stays in memory, unsaved and still autosaved when possible.

Keys: see :data:`KEY_HELP` (also shown in the tool bar).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pygame

from game.sim.level import Character, Goal, Level, LevelError, SHIPPED_ROPE, default_levels_dir, save_level
from game.sim.replay import ReplayError, load_replay, save_replay

from ..camera import Camera
from ..render import ui
from ..scenes.base import Scene
from . import autosave, geometry as geo, validation
from .layout import BOTTOM, CHECKS_ROOM, HANDLE, LEFT, MIN_ROW, RIGHT, ROW, TOOL_HINTS, TOOL_LABELS, TOP
from .fields import Field, level_fields, selection_fields
from .model import (
    ANCHOR, BLOCK, CHARACTER_REF, Delete, Duplicate, History, Move, Ref, Rotate, Scale, SetAnchorAngle,
)
from .testplay import TestPlayScene
from .tools import ANGLE_STEP, TOOLS, Tools
from .view import CanvasCache, draw_editor

ZOOM_STEP = 1.2
ZOOM_RANGE = (0.2, 8.0)

TOOL_KEYS = {
    pygame.K_v: "select", pygame.K_1: "select",
    pygame.K_b: "box", pygame.K_2: "box",
    pygame.K_p: "polygon", pygame.K_3: "polygon",
    pygame.K_a: "anchor", pygame.K_4: "anchor",
    pygame.K_c: "character", pygame.K_5: "character",
    pygame.K_o: "goal", pygame.K_6: "goal",
}

#: a new level's rope and climber: the shipped levels' settings (level 1's), which play well (a test
#: compares)
NEW_ROPE = SHIPPED_ROPE
NEW_ARCS = (1, 24, 8)
NEW_MASS = 0.1


def new_level() -> Level:
    """The level a new file starts from: empty, the character left and the goal right, level 1's settings."""
    return Level(
        name="New level",
        min_arcs=NEW_ARCS[0], max_arcs=NEW_ARCS[1], default_arcs=NEW_ARCS[2],
        rope=NEW_ROPE,
        character=Character(start=(200.0, 300.0), mass=NEW_MASS),
        goal=Goal(min=(1040.0, 200.0), max=(1180.0, 340.0)),
    )


def default_replay_path(level_path: Path | None) -> Path:
    """Where a test-play solution goes: ``tests/replays/<name>.replay.json`` for a level of
    ``levels/``, else ``<name>.replay.json`` beside the level."""
    if level_path is None:
        return Path.cwd() / "untitled.replay.json"
    level_path = Path(level_path)
    levels = default_levels_dir()
    if level_path.resolve().parent == levels.resolve():
        return levels.parent / "tests" / "replays" / (level_path.stem + ".replay.json")
    return level_path.with_name(level_path.stem + ".replay.json")


def resolve_save_path(text: str) -> Path:
    """A typed save-as path: a bare name goes into ``levels/`` and gets ``.json``."""
    text = text.strip()
    if not text:
        raise ValueError("type a file name")
    path = Path(os.path.expanduser(text))
    if path.suffix != ".json":
        path = path.with_name(path.name + ".json")
    if len(path.parts) == 1:
        path = default_levels_dir() / path
    return path


class EditorScene(Scene):
    """Build, test-play and save a level.

    Parameters
    ----------
    app : App
    path : Path or None
        The level's file (None: not saved yet; Ctrl+S asks for a name). A path
        that does not exist yet starts a new level saved there.
    level : Level or None
        The level to edit (None: :func:`new_level`; :func:`.main.load_for_editing` reads files).
    replay_path : Path or None
        Where test-play solutions go (default :func:`default_replay_path`).
    """

    opaque = True

    def __init__(self, app, path: Path | None = None, level: Level | None = None,
                 replay_path: Path | None = None) -> None:
        super().__init__(app)
        self.path = Path(path) if path is not None else None
        if level is None:
            level = new_level()
        self.history = History(level)
        self.replay_path = replay_path
        self.tools = Tools()
        self.selection: tuple[Ref, ...] = ()
        self.size = app.size
        self.centre = self._bounds_centre(level)
        self.zoom = 1.0
        self.mouse = (0, 0)
        self.pan: tuple | None = None
        self.space_held = False
        self.shift_held = False
        self.editing: tuple[Field, str] | None = None
        self.prompt: str | None = None
        self.restore: Level | None = autosave.pending(self.path)
        self.status = ("", ui.INK)
        self.confirm_hash: str | None = None
        self.confirm_leave: int | None = None
        #: the existing file a first Enter in the save-as prompt was told about (a second replaces it)
        self.confirm_overwrite: Path | None = None
        self.autosaved = self.history.revision
        self.replay_saved: Path | None = None
        self.replay = self._existing_replay()
        self.canvas_cache = CanvasCache()
        self._problems_key = None
        self._problems: list[validation.Problem] = []
        self.say("new level: place blocks, an anchor, the climber and the goal" if not self.path or
                 not self.path.exists() else f"editing {self.path.name}")
        if self.restore is not None:
            self.say("an autosave newer than the level was found: R restores it, N discards it")

    # ----------------------------------------------------------- scene API
    def process_event(self, event) -> None:
        kind = event.type
        if kind == pygame.KEYDOWN:
            if event.key in (pygame.K_LSHIFT, pygame.K_RSHIFT):
                self.shift_held = True
            self.key_down(event.key, event.mod, getattr(event, "unicode", ""))
        elif kind == pygame.KEYUP:
            if event.key == pygame.K_SPACE:
                self.space_held = False
            elif event.key in (pygame.K_LSHIFT, pygame.K_RSHIFT):
                self.shift_held = False
        elif kind == pygame.MOUSEBUTTONDOWN:
            self.mouse_down(event.pos, event.button)
        elif kind == pygame.MOUSEBUTTONUP:
            self.mouse_up(event.pos, event.button)
        elif kind == pygame.MOUSEMOTION:
            self.mouse_move(event.pos)
        elif kind == pygame.MOUSEWHEEL:
            self.zoom_at(self.mouse, ZOOM_STEP ** event.y)

    def update(self, dt: float) -> None:
        if self.history.revision != self.autosaved:
            self.autosaved = self.history.revision
            if not self.history.dirty:
                # back to what the file holds (undo to the save): an old side file would be offered wrongly
                autosave.discard(self.path)
                return
            try:
                autosave.write(self.level, self.path)
            except OSError as error:
                self.say(f"autosave failed: {error}", ui.BAD)

    def pause(self) -> None:
        self.space_held = self.shift_held = False
        self.pan = None

    def resize(self, size) -> None:
        self.size = (int(size[0]), int(size[1]))

    # -------------------------------------------------------------- state
    @property
    def level(self) -> Level:
        return self.history.level

    @property
    def title(self) -> str:
        name = self.path.name if self.path is not None else "unsaved level"
        return name + (" *" if self.history.dirty else "")

    def say(self, message: str, colour=ui.INK) -> None:
        self.status = (message, colour)

    def problems(self) -> list[validation.Problem]:
        key = self.history.revision
        if key != self._problems_key:
            self._problems = validation.problems(self.level)
            self._problems_key = key
        return self._problems

    def commit(self, command, select=None) -> bool:
        """Apply an edit; a refused one is a status message and changes nothing. True when applied."""
        if command is None:
            return False
        try:
            self.history.apply(command)
        except (LevelError, ValueError, IndexError) as error:
            self.say(f"not done: {error}", ui.BAD)
            return False
        if callable(select):
            select = select(self.level)
        if select is not None:
            self.selection = tuple(select)
        self._prune_selection()
        self.say(command.label)
        return True

    def _prune_selection(self) -> None:
        level = self.level
        count = {BLOCK: len(level.blocks), ANCHOR: len(level.anchors)}
        self.selection = tuple(r for r in self.selection if r.kind not in count or r.index < count[r.kind])

    def undo(self) -> None:
        command = self.history.undo()
        self._prune_selection()
        self.say(f"undid: {command.label}" if command else "nothing to undo")

    def redo(self) -> None:
        command = self.history.redo()
        self._prune_selection()
        self.say(f"redid: {command.label}" if command else "nothing to redo")

    # --------------------------------------------------------------- view
    @staticmethod
    def _bounds_centre(level: Level) -> tuple[float, float]:
        x0, y0, x1, y1 = level.bounds
        return ((x0 + x1) / 2.0, (y0 + y1) / 2.0)

    def canvas_rect(self) -> pygame.Rect:
        width, height = self.size
        return pygame.Rect(LEFT, TOP, max(64, width - LEFT - RIGHT), max(64, height - TOP - BOTTOM))

    def scale(self) -> float:
        rect = self.canvas_rect()
        x0, y0, x1, y1 = self.level.bounds
        fit = min((rect.width - 48) / (x1 - x0), (rect.height - 48) / (y1 - y0))
        return max(1e-3, fit) * self.zoom

    def camera(self) -> Camera:
        """The canvas camera (screen coordinates relative to the canvas' top-left)."""
        rect = self.canvas_rect()
        scale = self.scale()
        half = (rect.width / 2.0 / scale, rect.height / 2.0 / scale)
        cx, cy = self.centre
        return Camera((cx - half[0], cy - half[1], cx + half[0], cy + half[1]), rect.size, margin=0.0)

    def to_world(self, pos) -> tuple[float, float]:
        rect = self.canvas_rect()
        x, y = self.camera().to_world(np.array([pos[0] - rect.left, pos[1] - rect.top], dtype=float))
        return (float(x), float(y))

    def to_canvas(self, point) -> tuple[int, int]:
        return self.camera().point(point)

    def zoom_at(self, pos, factor: float) -> None:
        """Zoom by ``factor`` keeping the world point under ``pos`` (screen) in place."""
        if not self.canvas_rect().collidepoint(pos):
            pos = self.canvas_rect().center
        before = self.to_world(pos)
        self.zoom = min(ZOOM_RANGE[1], max(ZOOM_RANGE[0], self.zoom * factor))
        after = self.to_world(pos)
        self.centre = (self.centre[0] + before[0] - after[0], self.centre[1] + before[1] - after[1])

    def fit_view(self) -> None:
        self.zoom = 1.0
        self.centre = self._bounds_centre(self.level)

    def handle_radius(self) -> float:
        return (HANDLE + 4) / self.scale()

    # ------------------------------------------------------------- mouse
    def mouse_down(self, pos, button: int) -> None:
        self.mouse = pos
        if self.restore is not None:
            return
        if button == 2 or (button == 1 and self.space_held and self.canvas_rect().collidepoint(pos)):
            self.pan = (pos, self.centre)
            return
        if button == 1 and pos[0] < LEFT and pos[1] > TOP:
            self.click_toolbar(pos)
            return
        if button == 1 and pos[0] >= self.size[0] - RIGHT and pos[1] > TOP:
            self.click_panel(pos)
            return
        if not self.canvas_rect().collidepoint(pos):
            return
        self.finish_field()
        if button == 3:
            if self.tools.tool == "polygon" and self.tools.polygon:
                self.close_polygon()
            return
        if button != 1:
            return
        self.press(self.to_world(pos), self.shift_held)

    def press(self, point, add: bool = False) -> None:
        """A left press on the canvas at world ``point`` (``add``: Shift held)."""
        try:
            outcome = self.tools.press(self.level, self.selection, point, add=add,
                                       handle_radius=self.handle_radius())
        except ValueError as error:
            self.say(f"not done: {error}", ui.BAD)
            return
        self._take(outcome)

    def _take(self, outcome) -> None:
        if outcome.command is not None:
            self.commit(outcome.command, outcome.select)
        elif outcome.select is not None:
            self.selection = tuple(outcome.select)

    def mouse_move(self, pos) -> None:
        self.mouse = pos
        if self.pan is not None:
            start, centre = self.pan
            scale = self.scale()
            self.centre = (centre[0] - (pos[0] - start[0]) / scale, centre[1] + (pos[1] - start[1]) / scale)
            return
        self.tools.motion(self.to_world(pos))

    def mouse_up(self, pos, button: int) -> None:
        self.mouse = pos
        if self.pan is not None and button in (1, 2):
            self.pan = None
            return
        if button == 1 and self.tools.drag is not None:
            self._take(self.tools.release(self.level, self.to_world(pos)))

    def close_polygon(self) -> None:
        try:
            self._take(self.tools.close_polygon())
        except ValueError as error:
            self.say(f"not done: {error}", ui.BAD)

    # ----------------------------------------------------------- keyboard
    def key_down(self, key: int, mod: int = 0, text: str = "") -> None:
        if self.restore is not None:
            self.answer_restore(key)
            return
        if self.prompt is not None:
            self.prompt_key(key, text)
            return
        if self.editing is not None:
            self.field_key(key, text)
            return
        ctrl = bool(mod & (pygame.KMOD_CTRL | pygame.KMOD_META))
        shift = bool(mod & pygame.KMOD_SHIFT)
        if ctrl:
            if key == pygame.K_z and not shift:
                self.undo()
            elif key == pygame.K_y or (key == pygame.K_z and shift):
                self.redo()
            elif key == pygame.K_s:
                self.save_as_prompt() if shift or self.path is None else self.save()
            elif key == pygame.K_d and self.selection:
                offset = self.tools.grid if self.tools.snapping else 10.0
                command = Duplicate(self.selection, (offset, -offset))
                self.commit(command, command.new_refs)
            elif key == pygame.K_a:
                level = self.level
                self.selection = geo.refs_in_rect(level, (-math.inf, -math.inf), (math.inf, math.inf))
            return
        if key in TOOL_KEYS:
            self.choose(TOOL_KEYS[key])
        elif key == pygame.K_ESCAPE:
            self.escape()
        elif key in (pygame.K_DELETE, pygame.K_BACKSPACE):
            if self.tools.tool == "polygon" and self.tools.polygon:
                self.tools.polygon.pop()
            elif self.selection:
                self.commit(Delete(self.selection), ())
        elif key in (pygame.K_RETURN, pygame.K_KP_ENTER):
            if self.tools.tool == "polygon" and self.tools.polygon:
                self.close_polygon()
        elif key == pygame.K_g:
            self.tools.snapping = not self.tools.snapping
            self.say(f"grid snapping {'on' if self.tools.snapping else 'off'} ({self.tools.grid:g} px)")
        elif key == pygame.K_t:
            self.test_play()
        elif key in (pygame.K_q, pygame.K_e) and self.selection:
            angle = ANGLE_STEP if key == pygame.K_q else -ANGLE_STEP
            self.commit(Rotate(self.selection, angle, geo.centre_of(self.level, self.selection)))
        elif key in (pygame.K_LEFTBRACKET, pygame.K_RIGHTBRACKET) and self.selection:
            factor = 1.0 / 1.1 if key == pygame.K_LEFTBRACKET else 1.1
            self.commit(Scale(self.selection, factor, geo.centre_of(self.level, self.selection)))
        elif key == pygame.K_f:
            self.toggle_clamp()
        elif key in (pygame.K_LEFT, pygame.K_RIGHT, pygame.K_UP, pygame.K_DOWN) and self.selection:
            step = 1.0 if shift or not self.tools.snapping else self.tools.grid
            dx = {pygame.K_LEFT: -step, pygame.K_RIGHT: step}.get(key, 0.0)
            dy = {pygame.K_DOWN: -step, pygame.K_UP: step}.get(key, 0.0)
            self.commit(Move(self.selection, (dx, dy)))
        elif key in (pygame.K_PLUS, pygame.K_EQUALS, pygame.K_KP_PLUS):
            self.zoom_at(self.canvas_rect().center, ZOOM_STEP)
        elif key in (pygame.K_MINUS, pygame.K_KP_MINUS):
            self.zoom_at(self.canvas_rect().center, 1.0 / ZOOM_STEP)
        elif key == pygame.K_HOME:
            self.fit_view()
        elif key == pygame.K_SPACE:
            self.space_held = True

    def choose(self, tool: str) -> None:
        self.tools.choose(tool)
        self.say(f"{TOOL_LABELS[tool][0]} tool: {TOOL_HINTS[tool]}")

    def toggle_clamp(self) -> None:
        anchors = [r for r in self.selection if r.kind == ANCHOR]
        if len(anchors) != 1:
            self.say("select one anchor to clamp or free it")
            return
        index = anchors[0].index
        angle = self.level.anchors[index].angle
        self.commit(SetAnchorAngle(index, -math.pi / 2.0 if angle is None else None))

    def escape(self) -> None:
        if self.tools.cancel():
            self.say("cancelled")
        elif self.selection:
            self.selection = ()
        else:
            self.leave()

    def leave(self) -> None:
        """Close the editor; with unsaved edits only on a second Esc in a row (the autosave keeps them)."""
        if self.history.dirty and self.confirm_leave != self.history.revision:
            self.confirm_leave = self.history.revision
            self.say("unsaved changes: Ctrl+S saves, Esc again leaves (the autosave keeps them)", ui.BAD)
            return
        if len(self.app.scenes) > 1:
            self.app.scenes.pop()
        else:
            self.app.quit()

    def answer_restore(self, key: int) -> None:
        if key in (pygame.K_r, pygame.K_y):
            restored = self.restore
            self.restore = None
            self.history = History(self.level)
            self.history.apply(_Replace(restored))
            self.say("autosave restored (Ctrl+Z goes back to the file)")
        elif key in (pygame.K_n, pygame.K_d, pygame.K_ESCAPE):
            self.restore = None
            autosave.discard(self.path)
            self.say("autosave discarded")

    # -------------------------------------------------------------- fields
    def panel_fields(self) -> list[tuple[str, list[Field]]]:
        groups = [("Level", level_fields(self.level))]
        chosen = selection_fields(self.level, self.selection)
        if chosen:
            groups.append((self.selection_name(), chosen))
        return groups

    def selection_name(self) -> str:
        if not self.selection:
            return "Nothing selected"
        if len(self.selection) > 1:
            return f"{len(self.selection)} selected"
        ref = self.selection[0]
        if ref.kind == BLOCK:
            return f"{self.level.blocks[ref.index].shape.capitalize()} {ref.index + 1}"
        if ref.kind == ANCHOR:
            return f"Anchor {ref.index + 1}"
        return "Climber" if ref == CHARACTER_REF else "Goal"

    def field_rows(self) -> list[tuple[pygame.Rect, Field | None, str]]:
        """Panel rows: (rect, field or None for a heading, heading text)."""
        rows = []
        left = self.size[0] - RIGHT + 10
        y = TOP + 8
        groups = self.panel_fields()
        # rows close up in a short window so that every field, and the checks under them, stay on screen
        count = len(groups) + sum(len(fields) for _, fields in groups)
        room = self.size[1] - TOP - BOTTOM - 10 * len(groups) - CHECKS_ROOM
        row = max(MIN_ROW, min(ROW, room // max(1, count)))
        for heading, fields in groups:
            rows.append((pygame.Rect(left, y, RIGHT - 20, row), None, heading))
            y += row + 2
            for field in fields:
                rows.append((pygame.Rect(left, y, RIGHT - 20, row - 2), field, ""))
                y += row
            y += 8
        return rows

    def click_panel(self, pos) -> None:
        self.finish_field()
        for rect, field, _ in self.field_rows():
            if field is not None and rect.collidepoint(pos):
                self.edit_field(field.key)
                return

    def edit_field(self, key: str) -> None:
        """Start typing into the panel field ``key`` (its current value selected for replacement)."""
        for _, fields in self.panel_fields():
            for field in fields:
                if field.key == key:
                    self.editing = (field, "")
                    self.say(f"type the {field.label.lower()} ({field.text} now), Enter to set, Esc to cancel")
                    return
        raise KeyError(key)

    def field_key(self, key: int, text: str) -> None:
        field, typed = self.editing
        if key == pygame.K_ESCAPE:
            self.editing = None
            self.say("unchanged")
        elif key in (pygame.K_RETURN, pygame.K_KP_ENTER, pygame.K_TAB):
            self.finish_field()
        elif key == pygame.K_BACKSPACE:
            self.editing = (field, typed[:-1])
        elif text and text.isprintable():
            self.editing = (field, typed + text)

    def finish_field(self) -> None:
        if self.editing is None:
            return
        field, typed = self.editing
        self.editing = None
        if not typed:
            return
        try:
            command = field.parse(typed)
        except ValueError as error:
            self.say(str(error), ui.BAD)
            return
        self.commit(command)

    def click_toolbar(self, pos) -> None:
        for tool, rect in zip(TOOLS, self.tool_rects()):
            if rect.collidepoint(pos):
                self.choose(tool)
                return
        grid, play = self.toggle_rects()
        if grid.collidepoint(pos):
            self.key_down(pygame.K_g)
        elif play.collidepoint(pos):
            self.test_play()

    def tool_rects(self) -> list[pygame.Rect]:
        return [pygame.Rect(10, TOP + 10 + i * 40, LEFT - 20, 34) for i in range(len(TOOLS))]

    def toggle_rects(self) -> tuple[pygame.Rect, pygame.Rect]:
        y = TOP + 20 + len(TOOLS) * 40
        return pygame.Rect(10, y, LEFT - 20, 30), pygame.Rect(10, y + 36, LEFT - 20, 30)

    # ---------------------------------------------------------------- save
    def save(self, path: Path | None = None) -> bool:
        """Save to ``path`` (default: the level's file). Problems found ask for a second save first."""
        path = Path(path) if path is not None else self.path
        if path is None:
            self.save_as_prompt()
            return False
        found = self.problems()
        if found and self.confirm_hash != self.history.content_hash:
            self.confirm_hash = self.history.content_hash
            more = f" (+{len(found) - 1} more)" if len(found) > 1 else ""
            self.say(f"check: {found[0].message}{more}; Ctrl+S again saves anyway", ui.BAD)
            return False
        try:
            save_level(self.level, path)
        except (OSError, LevelError) as error:
            self.say(f"{error}; the level is kept here, unsaved", ui.BAD)
            return False
        if self.path is not None and Path(path) != self.path:
            autosave.discard(self.path)
        self.path = Path(path)
        self.history.mark_saved()
        autosave.discard(self.path)
        self.confirm_hash = None
        self.say(f"saved {self.path}", ui.GOOD)
        return True

    def save_as_prompt(self) -> None:
        self.prompt = str(self.path) if self.path is not None else ""
        self.say("save as: type a path or a name for levels/, Enter saves, Esc cancels")

    def prompt_key(self, key: int, text: str) -> None:
        if key not in (pygame.K_RETURN, pygame.K_KP_ENTER):
            self.confirm_overwrite = None  # the name changes, or the save is cancelled: ask again
        if key == pygame.K_ESCAPE:
            self.prompt = None
            self.say("not saved")
        elif key in (pygame.K_RETURN, pygame.K_KP_ENTER):
            typed, self.prompt = self.prompt, None
            try:
                path = resolve_save_path(typed)
            except ValueError as error:
                self.say(str(error), ui.BAD)
                return
            if path.exists() and path != self.path and self.confirm_overwrite != path:
                # another file is there: the prompt stays open and a second Enter replaces it
                self.prompt, self.confirm_overwrite = typed, path
                self.say(f"{path.name} exists: Enter again replaces it, Esc cancels", ui.BAD)
                return
            self.confirm_overwrite = None
            self.save(path)
        elif key == pygame.K_BACKSPACE:
            self.prompt = self.prompt[:-1]
        elif text and text.isprintable():
            self.prompt += text

    # ----------------------------------------------------------- test-play
    def _existing_replay(self):
        """The solution replay already beside the level, if one loads (to show whether it still matches)."""
        if self.path is None:
            return None
        try:
            return load_replay(self.replay_path or default_replay_path(self.path))
        except ReplayError:
            return None

    def replay_state(self) -> str:
        """"none", "matches" (the replay was recorded on the level as it is now) or "stale"."""
        if self.replay is None:
            return "none"
        return "matches" if self.replay.level_hash == self.history.content_hash else "stale"

    def test_play(self) -> TestPlayScene | None:
        """Play the level as it is now (T); the editor comes back unchanged."""
        if not self.level.anchors:
            self.say("place an anchor first: there is nothing to draw a rope from", ui.BAD)
            return None
        self.tools.cancel()
        name = self.path.name if self.path is not None else "untitled.json"
        scene = TestPlayScene(self.app, self.level, name, self.played)
        self.app.push(scene)
        return scene

    def played(self, replay, note: str = "") -> None:
        """Back from test-play: keep and save the solution replay, if any."""
        if replay is None:
            self.say(note or "back from test-play", ui.BAD if note else ui.INK)
            return
        self.replay = replay
        path = self.replay_path or default_replay_path(self.path)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            save_replay(replay, path)
        except OSError as error:
            self.say(f"solved, but the replay was not saved: {error}", ui.BAD)
            return
        self.replay_saved = path
        tail = "" if not self.history.dirty else "; save the level (Ctrl+S) so its file matches"
        self.say(f"solved in {replay.ticks / 60:.2f} s: replay saved to {path}{tail}", ui.GOOD)

    # ------------------------------------------------------------- drawing
    def draw(self, surface, alpha: float) -> None:
        draw_editor(self, surface)


class _Replace:
    """A command replacing the whole level (restoring an autosave is one undoable step)."""

    label = "restored the autosave"

    def __init__(self, level: Level) -> None:
        self.level = level

    def apply(self, level: Level) -> Level:
        return self.level

