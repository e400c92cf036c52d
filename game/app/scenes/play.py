"""Playing a level: the world, the stroke being drawn, the HUD.

Input becomes per-tick world input (:class:`~game.app.controls.TickInputBuilder`);
each tick steps the world once and captures a :class:`~game.app.render.world_view.View`;
drawing blends the last two views. Confirming a stroke: Enter or a right
click once the fit preview is showing (the player first sets N with the
wheel or +/-); Backspace or a new left press discards it.
"""

from __future__ import annotations

import math

import numpy as np
import pygame

from game.sim.level import TICK
from game.sim.input import Stroke
from game.sim.rope_maker import SNAP_RADIUS, RopeRefused, make_rope, rope_points
from game.sim.world import World

from ..camera import Camera
from ..controls import TickInputBuilder
from ..framing import Framing
from ..render import ui
from ..render.hud_layout import (HINT_SIZE, KEYS_SIZE, LINE_SIZE, LINE_STEP, LINES_TOP, MESSAGE_SIZE, PREVIEW_SIZE,
                                 PREVIEW_STEP, TITLE_SIZE, PlayHud, level_rects, play_hud)
from ..render.level_view import LevelLayer
from ..render.stroke_view import draw_preview_panel, draw_stroke, preview_lines
from ..render.teaching import draw_cue, draw_ghost, draw_walk_mark
from ..render.world_tint import draw_tint
from ..progress import earned_stars, save as save_progress
from ..render.world_view import blend, capture, draw_view
from ..stroke import StrokeDraft
from .base import Scene

MESSAGE_TICKS = 200
#: most lines of rope readouts under the level's name
ROPE_LINES = 4

HINTS = {
    "draw": "Draw a rope: press on the ring and drag to the climber's hand",
    "missed": "The rope must end on the climber's hand: draw again from the ring",
    "standing": "Left / Right load the rope   Space: let it pull you",
    "pulled": "Space: let go!",
    "flying": "Fly to the flag...",
    "trace": "Trace the dotted rope: press on the ring and follow it to the climber's hand",
    "pull now": "Space: let the rope pull you",
    "walk": "Walk to the arrow (it loads the rope), then Space",
    "wait": "Wait for the ring... then Space to let go",
}
#: volume steps of the , and . keys
VOLUME_STEP = 0.1

SOUNDS = {"rope_made": "rope", "rope_refused": "fail", "released": "release", "let_go": "letgo", "won": "win",
          "lost": "lose"}


