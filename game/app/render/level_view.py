"""Drawing a level: the static layer (backdrop, blocks, goal zone) cached per camera,
and the moving pieces (anchors, character) drawn each frame.

Blocks are filled with the stone tile, clipped to their polygon, outlined,
and get grass along every edge that faces up. The static layer is one
opaque surface rebuilt only when the camera changes (resize, fullscreen),
so a frame starts with a single blit.
"""

from __future__ import annotations

import math

import numpy as np
import pygame

from ..camera import Camera
from . import ui

GOAL_FILL = (255, 212, 72, 70)
GOAL_EDGE = (230, 170, 40)
GRASS = (110, 196, 92)
GRASS_DARK = (70, 150, 70)
SHADOW = (60, 80, 60)


class LevelLayer:
    """The cached static picture of one level for one camera."""

    def __init__(self, assets, backdrop, level) -> None:
        self.assets = assets
        self.backdrop = backdrop
        self.level = level
        self._key = None
        self._surface: pygame.Surface | None = None

    def surface(self, camera: Camera) -> pygame.Surface:
        key = (camera.world_rect, camera.screen_size, camera.margin)
        if key != self._key:
            self._surface = self._build(camera)
            self._key = key
        return self._surface

    def draw(self, target: pygame.Surface, camera: Camera) -> None:
        target.blit(self.surface(camera), (0, 0))

    def _build(self, camera: Camera) -> pygame.Surface:
        surface = self.backdrop.surface(camera.screen_size).copy()
        # the level's own bounds: the camera may frame more while a rope flies past them
        x0, y0, x1, y1 = self.level.bounds
        corners = camera.to_screen(np.array([[x0, y1], [x1, y0]]))
        frame = pygame.Rect(int(corners[0, 0]), int(corners[0, 1]),
                            int(corners[1, 0] - corners[0, 0]), int(corners[1, 1] - corners[0, 1]))
        pygame.draw.rect(surface, (255, 255, 255), frame, 2, border_radius=6)
        self._draw_goal_zone(surface, camera)
        for block in self.level.blocks:
            draw_block(surface, self.assets, camera, np.asarray(block.vertices, dtype=float))
        return surface

    def _draw_goal_zone(self, surface, camera: Camera) -> None:
        goal = self.level.goal
        a = camera.to_screen(np.array([goal.min[0], goal.max[1]]))
        b = camera.to_screen(np.array([goal.max[0], goal.min[1]]))
        rect = pygame.Rect(int(a[0]), int(a[1]), max(1, int(b[0] - a[0])), max(1, int(b[1] - a[1])))
        zone = pygame.Surface(rect.size, pygame.SRCALPHA)
        zone.fill(GOAL_FILL)
        surface.blit(zone, rect)
        pygame.draw.rect(surface, GOAL_EDGE, rect, 2, border_radius=4)
        height = max(24, int(min(rect.height, camera.length(96))))
        flag = self.assets.image("goal", (int(height * 56 / 96), height))
        surface.blit(flag, flag.get_rect(midbottom=(rect.centerx, rect.bottom)))


def draw_block(surface: pygame.Surface, assets, camera: Camera, vertices: np.ndarray) -> None:
    """One block (convex polygon, world vertices (k, 2)) textured, outlined, grass on top edges."""
    points = camera.to_screen(vertices)
    left, top = np.floor(points.min(axis=0)).astype(int)
    right, bottom = np.ceil(points.max(axis=0)).astype(int)
    size = (max(1, right - left), max(1, bottom - top))
    tile_size = max(8, int(round(camera.length(64))))
    tile = assets.image("block", (tile_size, tile_size))
    texture = pygame.Surface(size, pygame.SRCALPHA)
    for x in range(0, size[0], tile_size):
        for y in range(0, size[1], tile_size):
            texture.blit(tile, (x, y))
    mask = pygame.Surface(size, pygame.SRCALPHA)
    mask.fill((0, 0, 0, 0))
    local = (points - (left, top)).tolist()
    pygame.draw.polygon(mask, (255, 255, 255, 255), local)
    texture.blit(mask, (0, 0), special_flags=pygame.BLEND_RGBA_MULT)
    surface.blit(texture, (left, top))
    pygame.draw.polygon(surface, ui.INK, points.tolist(), 3)
    centre = vertices.mean(axis=0)
    thickness = max(3.0, camera.length(10))
    for i in range(len(vertices)):
        a, b = vertices[i], vertices[(i + 1) % len(vertices)]
        edge = b - a
        length = math.hypot(*edge)
        if length == 0.0:
            continue
        normal = np.array([edge[1], -edge[0]]) / length
        if normal @ (a - centre) < 0:
            normal = -normal
        if normal[1] < 0.6:
            continue
        sa, sb = camera.to_screen(np.array([a, b]))
        down = np.array([0.0, thickness])
        band = [sa - (0, 2), sb - (0, 2), sb + down, sa + down]
        pygame.draw.polygon(surface, GRASS_DARK, [tuple(p) for p in band])
        pygame.draw.polygon(surface, GRASS, [tuple(p) for p in (sa - (0, 2), sb - (0, 2), sb + down * 0.55, sa + down * 0.55)])
        pygame.draw.line(surface, ui.INK, sa - (0, 2), sb - (0, 2), 2)


def draw_anchor(surface, assets, camera: Camera, position) -> None:
    """The ring a rope starts from, centred on ``position`` (world)."""
    size = max(12, int(camera.length(36)))
    image = assets.image("anchor", (size, size))
    surface.blit(image, image.get_rect(center=camera.point(position)))


def draw_character(surface, assets, camera: Camera, centre, size, facing: int, standing: bool = True) -> None:
    """The climber: its sprite over the box ``size`` (world w, h) centred at ``centre``, feet on the box's
    bottom, with a shadow under the feet while ``standing``."""
    height = camera.length(size[1] * 1.3)
    width = height * 64.0 / 72.0
    image = assets.image("character", (int(width), int(height)))
    if facing < 0:
        image = pygame.transform.flip(image, True, False)
    bottom = camera.point((centre[0], centre[1] - size[1] / 2.0))
    if standing:
        shadow = pygame.Rect(0, 0, int(width * 0.62), max(2, int(height * 0.1)))
        shadow.center = bottom
        pygame.draw.ellipse(surface, SHADOW, shadow)
    surface.blit(image, image.get_rect(midbottom=(bottom[0], bottom[1] + int(height * 4 / 72))))
