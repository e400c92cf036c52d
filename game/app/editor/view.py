"""Drawing of the editor scene: canvas (the game's own level picture plus grid, handles,
problem marks), tool bar, property panel, title bar and status line. Reads the scene, changes nothing."""

from __future__ import annotations

import math

import numpy as np
import pygame

from game.sim.rope_maker import GRAB_RADIUS

from ..render import ui
from ..render.level_view import LevelLayer, draw_anchor, draw_character
from ..render.strip import draw_dashed
from ..render.world_view import draw_clamp_arrow
from . import geometry as geo
from .fields import fmt
from .layout import BOTTOM, HANDLE, KEY_HELP, RIGHT, ROW, TOOL_LABELS, TOP
from .model import ANCHOR, BLOCK
from .tools import TOOLS
from .validation import hand_start, reachable_anchors

SELECT = (40, 140, 255)
BAR = (46, 40, 58)
BAR_TEXT = (236, 230, 244)
GRID_MINOR = (255, 255, 255, 38)
GRID_MAJOR = (255, 255, 255, 96)
OUTSIDE = (20, 16, 30, 110)
REPLAY_LINES = {
    "none": ("no solution replay yet (T to test-play)", ui.MUTED),
    "matches": ("solution replay matches the level", ui.GOOD),
    "stale": ("solution replay is stale: test-play again", ui.BAD),
}


def draw_editor(scene, surface: pygame.Surface) -> None:
    """One frame of the editor."""
    surface.fill(BAR)
    rect = scene.canvas_rect()
    canvas = surface.subsurface(rect)
    level = scene.tools.preview(scene.level)
    camera = scene.camera()
    canvas.blit(scene.canvas_cache.surface(scene, level, camera), (0, 0))
    _things(canvas, scene, camera, level)
    _marks(canvas, scene, camera, level)
    pygame.draw.rect(surface, (20, 16, 28), rect, 2)
    _toolbar(surface, scene)
    _panel(surface, scene)
    _title_bar(surface, scene)
    _status(surface, scene)
    if scene.restore is not None:
        _restore_dialog(surface, scene)


# ----------------------------------------------------------------- canvas
class CanvasCache:
    """The static part of the canvas as one opaque surface: the game's level picture (rebuilt when the
    level or the view changes) with the bounds and grid overlay on top (rebuilt only when the view or
    the grid changes), so a steady frame is one blit and an edit redraws only the level."""

    def __init__(self) -> None:
        self._key = None
        self._level = None
        self._surface: pygame.Surface | None = None
        self._overlay_key = None
        self._overlay: pygame.Surface | None = None

    def overlay(self, scene, level, camera) -> pygame.Surface:
        key = (camera.world_rect, camera.screen_size, scene.tools.snapping, scene.tools.grid, level.bounds)
        if key != self._overlay_key:
            overlay = pygame.Surface(camera.screen_size, pygame.SRCALPHA)
            _bounds(overlay, camera, level)
            if scene.tools.snapping:
                _grid(overlay, camera, scene.tools.grid)
            self._overlay, self._overlay_key = overlay, key
        return self._overlay

    def surface(self, scene, level, camera) -> pygame.Surface:
        key = (camera.world_rect, camera.screen_size, scene.tools.snapping, scene.tools.grid)
        if self._surface is None or key != self._key or level is not self._level:
            surface = pygame.Surface(camera.screen_size)
            LevelLayer(scene.app.assets, scene.app.backdrop, level).draw(surface, camera)
            surface.blit(self.overlay(scene, level, camera), (0, 0))
            self._surface, self._key, self._level = surface, key, level
        return self._surface


def _grid(canvas, camera, step: float) -> None:
    """Grid lines every ``step`` world px (doubled until they are 8 screen px apart), every 5th brighter."""
    scale = camera.scale
    while step * scale < 8.0:
        step *= 2.0
    x0, y0, x1, y1 = camera.world_rect
    width, height = canvas.get_size()
    for i in range(math.floor(x0 / step), math.ceil(x1 / step) + 1):
        sx = camera.point((i * step, 0.0))[0]
        pygame.draw.line(canvas, GRID_MAJOR if i % 5 == 0 else GRID_MINOR, (sx, 0), (sx, height))
    for j in range(math.floor(y0 / step), math.ceil(y1 / step) + 1):
        sy = camera.point((0.0, j * step))[1]
        pygame.draw.line(canvas, GRID_MAJOR if j % 5 == 0 else GRID_MINOR, (0, sy), (width, sy))


