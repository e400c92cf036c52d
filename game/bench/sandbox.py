"""``python -m game.bench sandbox [--quick] [--frames N] [--out DIR]``: the sandbox's frame time.

Hair of 10, 100 and 300 strands of 10 arcs on a head that keeps moving (its
keyframed motion replayed whenever it ends), in the real sandbox scene drawn
with the dummy video driver: per frame, the update (one tick: pymunk
substeps and one batched strand step) and the draw (bodies, every strand as
a tapered strip). The goal: 100 strands within a 16 ms frame. A last row
shows the same 100 strands once the head has stopped and the hair sleeps.
Median times over the measured frames, in ms: wall time (the goal's), and
the process's processor time per frame, which other programs on a shared
machine disturb less. The last row is the 100 moving strands with contact on
(``Sandbox(contact=True)``, issue 15: the same goal).
"""

from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402

from . import report  # noqa: E402

COUNTS = (10, 100, 300)
GOAL_MS = 16.0


def _scene(count: int, contact: bool = False):
    import pygame

    from game.app.application import App
    from game.app.assets import Assets
    from game.app.sandbox.scene import SandboxScene
    from game.sim.sandbox.hairdo import hair_strokes
    from game.sim.sandbox.sandbox import Sandbox
    from game.sim.sandbox.strand import StrandSettings

    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.get_surface() or pygame.display.set_mode((1280, 720))
    app = App(Assets(audio=False).load_all(), [], (1280, 720), screen=screen)
    scene = app.reset(SandboxScene(app, os.devnull, Sandbox(contact=contact)))
    head = scene.sandbox.bodies[0]
    for points in hair_strokes(head.spec.position, head.spec.radius, count):
        scene.sandbox.add_stroke(points, StrandSettings(n_arcs=10))
    return app, scene, screen


def measure(count: int, frames: int, moving: bool = True, contact: bool = False) -> dict:
    """Median update, draw and frame times (ms) for ``count`` strands (``contact``: touching the scene's shapes)."""
    from game.sim.sandbox.bodies import HEAD_MOTION
    from game.sim.sandbox.sandbox import NO_INPUT, SandboxInput

    app, scene, screen = _scene(count, contact)
    sandbox = scene.sandbox
    period = int(HEAD_MOTION[1] * 60)
    if not moving:
        for _ in range(900):
            sandbox.step(NO_INPUT)
            if sandbox.bank.awake_count == 0:
                break
    updates, draws, cpus, awake = [], [], [], []
    for frame in report.progress(range(frames + 10), f"{count} strands"):
        tick_input = SandboxInput(play_motion=moving and frame % period == 0)
        update, draw, cpu = report.time_frame(lambda: sandbox.step(tick_input), lambda: scene.draw(screen, 0.0))
        if frame >= 10:
            updates.append(update)
            draws.append(draw)
            cpus.append(cpu)
            awake.append(sandbox.bank.stepped)
    update, draw = 1e3 * float(np.median(updates)), 1e3 * float(np.median(draws))
    frame_ms = 1e3 * float(np.median(np.add(updates, draws)))
    return {"strands": count, "head": ("moving" if moving else "still") + (", contact" if contact else ""),
            "awake": int(np.median(awake)),
            "update_ms": update, "draw_ms": draw, "frame_ms": frame_ms, "cpu_ms": 1e3 * float(np.median(cpus)),
            "within": frame_ms <= GOAL_MS}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench sandbox", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 strands, 20 frames (smoke test)")
    parser.add_argument("--frames", type=int, default=240, help="frames measured per row")
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="output folder (unused: no plot)")
    args = parser.parse_args(argv)
    if args.frames < 1:
        print("error: --frames must be at least 1", file=sys.stderr)
        return 2
    rows = []
    plan = [(10, True, False), (10, True, True)] if args.quick else (
        [(c, True, False) for c in COUNTS] + [(100, False, False), (100, True, True)]
    )
    frames = 20 if args.quick else args.frames
    for count, moving, contact in plan:
        r = measure(count, frames, moving, contact)
        rows.append((r["strands"], r["head"], r["awake"], r["update_ms"], r["draw_ms"], r["frame_ms"], r["cpu_ms"],
                     "yes" if r["within"] else "no"))
    report.print_table(("strands", "head", "awake", "update ms", "draw ms", "frame ms", "frame cpu ms",
                        f"<= {GOAL_MS:.0f} ms"), rows)
    return 0
