"""The sandbox scene: events become per-tick :class:`~game.sim.sandbox.sandbox.SandboxInput`.

Controls: left drag from a body's outline draws a strand; a left click on a
strand selects it; right drag (or Ctrl + left drag) grabs a body and throws it
on release. ``[`` / ``]`` arcs, ``-`` / ``=`` stiffness margin, ``,`` / ``.``
damping (of the selected strand, else of the next one), Delete removes the
selected strand, C clears every strand, G shows the rest-shape ghosts, M plays
the head motion, H grows a head of hair, S saves, L loads, Esc quits (asking
first, with a second Esc, when strands were changed since the last save).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pygame

from game.sim.atomic_io import AtomicWriteError
from game.sim.sandbox.hairdo import hair_strokes
from game.sim.sandbox.sandbox import BOUNDS, FLOOR_Y, Sandbox, SandboxInput
from game.sim.sandbox.scene_file import SceneFileError, load_scene, save_scene
from game.sim.sandbox.strand import StrandRefused, StrandSettings

from ..camera import Camera
from ..render import ui
from ..render.hud_layout import place
from ..scenes.base import Scene
from .draw import body_rects, draw_bodies, draw_floor, draw_strands

MESSAGE_TICKS = 180
HAIR_COUNT = 40
#: a press and release closer than this (screen px) is a click, not a stroke
CLICK = 4.0
STEPS = {"n_arcs": 1, "margin": 0.25, "damping": 0.05}
KEYS = {
    pygame.K_LEFTBRACKET: ("n_arcs", -1), pygame.K_RIGHTBRACKET: ("n_arcs", 1),
    pygame.K_MINUS: ("margin", -1), pygame.K_EQUALS: ("margin", 1), pygame.K_PLUS: ("margin", 1),
    pygame.K_COMMA: ("damping", -1), pygame.K_PERIOD: ("damping", 1),
}
HELP = ("drag from an outline: strand    right drag: throw    click strand: select    [ ] arcs   - = margin"
        "   , . damping    Del delete   C clear   G ghosts   M move head   H hair   S save   L load")


class SandboxScene(Scene):
    """The free scene of strands on bodies.

    Parameters
    ----------
    app : App
    path : Path, where S saves and L loads
    sandbox : Sandbox, optional, the scene to start from (default: the starting scene)
    """

    def __init__(self, app, path: Path, sandbox: Sandbox | None = None) -> None:
        super().__init__(app)
        self.path = Path(path)
        self.sandbox = sandbox or Sandbox()
        self.camera = Camera(BOUNDS, app.size, margin=0.0)
        self.settings = StrandSettings()
        self.selected: int | None = None
        self.ghosts = False
        self.stroke: list[tuple[float, float]] = []
        self._press: tuple[int, int] | None = None
        self._pointer: tuple[float, float] | None = None
        self._pending = {"grab": False, "release": False, "motion": False}
        self._strokes: list = []
        self.message: tuple[str, tuple, int] | None = None
        self.drawn = 0
        #: strands changed since the scene was loaded or saved (Esc then asks first)
        self.unsaved = False
        self._quit_asked = False

    # -------------------------------------------------------------- input
    def world(self, pos) -> tuple[float, float]:
        x, y = self.camera.to_world(np.asarray(pos, dtype=float))
        return float(x), float(y)

    def process_event(self, event) -> None:
        kind = event.type
        if kind == pygame.MOUSEBUTTONDOWN:
            self._pointer = self.world(event.pos)
            throw = event.button == 3 or (event.button == 1 and pygame.key.get_mods() & pygame.KMOD_CTRL)
            if throw:
                self._pending["grab"] = True
            elif event.button == 1:
                self._press = event.pos
                self.stroke = [self._pointer]
        elif kind == pygame.MOUSEMOTION:
            self._pointer = self.world(event.pos)
            if self._press is not None:
                self.stroke.append(self._pointer)
        elif kind == pygame.MOUSEBUTTONUP:
            self._pointer = self.world(event.pos)
            if event.button == 1 and self._press is not None:
                self.finish_stroke(event.pos)
            self._pending["release"] = True
        elif kind == pygame.KEYDOWN:
            self.key_down(event.key)

    def finish_stroke(self, pos) -> None:
        press, self._press = self._press, None
        points, self.stroke = self.stroke, []
        if np.hypot(pos[0] - press[0], pos[1] - press[1]) < CLICK and len(points) < 4:
            self.selected = self.sandbox.strand_near(points[0], radius=12.0 / self.camera.scale)
            if self.selected is not None:
                self.say(self.describe(self.selected))
            return
        self._strokes.append((tuple(points), self.settings))
        self.unsaved = True

    def key_down(self, key: int) -> None:
        asked, self._quit_asked = self._quit_asked, False
        if key == pygame.K_ESCAPE:
            if self.unsaved and not asked:
                self._quit_asked = True
                self.say("unsaved strands: S saves, Esc again quits without saving", ui.BAD)
            else:
                self.app.quit()
        elif key in KEYS:
            name, sign = KEYS[key]
            self.adjust(name, sign * STEPS[name])
        elif key in (pygame.K_DELETE, pygame.K_BACKSPACE) and self.selected is not None:
            self.sandbox.delete_strand(self.selected)
            self.unsaved = True
            self.say(f"strand {self.selected} deleted")
            self.selected = None
        elif key == pygame.K_c:
            self.sandbox.clear()
            self.unsaved = True
            self.selected = None
            self.say("every strand cleared")
        elif key == pygame.K_g:
            self.ghosts = not self.ghosts
        elif key == pygame.K_m:
            self._pending["motion"] = True
        elif key == pygame.K_h:
            self.grow_hair()
        elif key == pygame.K_s:
            self.save()
        elif key == pygame.K_l:
            self.load()

    def adjust(self, name: str, delta: float) -> None:
        """Change one setting of the selected strand (or of the next strand)."""
        if self.selected is None:
            self.settings = self.settings.with_(**{name: getattr(self.settings, name) + delta})
            self.say(f"next strand: {self.settings_text(self.settings)}")
            return
        strand = self.sandbox.strands[self.selected]
        try:
            self.sandbox.set_settings(strand.id, strand.settings.with_(**{name: getattr(strand.settings, name) + delta}))
            self.unsaved = True
            self.say(self.describe(strand.id))
        except StrandRefused as refusal:
            self.say(str(refusal), ui.BAD)

    def grow_hair(self) -> None:
        head = next((b for b in self.sandbox.bodies if b.spec.kind == "head"), None)
        if head is None:
            return
        x, y, _ = head.pose()
        self.unsaved = True
        for points in hair_strokes((x, y), head.spec.radius, HAIR_COUNT):
            try:
                self.sandbox.add_stroke(points, self.settings)
            except StrandRefused:
                continue
        self.say(f"{len(self.sandbox.strands)} strands")

    def save(self) -> None:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            save_scene(self.sandbox, self.path)
            self.unsaved = False
            self.say(f"saved {self.path.name}", ui.GOOD)
        except (AtomicWriteError, OSError) as error:
            self.say(f"not saved: {error}", ui.BAD)

    def load(self) -> None:
        try:
            self.sandbox = load_scene(self.path)
            self.unsaved = False
            self.selected = None
            self.say(f"loaded {self.path.name}", ui.GOOD)
        except SceneFileError as error:
            self.say(str(error), ui.BAD)

    # ------------------------------------------------------------ ticking
    def take_input(self) -> SandboxInput:
        """This tick's input (and forget it)."""
        tick_input = SandboxInput(self._pointer, self._pending["grab"], self._pending["release"],
                                  tuple(self._strokes), self._pending["motion"])
        self._pending = {"grab": False, "release": False, "motion": False}
        self._strokes = []
        return tick_input

    def update(self, dt: float) -> None:
        for text in self.sandbox.step(self.take_input()):
            self.say(text, ui.BAD if text.startswith("no strand") else ui.INK)
        if self.selected is not None and self.selected not in self.sandbox.strands:
            self.selected = None

    def resize(self, size) -> None:
        self.camera = self.camera.resized(size)

    def say(self, text: str, colour=ui.INK) -> None:
        self.message = (text, colour, self.sandbox.tick + MESSAGE_TICKS)

    # ------------------------------------------------------------ drawing
    @staticmethod
    def settings_text(settings: StrandSettings) -> str:
        return f"{settings.n_arcs} arcs, margin {settings.margin:.2f}, damping {settings.damping:.2f} s"

    def describe(self, strand_id: int) -> str:
        strand = self.sandbox.strands[strand_id]
        ratio = strand.stiffness_ratio
        stable = "stable" if strand.rod.stable else "UNSTABLE rest"
        ratio_text = "any stiffness is stable" if ratio == float("inf") else f"EI = {ratio:.2f} x threshold"
        return f"strand {strand_id}: {self.settings_text(strand.settings)}; {ratio_text} ({stable})"

    def draw(self, surface, alpha: float) -> None:
        self.app.backdrop.draw(surface)
        draw_floor(surface, self.camera)
        self.drawn = draw_strands(surface, self.camera, self.sandbox, ghosts=self.ghosts, selected=self.selected)
        draw_bodies(surface, self.camera, self.sandbox)
        if len(self.stroke) >= 2:
            points = self.camera.to_screen(np.asarray(self.stroke)).tolist()
            pygame.draw.lines(surface, ui.INK, False, points, 6)
            pygame.draw.lines(surface, (255, 255, 255), False, points, 2)
        self.draw_hud(surface)

    def help_rect(self, size, info: pygame.Rect) -> pygame.Rect:
        """The help bar: just above the floor, moved where it covers neither the floor, a body nor ``info``."""
        w, _ = size
        help_size = (min(w - 24, self.app.assets.font(16).size(HELP)[0] + 24), 30)
        floor = self.camera.point((0.0, FLOOR_Y))[1]
        avoid = [pygame.Rect(0, floor - 2, w, size[1]), info, *body_rects(self.camera, self.sandbox)]
        return place(help_size, ((w - help_size[0]) // 2, floor - 10 - help_size[1]), size, avoid) or \
            pygame.Rect(((w - help_size[0]) // 2, 12), help_size)

    def draw_hud(self, surface) -> None:
        assets = self.app.assets
        w, h = surface.get_size()
        bank = self.sandbox.bank
        lines = [f"{len(bank)} strands, {bank.awake_count} awake, {self.drawn} drawn",
                 f"next strand: {self.settings_text(self.settings)}"]
        if self.selected is not None:
            lines.append(self.describe(self.selected))
        font = assets.font(20)
        width = max(font.size(t)[0] for t in lines) + 28
        rect = pygame.Rect(12, 12, width, 24 * len(lines) + 14)
        ui.panel(surface, rect, radius=10)
        for k, text in enumerate(lines):
            ui.text(surface, assets, text, (rect.left + 14, rect.top + 8 + 24 * k), 20)
        help_rect = self.help_rect((w, h), rect)
        ui.panel(surface, help_rect, radius=10)
        ui.text(surface, assets, HELP, help_rect.center, 16, ui.MUTED, anchor="center")
        if self.message is not None and self.message[2] > self.sandbox.tick:
            ui.text(surface, assets, self.message[0], (w // 2, 20), 24, self.message[1], anchor="midtop", bold=True)