def _bounds(canvas, camera, level) -> None:
    """Shade what lies outside the level's bounds and frame them (leaving them loses)."""
    x0, y0, x1, y1 = level.bounds
    (left, top), (right, bottom) = camera.to_screen(np.array([[x0, y1], [x1, y0]]))
    frame = pygame.Rect(round(left), round(top), round(right - left), round(bottom - top))
    canvas.fill(OUTSIDE)
    pygame.draw.rect(canvas, (0, 0, 0, 0), frame)
    pygame.draw.rect(canvas, (255, 255, 255), frame, 2)


def _things(canvas, scene, camera, level) -> None:
    assets = scene.app.assets
    reachable = set(reachable_anchors(level))
    for i, anchor in enumerate(level.anchors):
        draw_anchor(canvas, assets, camera, anchor.position)
        if anchor.angle is not None:
            draw_clamp_arrow(canvas, camera, anchor.position, anchor.angle)
        label_pos = camera.point((anchor.position[0] + 16, anchor.position[1] + 16))
        ui.text(canvas, assets, str(i + 1), label_pos, 20, ui.INK if i in reachable else ui.BAD, bold=True)
    c = level.character
    draw_character(canvas, assets, camera, c.start, c.size, 1)
    hand = hand_start(level)
    pygame.draw.circle(canvas, ui.ACCENT, camera.point(hand), max(3, int(camera.length(5))), 2)
    if level.rope.max_length is not None:
        radius = level.rope.max_length + GRAB_RADIUS
        _circle_dashed(canvas, camera, hand, radius)
        label = camera.point((hand[0], hand[1] + radius))
        ui.text(canvas, assets, "rope reach", (label[0], label[1] + 4), 18, (255, 255, 255), anchor="midtop")


def _circle_dashed(canvas, camera, centre, radius: float) -> None:
    t = np.linspace(0.0, 2.0 * math.pi, 180)
    points = np.column_stack((centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)))
    draw_dashed(canvas, (255, 255, 255), camera.to_screen(points), 2)


def _outline(canvas, camera, level, ref, colour, width: int) -> None:
    vertices = geo.thing_vertices(level, ref)
    if ref.kind == ANCHOR:
        pygame.draw.circle(canvas, colour, camera.point(vertices[0]), max(10, int(camera.length(22))), width)
    else:
        pygame.draw.polygon(canvas, colour, camera.to_screen(np.array(vertices)).tolist(), width)


def _marks(canvas, scene, camera, level) -> None:
    for problem in scene.problems():
        for ref in problem.refs:
            if _exists(level, ref):
                _outline(canvas, camera, level, ref, ui.BAD, 3)
    for ref in scene.selection:
        if _exists(level, ref):
            _outline(canvas, camera, level, ref, SELECT, 2)
    for handle in scene.tools.handles(level, scene.selection):
        p = camera.point(handle.position)
        if handle.kind == "rotate":
            centre = geo.centre_of(level, scene.selection)
            pygame.draw.line(canvas, SELECT, camera.point(centre), p, 1)
            pygame.draw.circle(canvas, (255, 255, 255), p, 7)
            pygame.draw.circle(canvas, SELECT, p, 7, 2)
        elif handle.kind == "clamp":
            anchor = level.anchors[scene.selection[0].index]
            pygame.draw.line(canvas, SELECT, camera.point(anchor.position), p, 1)
            pygame.draw.circle(canvas, ui.ACCENT if anchor.angle is not None else (255, 255, 255), p, 7)
            pygame.draw.circle(canvas, ui.INK, p, 7, 2)
        else:
            box = pygame.Rect(0, 0, 2 * HANDLE, 2 * HANDLE)
            box.center = p
            pygame.draw.rect(canvas, (255, 255, 255), box)
            pygame.draw.rect(canvas, SELECT, box, 2)
    drag = scene.tools.drag
    if drag is not None and drag.mode == "box-select":
        a, b = camera.point(drag.start), camera.point(drag.current)
        rect = pygame.Rect(min(a[0], b[0]), min(a[1], b[1]), abs(a[0] - b[0]), abs(a[1] - b[1]))
        veil = pygame.Surface(rect.size, pygame.SRCALPHA)
        veil.fill((*SELECT, 40))
        canvas.blit(veil, rect)
        pygame.draw.rect(canvas, SELECT, rect, 1)
    if scene.tools.polygon:
        points = [camera.point(p) for p in scene.tools.polygon]
        cursor = camera.point(scene.tools.snapped(scene.to_world(scene.mouse)))
        if len(points) > 1:
            pygame.draw.lines(canvas, SELECT, False, points, 2)
        pygame.draw.line(canvas, SELECT, points[-1], cursor, 1)
        for p in points:
            pygame.draw.circle(canvas, (255, 255, 255), p, 5)
            pygame.draw.circle(canvas, SELECT, p, 5, 2)


