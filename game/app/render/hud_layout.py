"""Where the HUD goes: screen rectangles that never cover a level object.

The play scene draws its panels into the rectangles :func:`play_hud` returns,
and the tests check the same rectangles against :func:`level_rects` for every
level, so what is drawn and what is tested cannot drift apart. Each panel has
a preferred place (title top-left, keys top-right, messages top-centre, the
hint bottom-centre, the preview in a corner); when that place would cover a
block, the goal, an anchor's reach or the character's start, the panel moves
to the nearest free place on screen (:func:`place`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pygame

#: free space kept between a panel and the window edge (px)
EDGE = 12
#: free space kept around level objects (px)
PAD = 8
#: candidate positions are tried on a grid this fine (px)
STEP = 4

Box = tuple[int, int, int, int]


def level_rects(level, camera) -> list[pygame.Rect]:
    """Screen rectangles of what a HUD must never cover: blocks, goal, anchors (with their motion), the start."""
    boxes = [np.array(block.vertices, dtype=float) for block in level.blocks]
    boxes.append(np.array((level.goal.min, level.goal.max), dtype=float))
    for anchor in level.anchors:
        reach = np.abs(anchor.motion.amplitude) if anchor.motion is not None else np.zeros(2)
        reach = reach + 20.0  # the anchor plate's radius
        centre = np.array(anchor.position, dtype=float)
        boxes.append(np.array((centre - reach, centre + reach)))
    half = np.array(level.character.size, dtype=float) / 2.0
    start = np.array(level.character.start, dtype=float)
    boxes.append(np.array((start - half, start + half)))
    rects = []
    for box in boxes:
        screen = camera.to_screen(box)
        low, high = screen.min(axis=0) - PAD, screen.max(axis=0) + PAD
        rects.append(pygame.Rect(int(low[0]), int(low[1]), int(np.ceil(high[0] - low[0])),
                                 int(np.ceil(high[1] - low[1]))))
    return rects


def place(size, preferred, screen_size, avoid=()) -> pygame.Rect | None:
    """A ``size`` rectangle on screen, meeting none of ``avoid``, its top-left nearest ``preferred``.

    Parameters
    ----------
    size : (int, int)
        Width and height of the panel (px).
    preferred : (int, int)
        Where its top-left corner would go on an empty screen.
    screen_size : (int, int)
        The window (px); the panel keeps :data:`EDGE` px from its edges.
    avoid : iterable of pygame.Rect
        What it must not cover.

    Returns
    -------
    pygame.Rect or None
        The free place nearest ``preferred`` (vertical moves cost twice as
        much, so top and bottom panels slide along their edge first); None
        when there is no free place.
    """
    box = _place(tuple(map(int, size)), tuple(map(int, preferred)), tuple(map(int, screen_size)),
                 tuple(tuple(pygame.Rect(r)) for r in avoid))
    return None if box is None else pygame.Rect(box)


@lru_cache(maxsize=256)
def _place(size, preferred, screen_size, avoid: tuple[Box, ...]) -> Box | None:
    # the HUD asks for the same few places every frame: cached, a frame costs a lookup
    w, h = size
    width, height = screen_size
    xs = np.unique(np.append(np.arange(EDGE, width - w - EDGE + 1, STEP), preferred[0]))
    ys = np.unique(np.append(np.arange(EDGE, height - h - EDGE + 1, STEP), preferred[1]))
    x, y = np.meshgrid(xs, ys)
    free = np.ones(x.shape, dtype=bool)
    for left, top, rw, rh in avoid:
        free &= (x + w <= left) | (x >= left + rw) | (y + h <= top) | (y >= top + rh)
    if not free.any():
        return None
    cost = np.where(free, (x - preferred[0]) ** 2 + 4 * (y - preferred[1]) ** 2, np.iinfo(np.int64).max)
    row, column = np.unravel_index(np.argmin(cost), cost.shape)
    return int(x[row, column]), int(y[row, column]), w, h


@dataclass(frozen=True)
class PlayHud:
    """The play scene's panels (None: not shown this frame) and the scale of their text."""

    title: pygame.Rect
    keys: pygame.Rect | None
    message: pygame.Rect | None
    hint: pygame.Rect | None
    preview: pygame.Rect | None
    scale: float = 1.0

    def rects(self) -> list[pygame.Rect]:
        """Every panel shown."""
        return [r for r in (self.title, self.keys, self.message, self.hint, self.preview) if r is not None]

    def size(self, base: int) -> int:
        """A font size of the HUD (one of the ``*_SIZE`` below) at this layout's scale."""
        return round(base * self.scale)


