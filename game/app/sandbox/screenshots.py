"""Screenshots of the hair scene before, during and after a head motion, from real frames.

``python -m game.app.sandbox.screenshots [--out DIR]`` writes
``sandbox_before.png``, ``sandbox_during.png`` (the head mid-swing, rest
ghosts shown) and ``sandbox_after.png`` (the hair back in its drawn shapes)
into ``assets/screenshots/`` by default. Every frame goes through
:meth:`App.frame` with the dummy video driver, the same path as the game;
the strokes are fed as mouse events, the motion as the M key.
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import numpy as np  # noqa: E402
import pygame  # noqa: E402

from ..application import App  # noqa: E402
from ..assets import ASSET_DIR, Assets  # noqa: E402

FRAME = 1.0 / 60.0
SIZE = (1280, 720)
HAIR = 70
#: frames after the motion starts for the "during" picture (the first swing)
DURING = 40
#: frames after the motion starts for the "after" picture
AFTER = 900


def drag(app, scene, points) -> None:
    """A left-button stroke through world ``points``, a few points per frame."""
    screen = scene.camera.to_screen(np.asarray(points, dtype=float))
    pts = [tuple(int(round(v)) for v in p) for p in screen]
    events = [pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=pts[0], button=1)]
    events += [pygame.event.Event(pygame.MOUSEMOTION, pos=p, rel=(0, 0), buttons=(1, 0, 0)) for p in pts[1:]]
    events.append(pygame.event.Event(pygame.MOUSEBUTTONUP, pos=pts[-1], button=1))
    for start in range(0, len(events), 12):
        app.frame(events[start : start + 12], FRAME)


def key(app, k) -> None:
    app.frame([pygame.event.Event(pygame.KEYDOWN, key=k, mod=0, unicode="")], FRAME)


def decorate(app, scene) -> None:
    """A rope on each of the other bodies, drawn like a player would."""
    sandbox = scene.sandbox
    t = np.linspace(0.0, 1.0, 40)[:, None]
    for built in sandbox.bodies[1:]:
        x, y, _ = built.pose()
        spec = built.spec
        if spec.kind == "box":
            start = np.array((x + spec.size[0] / 2 + 2.0, y + spec.size[1] / 4))
            path = start + np.hstack((70.0 * t, 40.0 * np.sin(math.pi * t) - 20.0 * t))
        elif spec.kind == "pendulum":
            start = np.array((x, y - spec.radius - 2.0))
            path = start + np.hstack((25.0 * np.sin(2.0 * math.pi * t), -110.0 * t))
        else:
            start = np.array((x, y - spec.size[1] / 2 - 2.0))
            path = start + np.hstack((30.0 * np.sin(3.0 * t), -90.0 * t))
        drag(app, scene, path)


def take(out: Path) -> list[Path]:
    from game.sim.sandbox.hairdo import hair_strokes

    from .scene import HAIR_COUNT, SandboxScene

    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode(SIZE)
    app = App(Assets(audio=False).load_all(), [], SIZE, screen=screen)
    scene = app.reset(SandboxScene(app, out / ".sandbox-screenshot.json"))
    head = scene.sandbox.bodies[0]
    for points in hair_strokes(head.spec.position, head.spec.radius, HAIR)[:HAIR - HAIR_COUNT]:
        drag(app, scene, points)
    key(app, pygame.K_h)
    decorate(app, scene)
    for _ in range(240):  # the toasts fade, the hair settles
        app.frame([], FRAME)
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def save(name: str) -> None:
        path = out / name
        pygame.image.save(screen, str(path))
        written.append(path)

    save("sandbox_before.png")
    key(app, pygame.K_m)
    key(app, pygame.K_g)
    for _ in range(DURING - 2):
        app.frame([], FRAME)
    save("sandbox_during.png")
    key(app, pygame.K_g)
    for _ in range(AFTER - DURING - 1):
        app.frame([], FRAME)
    save("sandbox_after.png")
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.sandbox.screenshots", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ASSET_DIR / "screenshots")
    args = parser.parse_args(argv)
    for path in take(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
