"""Level select: a grid of cards, locked until the level before is solved, with best times."""

from __future__ import annotations

import pygame

from game.sim.level import TICK

from ..application import load_entries
from ..render import ui
from .base import Scene

COLUMNS = 4
CARD = (250, 150)
GAP = 24
MIN_CARD_HEIGHT = 60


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

    def card_rects(self) -> list[pygame.Rect]:
        count = len(self.app.levels)
        top = 150
        # cards shrink, and rows grow longer, until every level is on screen
        for columns in range(min(COLUMNS, max(1, count)), max(COLUMNS, count) + 1):
            rows = max(1, -(-count // columns))
            width = min(CARD[0], (self.size[0] - 40 - (columns - 1) * GAP) // columns)
            height = min(CARD[1], (self.size[1] - top - 50 - (rows - 1) * GAP) // rows)
            if height >= MIN_CARD_HEIGHT or width < 2 * MIN_CARD_HEIGHT:
                break
        left = (self.size[0] - (columns * width + (columns - 1) * GAP)) // 2
        return [
            pygame.Rect(left + (i % columns) * (width + GAP), top + (i // columns) * (height + GAP), width, height)
            for i in range(count)
        ]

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
        ui.text(surface, assets, "Choose a level", (width // 2, 50), 64, anchor="midtop", bold=True, shadow=True)
        if not self.app.levels:
            ui.text(surface, assets, "no levels found in levels/", (width // 2, height // 2), 32, anchor="center")
        for index, (entry, rect) in enumerate(zip(self.app.levels, self.card_rects())):
            self.draw_card(surface, index, entry, rect)
        solved = sum(self.app.progress.solved(i) for i in self.app.level_ids)
        ui.text(surface, assets, f"{solved} of {len(self.app.levels)} solved     Enter play     E edit     N new level     Esc back",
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
            status, colour = f"solved  best {best}", ui.GOOD
            flag = assets.image("goal", (28, 48))
            surface.blit(flag, flag.get_rect(topright=(rect.right - 14, rect.top + 12)))
        else:
            status, colour = "not solved yet", ui.INK
        ui.text(surface, assets, status, (rect.left + 14, rect.bottom - 10), 20 if small else 24, colour,
                anchor="bottomleft")

    @staticmethod
    def draw_lock(surface, rect) -> None:
        body = pygame.Rect(0, 0, 34, 26)
        body.topright = (rect.right - 18, rect.top + 30)
        pygame.draw.circle(surface, ui.MUTED, (body.centerx, body.top), 11, 5)
        pygame.draw.rect(surface, ui.MUTED, body, border_radius=5)