#: font sizes of the play HUD (px): title, time and rope lines, keys, message, hint, preview lines
TITLE_SIZE, LINE_SIZE, KEYS_SIZE, MESSAGE_SIZE, HINT_SIZE, PREVIEW_SIZE = 28, 22, 22, 26, 28, 24
#: text scales tried in turn until every panel finds a free place (small windows need the smaller)
SCALES = (1.0, 0.85, 0.72)
#: in the title panel: where the first line under the name starts, and the step between lines;
#: in the preview panel: the step between lines (px at scale 1)
LINES_TOP, LINE_STEP, PREVIEW_STEP = 40, 24, 28


def play_hud(assets, screen_size, avoid, *, title: str, lines, keys: str | None = None, message: str | None = None,
             hint: str | None = None, preview=None, preview_avoid=()) -> PlayHud:
    """Place the play scene's panels for these texts.

    Parameters
    ----------
    assets : Assets
        For the fonts (text widths).
    screen_size : (int, int)
    avoid : list of pygame.Rect
        The level's objects on screen (:func:`level_rects`).
    title : str
        The level's name.
    lines : list of str
        Lines under the name (time, ropes).
    keys, message, hint : str or None
        The key reminder, the one-line message, the hint (None: not shown).
    preview : list of str or None
        The fit preview's lines.
    preview_avoid : list of pygame.Rect
        What the preview must also keep clear of (the stroke being previewed).

    Returns
    -------
    PlayHud
        At the largest of :data:`SCALES` where every panel is free; when even
        the smallest is not, the panels that found no place sit at their
        preferred place (the layout test reports such a level).
    """
    for scale in SCALES:
        hud, complete = _play_hud(assets, screen_size, avoid, scale, title, lines, keys, message, hint, preview,
                                  preview_avoid)
        if complete:
            break
    return hud


def _play_hud(assets, screen_size, avoid, scale, title, lines, keys, message, hint, preview, preview_avoid):
    width, height = screen_size
    taken = list(avoid)
    missing = []

    def font(base, bold=False):
        return assets.font(round(base * scale), bold)

    def put(size, preferred):
        rect = place(size, preferred, screen_size, taken)
        if rect is None:
            missing.append(size)
            rect = pygame.Rect(preferred, size)
        taken.append(rect)
        return rect

    text_width = max([font(TITLE_SIZE, True).size(title)[0]] + [font(LINE_SIZE).size(t)[0] for t in lines])
    title_rect = put((max(round(240 * scale), text_width + 28),
                      round(LINES_TOP * scale) + round(LINE_STEP * scale) * len(lines) + 6), (EDGE, EDGE))
    keys_rect = message_rect = hint_rect = preview_rect = None
    if keys:
        size = (font(KEYS_SIZE).size(keys)[0] + 28, round(34 * scale))
        keys_rect = put(size, (width - EDGE - size[0], EDGE))
    if message:
        size = (font(MESSAGE_SIZE).size(message)[0] + 36, round(38 * scale))
        message_rect = put(size, ((width - size[0]) // 2, 14))
    if hint:
        size = (font(HINT_SIZE).size(hint)[0] + 40, round(44 * scale))
        hint_rect = put(size, ((width - size[0]) // 2, height - 14 - size[1]))
    if preview:
        size = (max(font(PREVIEW_SIZE).size(t)[0] for t in preview) + 36,
                round(PREVIEW_STEP * scale) * len(preview) + 20)
        taken.extend(preview_avoid)
        preview_rect = put(size, (width - EDGE - size[0], height - EDGE - size[1]))
    return PlayHud(title_rect, keys_rect, message_rect, hint_rect, preview_rect, scale), not missing