def _exists(level, ref) -> bool:
    if ref.kind == BLOCK:
        return ref.index < len(level.blocks)
    if ref.kind == ANCHOR:
        return ref.index < len(level.anchors)
    return True


# ----------------------------------------------------------------- chrome
def _toolbar(surface, scene) -> None:
    assets = scene.app.assets
    for tool, rect in zip(TOOLS, scene.tool_rects()):
        label, key = _tool_label(tool)
        active = scene.tools.tool == tool
        pygame.draw.rect(surface, ui.ACCENT if active else ui.PAPER, rect, border_radius=8)
        pygame.draw.rect(surface, ui.INK, rect, 2, border_radius=8)
        ui.text(surface, assets, label, (rect.left + 10, rect.centery), 24, ui.INK, anchor="midleft", bold=active)
        ui.key_cap(surface, assets, key, (rect.right - 34, rect.centery), 18)
    grid, play = scene.toggle_rects()
    for rect, label, key, on in ((grid, f"Grid {scene.tools.grid:g}", "G", scene.tools.snapping),
                                 (play, "Test-play", "T", False)):
        pygame.draw.rect(surface, (120, 200, 130) if on else (200, 194, 210), rect, border_radius=8)
        pygame.draw.rect(surface, ui.INK, rect, 2, border_radius=8)
        ui.text(surface, assets, label, (rect.left + 10, rect.centery), 22, ui.INK, anchor="midleft")
        ui.key_cap(surface, assets, key, (rect.right - 34, rect.centery), 18)
    y = play.bottom + 16
    for keys, what in KEY_HELP:
        if y > surface.get_height() - 50:
            break
        ui.text(surface, assets, keys, (8, y), 16, ui.ACCENT, bold=True)
        ui.text(surface, assets, what, (LEFT_TEXT, y), 16, BAR_TEXT)
        y += 17


LEFT_TEXT = 82


def _tool_label(tool: str) -> tuple[str, str]:
    return TOOL_LABELS[tool]


def _panel(surface, scene) -> None:
    assets = scene.app.assets
    width, height = surface.get_size()
    area = pygame.Rect(width - RIGHT + 2, TOP + 2, RIGHT - 4, height - TOP - BOTTOM - 4)
    pygame.draw.rect(surface, ui.PAPER, area, border_radius=10)
    editing = scene.editing[0].key if scene.editing is not None else None
    bottom = area.top
    for rect, field, heading in scene.field_rows():
        if field is None:
            roomy = rect.height >= ROW  # closed-up rows (a short window) take a smaller heading
            ui.text(surface, assets, heading, (rect.left, rect.top + (4 if roomy else 0)), 26 if roomy else 19,
                    ui.INK, bold=True)
            pygame.draw.line(surface, ui.MUTED, (rect.left, rect.bottom - 2), (rect.right, rect.bottom - 2), 1)
        else:
            ui.text(surface, assets, field.label, (rect.left + 4, rect.centery), 21, ui.MUTED, anchor="midleft")
            box = pygame.Rect(rect.left + 150, rect.top + 1, rect.width - 150, rect.height - 2)
            active = field.key == editing
            pygame.draw.rect(surface, (255, 255, 255) if active else (244, 236, 224), box, border_radius=5)
            pygame.draw.rect(surface, ui.ACCENT if active else (214, 204, 196), box, 2, border_radius=5)
            text = scene.editing[1] + "|" if active else field.text
            ui.text(surface, assets, _clip(assets, text, box.width - 12, 21), (box.left + 6, box.centery), 21,
                    ui.INK, anchor="midleft")
        bottom = rect.bottom
    _checks(surface, scene, pygame.Rect(area.left + 8, bottom + 10, area.width - 16, area.bottom - bottom - 16))


