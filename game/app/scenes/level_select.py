"""Level select: the worlds, each a band of level cards, locked until the level before is solved,
with best times and the three stars (won, under par, within the arc budget)."""

from __future__ import annotations

import math

import pygame

from game.sim.level import TICK

from ..application import load_entries
from ..progress import STARS
from ..render import ui
from .base import Scene

COLUMNS = 4
CARD = (250, 150)
GAP = 24
MIN_CARD_HEIGHT = 60
#: height of a world's title above its cards
WORLD_TITLE = 30
WORLDS = {1: "World 1: arches, loops and timing", 2: "World 2: moving and twin anchors",
          3: "World 3: low gravity, heavy climbers, fixed clamps, ropes over blocks"}


class LevelSelectScene(Scene):
    """Arrows or the mouse choose, Enter or a click plays, E edits, N makes a new level, Esc goes back."""

    def __init__(self, app) -> None:
        super().__init__(app)
        self.selected = app.next_to_play() or 0
        self.size = app.size
        #: the levels folder to reload when the editor returns (False: not editing)
        self.editing_folder = False

    def resize(self, size) -> None:
        self.size = size

    def worlds(self) -> list[tuple[int, list[int]]]:
        """(world, indices of its levels) in play order (the entries come sorted by world)."""
        groups: list[tuple[int, list[int]]] = []
        for index, entry in enumerate(self.app.levels):
            world = entry.level.teaching.world if entry.level is not None else 0
            if not groups or groups[-1][0] != world:
                groups.append((world, []))
            groups[-1][1].append(index)
        return groups

    def layout(self) -> tuple[list[pygame.Rect], list[tuple[int, tuple[int, int]]]]:
        """Card rectangles (one per level) and where each world's title goes."""
        count = len(self.app.levels)
        groups = self.worlds()
        widest = max((len(members) for _, members in groups), default=1)
        top = 130
        # cards shrink, and rows grow longer, until every world is on screen
        for columns in range(min(COLUMNS, max(1, widest)), max(COLUMNS, widest) + 1):
            rows = sum(-(-len(members) // columns) for _, members in groups)
            spare = self.size[1] - top - 50 - len(groups) * WORLD_TITLE - (rows - 1) * GAP
            width = min(CARD[0], (self.size[0] - 40 - (columns - 1) * GAP) // columns)
            height = min(CARD[1], spare // max(1, rows))
            if height >= MIN_CARD_HEIGHT or width < 2 * MIN_CARD_HEIGHT:
                break
        left = (self.size[0] - (columns * width + (columns - 1) * GAP)) // 2
        rects: list[pygame.Rect] = [pygame.Rect(0, 0, 0, 0)] * count
        titles = []
        y = top
        for world, members in groups:
            titles.append((world, (left, y)))
            y += WORLD_TITLE
            for k, index in enumerate(members):
                row, column = divmod(k, columns)
                rects[index] = pygame.Rect(left + column * (width + GAP), y + row * (height + GAP), width, height)
            y += -(-len(members) // columns) * (height + GAP)
        return rects, titles

    def card_rects(self) -> list[pygame.Rect]:
        return self.layout()[0]

    def playable(self, index: int) -> bool:
        entry = self.app.levels[index]
        return entry.level is not None and self.app.progress.unlocked(self.app.level_ids, index)

    def open(self, index: int) -> None:
        if self.playable(index):
            self.app.assets.play("click")
            self.app.push_scene("play", index)
        else:
            entry = self.app.levels[index]
            self.app.assets.play("fail")
            self.app.notify(entry.problem or "locked: solve the level before it first")

    def edit(self, path) -> None:
        """Open the level editor on ``path`` (None: a new level)."""
        from ..editor import open_editor

        if open_editor(self.app, path) is not None:
            levels = self.app.levels
            self.editing_folder = levels[0].path.parent if levels else None

    def resume(self) -> None:
        # back from the editor, which may have saved new or changed levels
        if self.editing_folder is not False:
            self.app.levels = load_entries(self.editing_folder)
            self.selected = min(self.selected, max(0, len(self.app.levels) - 1))
            self.editing_folder = False

    def process_event(self, event) -> None:
        count = len(self.app.levels)
        if event.type == pygame.KEYDOWN:
            if event.key == pygame.K_ESCAPE:
                self.app.scenes.pop()
            elif count and event.key in (pygame.K_RIGHT, pygame.K_d):
                self.selected = (self.selected + 1) % count
            elif count and event.key in (pygame.K_LEFT, pygame.K_a):
                self.selected = (self.selected - 1) % count
            elif count and event.key in (pygame.K_DOWN, pygame.K_s):
                self.selected = min(count - 1, self.selected + COLUMNS)
            elif count and event.key in (pygame.K_UP, pygame.K_w):
                self.selected = max(0, self.selected - COLUMNS)
            elif count and event.key in (pygame.K_RETURN, pygame.K_KP_ENTER, pygame.K_SPACE):
                self.open(self.selected)
            elif event.key == pygame.K_e:
                self.edit(self.app.levels[self.selected].path if count else None)
            elif event.key == pygame.K_n:
                self.edit(None)
        elif event.type == pygame.MOUSEMOTION:
            for index, rect in enumerate(self.card_rects()):
                if rect.collidepoint(event.pos):
                    self.selected = index
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
            for index, rect in enumerate(self.card_rects()):
                if rect.collidepoint(event.pos):
                    self.selected = index
                    self.open(index)

    def draw(self, surface, alpha: float) -> None:
        self.app.backdrop.draw(surface)
        assets = self.app.assets
        width, height = surface.get_size()
        ui.text(surface, assets, "Choose a level", (width // 2, 36), 64, anchor="midtop", bold=True, shadow=True)
        if not self.app.levels:
            ui.text(surface, assets, "no levels found in levels/", (width // 2, height // 2), 32, anchor="center")
        rects, titles = self.layout()
        for world, position in titles:
            ui.text(surface, assets, WORLDS.get(world, f"World {world}"), position, 24, ui.INK, bold=True, shadow=True)
        for index, (entry, rect) in enumerate(zip(self.app.levels, rects)):
            self.draw_card(surface, index, entry, rect)
        stars = sum(self.app.progress.star_count(i) for i in self.app.level_ids)
        ui.text(surface, assets, f"{stars} of {3 * len(self.app.levels)} stars     Enter play     E edit     N new level     Esc back",
                (width // 2, height - 16), 24, anchor="midbottom")

    def draw_card(self, surface, index, entry, rect) -> None:
        assets = self.app.assets
        unlocked = self.playable(index)
        solved = self.app.progress.solved(entry.id)
        fill = (255, 248, 236) if unlocked else (214, 208, 204)
        ui.panel(surface, rect, fill, 245, ui.ACCENT if index == self.selected else ui.INK)
        if index == self.selected:
            pygame.draw.rect(surface, ui.ACCENT, rect.inflate(8, 8), 4, border_radius=16)
        small = rect.height < CARD[1]
        ui.text(surface, assets, str(index + 1), (rect.left + 12, rect.top + 8), 34 if small else 56,
                ui.INK if unlocked else ui.MUTED, bold=True)
        name = entry.level.name if entry.level is not None else entry.id
        if not small:
            ui.text(surface, assets, name[:22], (rect.left + 16, rect.top + 68), 26, ui.INK if unlocked else ui.MUTED)
        if entry.level is None:
            status, colour = "broken file", ui.BAD
        elif not unlocked:
            status, colour = "locked", ui.MUTED
            self.draw_lock(surface, rect)
        elif solved:
            best = ui.format_ticks(self.app.progress.best_ticks[entry.id], TICK)
            status, colour = (best if small else f"best {best}"), ui.GOOD
        else:
            status, colour = "not solved yet", ui.INK
        ui.text(surface, assets, status, (rect.left + 14, rect.bottom - 10), 20 if small else 24, colour,
                anchor="bottomleft")
        if unlocked:
            self.draw_stars(surface, rect, self.app.progress.stars.get(entry.id, frozenset()), small)

    @staticmethod
    def draw_stars(surface, rect, earned, small: bool) -> None:
        """Three stars at the card's top right: filled when earned (won, under par, within the arc budget)."""
        radius = 8 if small else 11
        for k, name in enumerate(reversed(STARS)):
            centre = (rect.right - 14 - radius - k * (2 * radius + 6), rect.top + 14 + radius)
            points = [
                (centre[0] + (radius if j % 2 == 0 else radius * 0.45) * math.sin(j * math.pi / 5),
                 centre[1] - (radius if j % 2 == 0 else radius * 0.45) * math.cos(j * math.pi / 5))
                for j in range(10)
            ]
            if name in earned:
                pygame.draw.polygon(surface, ui.ACCENT, points)
            pygame.draw.polygon(surface, ui.INK, points, 2)

    @staticmethod
    def draw_lock(surface, rect) -> None:
        body = pygame.Rect(0, 0, 34, 26)
        body.topright = (rect.right - 18, rect.top + 30)
        pygame.draw.circle(surface, ui.MUTED, (body.centerx, body.top), 11, 5)
        pygame.draw.rect(surface, ui.MUTED, body, border_radius=5)
