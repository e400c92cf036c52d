"""What a teaching level draws: the ghost stroke to trace and the cue for letting go. Draws only."""

from __future__ import annotations

import math

import numpy as np
import pygame

from . import ui
from .strip import draw_dashed

GHOST = (70, 130, 210)
#: how long (s) before the cue its ring starts filling
CUE_LEAD = 1.0


def draw_ghost(surface, camera, points, phase: float) -> None:
    """The stroke to trace, dashed, with a dot running along it from its start (``phase`` in [0, 1))."""
    screen = camera.to_screen(np.asarray(points, dtype=float))
    draw_dashed(surface, GHOST, screen, width=4, dash=2)
    pygame.draw.circle(surface, GHOST, screen[0].astype(int).tolist(), 9, 3)
    head = screen[min(len(screen) - 1, int(phase * len(screen)))]
    pygame.draw.circle(surface, GHOST, head.astype(int).tolist(), 7)


def draw_cue(surface, assets, centre, waited: float, cue: float) -> None:
    """A ring filling up to the moment to let go, then a flash "Space: let go NOW!" around that moment."""
    due = waited >= cue
    radius = 34
    pygame.draw.circle(surface, ui.PAPER, centre, radius + 6)
    pygame.draw.circle(surface, ui.INK, centre, radius + 6, 2)
    fraction = min(1.0, max(0.0, 1.0 - (cue - waited) / CUE_LEAD))
    if fraction > 0.0:
        rect = pygame.Rect(0, 0, 2 * radius, 2 * radius)
        rect.center = centre
        end = math.pi / 2
        pygame.draw.arc(surface, ui.GOOD if due else ui.ACCENT, rect, end - 2 * math.pi * fraction, end, 8)
    label = "NOW!" if due else f"{max(0.0, cue - waited):.1f}"
    ui.text(surface, assets, label, centre, 20 if due else 24, ui.GOOD if due else ui.INK, anchor="center", bold=due)


def draw_walk_mark(surface, assets, camera, x: float, feet_y: float, reached: bool) -> None:
    """Where to walk to before the pull: an arrow down onto the ledge at ``x`` (world px), green once there."""
    colour = ui.GOOD if reached else GHOST
    tip = camera.point((x, feet_y))
    top = camera.point((x, feet_y + 70.0))
    pygame.draw.line(surface, colour, top, tip, 4)
    pygame.draw.polygon(surface, colour, [tip, (tip[0] - 9, tip[1] - 14), (tip[0] + 9, tip[1] - 14)])
    ui.text(surface, assets, "Space here" if reached else "walk here", (top[0], top[1] - 4), 22, colour,
            anchor="midbottom", bold=True)