def _checks(surface, scene, rect) -> None:
    assets = scene.app.assets
    problems = scene.problems()
    ui.text(surface, assets, "Checks", (rect.left, rect.top), 26, ui.INK, bold=True)
    y = rect.top + 26
    state = scene.replay_state()
    replay_line, colour = REPLAY_LINES[state]
    ui.text(surface, assets, replay_line, (rect.left + 4, y), 21, colour)
    y += 22
    if not problems:
        ui.text(surface, assets, "all checks pass", (rect.left + 4, y), 21, ui.GOOD)
        return
    for problem in problems:
        for line in _wrap(assets, problem.message, rect.width - 16, 20):
            if y > rect.bottom - 18:
                return
            ui.text(surface, assets, line, (rect.left + 4, y), 20, ui.BAD)
            y += 18
        y += 4


def _wrap(assets, text: str, width: int, size: int) -> list[str]:
    font = assets.font(size)
    lines, line = [], ""
    for word in text.split():
        trial = f"{line} {word}".strip()
        if font.size(trial)[0] > width and line:
            lines.append(line)
            line = word
        else:
            line = trial
    return lines + ([line] if line else [])


def _clip(assets, text: str, width: int, size: int) -> str:
    font = assets.font(size)
    while text and font.size(text)[0] > width:
        text = text[1:]
    return text


def _title_bar(surface, scene) -> None:
    assets = scene.app.assets
    width = surface.get_width()
    ui.text(surface, assets, "Springline editor", (12, 22), 30, ui.ACCENT, anchor="midleft", bold=True)
    ui.text(surface, assets, scene.title, (230, 22), 26, BAR_TEXT, anchor="midleft")
    history = scene.history
    parts = [f"zoom {scene.zoom * 100:.0f}%", f"undo {history.undo_depth}", f"redo {history.redo_depth}"]
    ui.text(surface, assets, "   ".join(parts), (width - 12, 22), 22, BAR_TEXT, anchor="midright")


def _status(surface, scene) -> None:
    assets = scene.app.assets
    width, height = surface.get_size()
    rect = pygame.Rect(0, height - 34 + 2, width, 32)
    pygame.draw.rect(surface, (30, 26, 38), rect)
    if scene.prompt is not None:
        ui.text(surface, assets, f"Save as: {scene.prompt}|", (12, rect.centery), 24, ui.ACCENT, anchor="midleft")
    else:
        message, colour = scene.status
        colour = BAR_TEXT if colour == ui.INK else colour
        ui.text(surface, assets, message, (12, rect.centery), 24, colour, anchor="midleft")
    x, y = scene.to_world(scene.mouse)
    ui.text(surface, assets, f"x {fmt(x)}  y {fmt(y)}", (width - 12, rect.centery), 22, BAR_TEXT,
            anchor="midright")


def _restore_dialog(surface, scene) -> None:
    ui.shade(surface, 140)
    rect = pygame.Rect(0, 0, 640, 150)
    rect.center = surface.get_rect().center
    ui.panel(surface, rect)
    assets = scene.app.assets
    ui.text(surface, assets, "Restore the autosave?", (rect.centerx, rect.top + 20), 40, anchor="midtop", bold=True)
    ui.text(surface, assets, "an autosave newer than the level file was found", (rect.centerx, rect.top + 64), 26,
            ui.MUTED, anchor="midtop")
    ui.text(surface, assets, "R  restore        N  discard", (rect.centerx, rect.top + 104), 28, anchor="midtop")

