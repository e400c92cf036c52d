"""The stroke being drawn and its fit preview: arcs in alternating colours, gates as dots."""

from __future__ import annotations

import numpy as np
import pygame

from ..camera import Camera
from ..stroke import Preview, StrokeDraft
from . import ui
from .strip import draw_strip

LIVE = (255, 255, 255)
LIVE_EDGE = (38, 30, 44)
ARC_COLOURS = ((255, 150, 64), (70, 170, 200))
SAMPLES_PER_ARC = 24


def draw_stroke(surface, assets, camera: Camera, draft: StrokeDraft) -> None:
    """The live stroke while drawing, the fitted arcs and gates in preview."""
    if draft.state == "empty" or len(draft.points) < 2:
        return
    points = camera.to_screen(np.asarray(draft.points, dtype=float))
    if draft.state == "drawing":
        draw_strip(surface, LIVE_EDGE, points, 7.0, 7.0, core=False)
        draw_strip(surface, LIVE, points, 3.0, 3.0, core=False)
        return
    corner = points.min(axis=0) - 8
    size = np.ceil(points.max(axis=0) - corner + 8).astype(int)
    trace = pygame.Surface((int(size[0]), int(size[1])), pygame.SRCALPHA)
    pygame.draw.lines(trace, (255, 255, 255, 150), False, (points - corner).tolist(), 9)
    surface.blit(trace, corner.astype(int))
    preview = draft.preview
    if preview is None or preview.curve is None:
        return
    draw_arcs(surface, camera, preview)


def draw_arcs(surface, camera: Camera, preview: Preview) -> None:
    """Each arc of the fitted curve in its own colour, with the N+1 gates."""
    curve = preview.curve
    gates = curve.gate_arclengths
    width = max(3, int(6 * camera.scale))
    # every arc's samples in one evaluation of the curve (row i: arc i, ends included)
    fraction = np.linspace(0.0, 1.0, SAMPLES_PER_ARC)
    s = gates[:-1, None] + (gates[1:] - gates[:-1])[:, None] * fraction
    arcs = camera.to_screen(curve.points_at(s.ravel())).reshape(curve.n_arcs, SAMPLES_PER_ARC, 2)
    for i, arc in enumerate(arcs):
        draw_strip(surface, ui.INK, arc, width + 4, width + 4, core=False)
        draw_strip(surface, ARC_COLOURS[i % 2], arc, width, width, core=False)
    radius = max(3, int(5 * camera.scale))
    for gate in camera.to_screen(curve.gate_points):
        pygame.draw.aacircle(surface, ui.INK, gate.tolist(), radius + 2)
        pygame.draw.aacircle(surface, (255, 255, 255), gate.tolist(), radius)


def preview_lines(draft: StrokeDraft) -> list[tuple[str, tuple]]:
    """The text under the preview: N, suggestion, error, what to press, or why it fails."""
    preview = draft.preview
    if preview is None:
        return []
    lines = [(f"{preview.n_arcs} arcs   (suggested: at least {preview.suggested}; here {draft.min_arcs} to"
              f" {draft.max_arcs})", ui.INK)]
    if preview.pending:
        lines.append(("fitting the arcs...", ui.MUTED))
        return lines
    if preview.curve is None:
        lines.append((f"cannot make a rope: {preview.problem}", ui.BAD))
        lines.append(("draw again (press and drag from a ring)", ui.MUTED))
        return lines
    lines.append((f"fit error {preview.error:.1f} px     length {preview.curve.total_length:.0f} px", ui.INK))
    rod = preview.rod
    if rod is not None and getattr(rod, "ei_min_exact", 0.0) > 0.0:
        lines.append((f"stiffness {rod.ei / rod.ei_min_exact:.2f} x stability threshold (stable)", ui.GOOD))
    if preview.attached is False:
        lines.append(("the tip misses the climber's hand: it will hang free", ui.BAD))
    lines.append(("wheel or + / -: arcs     Enter or right click: make the rope", ui.MUTED))
    lines.append(("Backspace: discard     drag again: redraw", ui.MUTED))
    return lines


def draw_preview_panel(surface, assets, draft: StrokeDraft, rect, size: int, step: int) -> None:
    """The preview's text (``size`` px, a line every ``step`` px) in the panel ``rect``.

    ``rect`` comes from :func:`game.app.render.hud_layout.play_hud`, which keeps it off the level.
    """
    ui.panel(surface, rect, radius=12)
    y = rect.top + 12
    for text, colour in preview_lines(draft):
        ui.text(surface, assets, text, (rect.left + 18, y), size, colour)
        y += step