class PlayScene(Scene):
    """One level being played.

    Parameters
    ----------
    app : App
    index : int
        Index of the level in ``app.levels``.
    """

    def __init__(self, app, index: int) -> None:
        super().__init__(app)
        self.index = index
        self.entry = app.levels[index]
        self.level = self.entry.level
        self.world = World(self.level, seed=0)
        # the camera frames the bounds, pulled back while a rope flies past them (game/app/framing.py)
        self.framing = Framing()
        self.camera = Camera(self.level.bounds, app.size)
        # the level's screen rectangles, for the camera they were made for (they change only with it)
        self._level_rects: tuple = (None, [])
        self.layer = LevelLayer(app.assets, app.backdrop, self.level)
        self.draft = StrokeDraft(
            self.level.min_arcs, self.level.max_arcs, self.level.default_arcs, self._fit, ready=self._fit_ready
        )
        self.input = TickInputBuilder()
        self.current = capture(self.world)
        self.previous = self.current
        self.ghosts = True
        self.message: tuple[str, tuple, int] | None = None

    # ------------------------------------------------------------- fitting
    def _anchors(self) -> list:
        world = self.world
        return [(world.anchor_point(i), a.angle) for i, a in enumerate(self.level.anchors)]

    def _fit(self, points: np.ndarray, n_arcs: int) -> tuple:
        """The preview is the rope the world would make now (same snapping, clamp and statics)."""
        made = make_rope(Stroke(tuple(map(tuple, points)), n_arcs), self.level, self._anchors(), self.world.hand)
        return made.rod.curve, made.rod, made.attached

    def _fit_ready(self, points: np.ndarray, n_arcs: int) -> bool:
        """Whether the preview's fit is made (by the app's worker, :mod:`game.app.background_fit`)."""
        try:
            wanted = rope_points(Stroke(tuple(map(tuple, points)), n_arcs), self.level, self._anchors())
        except RopeRefused:
            return True  # refused before any fit: the preview says why at once
        return self.app.fits.ready(wanted.points, wanted.n_arcs)

    # -------------------------------------------------------------- events
    def world_point(self, pos) -> np.ndarray:
        return self.camera.to_world(np.asarray(pos, dtype=float))

    def process_event(self, event) -> None:
        kind = event.type
        if kind == pygame.KEYDOWN:
            self.key_down(event.key)
        elif kind == pygame.KEYUP:
            self.input.key_up(event.key)
        elif kind == pygame.MOUSEBUTTONDOWN:
            if event.button == 1:
                if self.world.rules.may_draw:
                    self.draft.begin(self.world_point(event.pos))
                else:
                    self.say("ropes can only be drawn before the jump (R retries)", ui.BAD)
            elif event.button == 3:
                self.confirm()
        elif kind == pygame.MOUSEMOTION:
            self.draft.extend(self.world_point(event.pos))
        elif kind == pygame.MOUSEBUTTONUP and event.button == 1:
            preview = self.draft.finish()
            if preview is not None and preview.problem:
                self.app.assets.play("fail")
        elif kind == pygame.MOUSEWHEEL and self.draft.state == "preview":
            self.draft.change_arcs(1 if event.y > 0 else -1 if event.y < 0 else 0)
        elif kind == pygame.WINDOWFOCUSLOST:
            self.input.release_all()

    def key_down(self, key: int) -> None:
        if key == pygame.K_ESCAPE:
            self.app.push_scene("pause", self)
        elif key in (pygame.K_h, pygame.K_F1):
            self.app.push_scene("help")
        elif key == pygame.K_r:
            self.retry()
        elif key == pygame.K_g:
            self.ghosts = not self.ghosts
        elif key == pygame.K_m:
            self.set_sound(muted=not self.app.progress.muted)
        elif key in (pygame.K_COMMA, pygame.K_PERIOD):
            step = VOLUME_STEP if key == pygame.K_PERIOD else -VOLUME_STEP
            self.set_sound(volume=round(min(1.0, max(0.0, self.app.progress.volume + step)), 2))
        elif key in (pygame.K_PLUS, pygame.K_EQUALS, pygame.K_KP_PLUS) and self.draft.state == "preview":
            self.draft.change_arcs(1)
        elif key in (pygame.K_MINUS, pygame.K_KP_MINUS) and self.draft.state == "preview":
            self.draft.change_arcs(-1)
        elif key in (pygame.K_RETURN, pygame.K_KP_ENTER):
            self.confirm()
        elif key in (pygame.K_BACKSPACE, pygame.K_DELETE):
            self.draft.discard()
        else:
            self.input.key_down(key)

    def confirm(self) -> None:
        """Hand the previewed stroke to the world (it becomes a rope at the next tick)."""
        stroke = self.draft.confirm()
        if stroke is not None:
            self.input.add_stroke(stroke)

    def retry(self) -> None:
        """Start the level again at the next tick."""
        self.draft.discard()
        self.input.press("retry")

    def restart(self, seed: int = 0) -> None:
        """A fresh world (tick 0), as a replay of this level expects."""
        self.world = World(self.level, seed=seed)
        self.current = capture(self.world)
        self.previous = self.current
        self.message = None
        self.set_framing(Framing())

    def set_sound(self, *, muted: bool | None = None, volume: float | None = None) -> None:
        """Change mute or volume, apply it to the sounds and keep it with the progress."""
        progress = self.app.progress
        progress.muted = progress.muted if muted is None else muted
        progress.volume = progress.volume if volume is None else volume
        self.app.assets.muted, self.app.assets.volume = progress.muted, progress.volume
        self.say("sound off" if progress.muted else f"volume {round(progress.volume * 100)} %")
        try:
            save_progress(progress, self.app.progress_path)
        except OSError as error:
            self.app.notify(f"settings not saved: {error.strerror or error}")

    # ------------------------------------------------------------- teaching
    def cue_waited(self) -> float | None:
        """Seconds since the ropes began to pull, on a level with a release cue (None otherwise)."""
        pulled = self.world.rules.pull_tick
        if self.level.teaching.release_cue is None or pulled is None or self.world.phase != "pulled":
            return None
        return (self.world.tick - pulled) * TICK

    def walked_to_mark(self) -> bool:
        """Whether the character stands at (or past) the level's walk mark, walking away from its start."""
        mark = self.level.teaching.walk_to
        if mark is None:
            return True
        start, x = self.level.character.start[0], self.world.character.position.x
        return x <= mark if mark < start else x >= mark

    def cue_due(self) -> bool:
        """Whether the cue says let go now (a press now lets go at the next tick)."""
        waited = self.cue_waited()
        return waited is not None and waited >= self.level.teaching.release_cue - 1e-9

    def say(self, text: str, colour=ui.INK) -> None:
        self.message = (text, colour, self.world.tick + MESSAGE_TICKS)

    # -------------------------------------------------------------- ticking
    def update(self, dt: float) -> None:
        self.app.fits.poll()
        self.step_with(self.input.take())

    def step_with(self, tick_input) -> None:
        """Step the world once under ``tick_input`` and react to its events."""
        events = self.world.step(tick_input)
        self.previous = self.current
        self.current = capture(self.world, self.current)
        self.frame_ropes()
        for event in events:
            self.on_event(event)

    def frame_ropes(self) -> None:
        """Follow the ropes with the camera (:mod:`game.app.framing`), up to one bounds' size past each side."""
        points = np.concatenate([rope.points for rope in self.current.ropes]) if self.current.ropes else np.empty((0, 2))
        self.set_framing(self.framing.follow(self.level.bounds, points, TICK))

    def set_framing(self, framing: Framing) -> None:
        """Frame ``framing``'s rectangle; the camera is made anew only when it changes."""
        if framing.growth != self.framing.growth:
            self.camera = Camera(framing.rect(self.level.bounds), self.camera.screen_size, self.camera.margin)
        self.framing = framing

    def on_event(self, event) -> None:
        if event.kind in SOUNDS:
            self.app.assets.play(SOUNDS[event.kind])
        if event.kind in ("let_go", "won", "lost"):
            self.message = None  # what the rope was is old news once the climber flies, and on the result screen
        if event.kind == "rope_refused":
            self.say(f"no rope: {event.detail}", ui.BAD)
        elif event.kind == "rope_made":
            self.say(f"rope made: {event.detail}", ui.GOOD)
        elif event.kind == "retry":
            self.message = None
            self.previous = self.current
        elif event.kind == "won":
            ticks = self.world.attempt_tick
            arcs = sum(rope.rod.n_arcs for rope in self.world.ropes.values())
            best = self.app.record_win(self.entry.id, ticks, earned_stars(self.level, ticks, arcs))
            self.app.push_scene("result", self, won=True, ticks=ticks, best=best)
        elif event.kind == "lost":
            self.app.push_scene("result", self, won=False, detail=event.detail)

    def pause(self) -> None:
        self.input.release_all()

    def resize(self, size) -> None:
        self.camera = self.camera.resized(size)

    # -------------------------------------------------------------- drawing
    def hint(self) -> str:
        if self.draft.state != "empty":
            return ""
        teaching = self.level.teaching
        if self.world.phase == "standing" and not any(r.held for r in self.current.ropes):
            if self.current.ropes:
                return HINTS["missed"]
            return HINTS["trace"] if teaching.ghost else HINTS["draw"]
        if teaching.release_cue is not None and self.world.phase == "standing":
            return HINTS["pull now"] if self.walked_to_mark() else HINTS["walk"]
        if teaching.release_cue is not None and self.world.phase == "pulled" and not self.cue_due():
            return HINTS["wait"]
        return HINTS.get(self.world.phase, "")

    def draw(self, surface, alpha: float) -> None:
        self.layer.draw(surface, self.camera)
        draw_tint(surface, self.level.teaching.world)
        view = blend(self.previous, self.current, alpha)
        draw_view(surface, self.app.assets, self.camera, self.level, view, ghosts=self.ghosts)
        if self.hint() in (HINTS["draw"], HINTS["missed"], HINTS["trace"]):
            self.draw_snap_rings(surface, view, alpha)
        if self.level.teaching.ghost and self.world.phase == "standing" and not any(r.held for r in view.ropes):
            draw_ghost(surface, self.camera, self.level.teaching.ghost, ((self.world.tick + alpha) / 120.0) % 1.0)
        mark = self.level.teaching.walk_to
        if mark is not None and self.world.phase == "standing" and any(r.held for r in view.ropes):
            feet = self.world.character.position.y - self.level.character.size[1] / 2
            draw_walk_mark(surface, self.app.assets, self.camera, mark, feet, self.walked_to_mark())
        draw_stroke(surface, self.app.assets, self.camera, self.draft)
        waited = self.cue_waited()
        if waited is not None:
            draw_cue(surface, self.app.assets, self.camera.point(self.world.hand + (0.0, 80.0)), waited,
                     self.level.teaching.release_cue)
        self.draw_hud(surface, view)

    def hud(self, view, size) -> PlayHud:
        """Where this frame's panels go (they never cover the level: :mod:`game.app.render.hud_layout`)."""
        showing = self.message is not None and self.message[2] > self.world.tick
        preview = [text for text, _ in preview_lines(self.draft)] if self.draft.state == "preview" else None
        camera, rects = self._level_rects
        if camera != self.camera:
            rects = level_rects(self.level, self.camera)
            self._level_rects = (self.camera, rects)
        return play_hud(self.app.assets, size, rects,
                        title=self.title(), lines=self.hud_lines(view),
                        keys=KEYS if self.draft.state == "empty" else None,
                        message=self.message[0] if showing else None, hint=self.hint() or None,
                        preview=preview, preview_avoid=self.busy_rects(view) if preview else ())

    def title(self) -> str:
        return f"{self.index + 1}. {self.level.name}"

    def hud_lines(self, view) -> list[str]:
        """The lines under the level's name: the time, then each rope."""
        time_text = ui.format_ticks(view.attempt_tick, TICK)
        best = self.app.progress.best_ticks.get(self.entry.id)
        if best is not None:
            time_text += f"    best {ui.format_ticks(best, TICK)}"
        shown = view.ropes if len(view.ropes) <= ROPE_LINES else view.ropes[: ROPE_LINES - 1]
        lines = [time_text] + [rope_line(rope) for rope in shown]
        if len(shown) < len(view.ropes):
            lines.append(f"and {len(view.ropes) - len(shown)} more ropes")
        return lines

    def busy_rects(self, view) -> list[pygame.Rect]:
        """Screen rectangles of the stroke, the anchors and the character (for placing panels)."""
        points = [self.camera.to_screen(np.asarray(self.draft.points, dtype=float))] if self.draft.points else []
        points.append(self.camera.to_screen(np.vstack((view.anchors.reshape(-1, 2), view.character[None]))))
        rects = []
        for group in points:
            low, high = group.min(axis=0) - 40, group.max(axis=0) + 40
            rects.append(pygame.Rect(int(low[0]), int(low[1]), int(high[0] - low[0]), int(high[1] - low[1])))
        return rects

    def draw_snap_rings(self, surface, view, alpha: float) -> None:
        """Pulsing rings where a stroke must start (the world's snap radius)."""
        pulse = 0.5 + 0.5 * math.sin((self.world.tick + alpha) * 0.12)
        radius = int(self.camera.length(SNAP_RADIUS) * (0.85 + 0.15 * pulse))
        for position in view.anchors:
            pygame.draw.circle(surface, ui.ACCENT, self.camera.point(position), radius, 3)
        pygame.draw.circle(surface, ui.ACCENT, self.camera.point(self.world.hand), int(self.camera.length(8)), 3)

    def draw_hud(self, surface, view) -> None:
        assets = self.app.assets
        hud = self.hud(view, surface.get_size())
        rect, top, step = hud.title, hud.size(LINES_TOP), hud.size(LINE_STEP)
        ui.panel(surface, rect, radius=12)
        ui.text(surface, assets, self.title(), (rect.left + 14, rect.top + hud.size(10)), hud.size(TITLE_SIZE),
                bold=True)
        for k, line in enumerate(self.hud_lines(view)):
            ui.text(surface, assets, line, (rect.left + 14, rect.top + top + step * k), hud.size(LINE_SIZE),
                    ui.MUTED if k == 0 else ui.INK)
        if hud.hint is not None:
            ui.panel(surface, hud.hint, radius=22)
            ui.text(surface, assets, self.hint(), hud.hint.center, hud.size(HINT_SIZE), anchor="center")
        if hud.message is not None:
            ui.panel(surface, hud.message, radius=12, border=self.message[1])
            ui.text(surface, assets, self.message[0], hud.message.center, hud.size(MESSAGE_SIZE), self.message[1],
                    anchor="center")
        if hud.keys is not None:
            ui.panel(surface, hud.keys, radius=12)
            ui.text(surface, assets, KEYS, hud.keys.center, hud.size(KEYS_SIZE), anchor="center")
        if hud.preview is not None:
            draw_preview_panel(surface, assets, self.draft, hud.preview, hud.size(PREVIEW_SIZE),
                               hud.size(PREVIEW_STEP))


KEYS = "H help   Esc pause   R retry   G ghosts"


def rope_line(rope) -> str:
    """One rope's readout; a straight rope rests with no bending, so any stiffness holds it."""
    ratio = "any stiffness is stable" if rope.stiffness == float("inf") else f"EI = {rope.stiffness:.2f} x threshold"
    return f"rope {rope.anchor + 1}: {ratio}" + ("  held" if rope.held else "")
