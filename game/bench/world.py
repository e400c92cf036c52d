"""``python -m game.bench world``: ticks per second of the world with 0, 1 and 20 ropes.

Cases (each a level built here, stepped headless):

- ``no rope``: the character walks on its block; the rope code must not run
  at all (the table counts the rope steps: 0);
- ``1 rope, held``: a looped rope held by the character, walked, released,
  swinging;
- ``20 ropes, moving``: 20 ropes on anchors shaken kinematically (all awake);
- ``20 ropes, resting``: the same ropes on still anchors (they may sleep).

Columns: ticks per second (one tick = 1/60 s of game time, 4 substeps), the
median time of a tick, the share of it spent in the solver's rope steps, and
the rope-steps taken per tick (ropes x substeps; sleeping ropes take none).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from game.bench import report
from game.sim import rope as rope_module
from game.sim.input import Stroke, TickInput
from game.sim.level import level_from_dict
from game.sim.strokes import looped_stroke
from game.sim.world import World


def _level(n_anchors: int, moving: bool) -> dict:
    anchors = []
    for i in range(n_anchors):
        motion = {"amplitude": [12.0, 6.0], "period": 0.8 + 0.05 * i, "phase": 0.3 * i} if moving else None
        anchors.append({"position": [100.0 + 50.0 * i, 600.0], "angle": -math.pi / 2, "motion": motion})
    return {
        "format": "springline-level",
        "version": "1.0",
        "name": "bench",
        "gravity": [0.0, -900.0],
        "bounds": [0.0, 0.0, 1280.0, 720.0],
        "arcs": {"min": 1, "max": 20, "default": 8},
        "rope": {"rho_s": 0.0005, "margin": 1.5, "bound": "exact", "damping": 0.02, "max_length": None},
        "blocks": [{"shape": "box", "center": [1050.0, 150.0], "size": [300.0, 40.0], "angle": 0.0}],
        "anchors": anchors,
        "character": {"start": [1050.0, 191.0]},
        "goal": {"min": [50.0, 100.0], "max": [200.0, 200.0]},
        "par_time": None,
    }


def _hanging_stroke(x: float, y: float) -> Stroke:
    s = np.linspace(0.0, 1.0, 60)
    return Stroke(tuple((x + 15.0 * math.sin(3.0 * math.pi * t), y - 180.0 * t) for t in s), 8)


def _world(case: str) -> tuple[World, list[TickInput]]:
    if case == "no rope":
        world = World(level_from_dict(_level(1, False)))
        inputs = [TickInput(held=frozenset({"left" if (t // 60) % 2 else "right"})) for t in range(10_000)]
        return world, inputs
    if case == "1 rope, held":
        data = _level(1, False)
        data["anchors"][0].update(position=[800.0, 450.0], angle=None)
        world = World(level_from_dict(data))
        event = world.add_stroke(looped_stroke((800.0, 450.0), world.hand, 2, 45.0, n_arcs=12))
        if event.kind != "rope_made":
            raise SystemExit(f"bench rope refused: {event.detail}")
        inputs = [TickInput(held=frozenset({"right"})) if t < 40 else TickInput() for t in range(10_000)]
        inputs[60] = TickInput(pressed=frozenset({"action"}))
        return world, inputs
    moving = case == "20 ropes, moving"
    world = World(level_from_dict(_level(20, moving)))
    for i in range(20):
        event = world.add_stroke(_hanging_stroke(100.0 + 50.0 * i, 600.0))
        if event.kind != "rope_made":
            raise SystemExit(f"bench rope refused: {event.detail}")
    return world, [TickInput()] * 10_000


class _RopeClock:
    """Times every batched rope step the world makes and counts the rope-steps in them."""

    def __init__(self):
        self.seconds = 0.0
        self.rope_steps = 0
        self._step = rope_module._step_group

    def __enter__(self):
        def timed(members, h):
            start = time.perf_counter()
            self._step(members, h)
            self.seconds += time.perf_counter() - start
            self.rope_steps += len(members)

        rope_module._step_group = timed
        return self

    def __exit__(self, *exc):
        rope_module._step_group = self._step


def measure(case: str, ticks: int) -> dict:
    world, inputs = _world(case)
    for t in range(10):
        world.step(inputs[t])
    with _RopeClock() as clock:
        times = []
        for t in range(10, 10 + ticks):
            start = time.perf_counter()
            world.step(inputs[t])
            times.append(time.perf_counter() - start)
    total = sum(times)
    return {
        "case": case,
        "ropes": len(world.ropes),
        "ticks/s": ticks / total,
        "median ms/tick": 1e3 * float(np.median(times)),
        "rope share": clock.seconds / total,
        "rope-steps/tick": clock.rope_steps / ticks,
    }


CASES = ("no rope", "1 rope, held", "20 ropes, moving", "20 ropes, resting")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench world", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="a few ticks only (smoke test)")
    parser.add_argument("--ticks", type=int, default=600, help="ticks measured per case")
    args = parser.parse_args(argv)
    ticks = 20 if args.quick else args.ticks
    rows = [measure(case, ticks) for case in report.progress(CASES, "world")]
    headers = list(rows[0])
    report.print_table(headers, [[row[h] for h in headers] for row in rows])
    plt = report.pyplot()
    if plt is not None:
        figure, axis = plt.subplots(figsize=(6, 3))
        axis.barh([r["case"] for r in rows], [r["ticks/s"] for r in rows])
        axis.axvline(60.0, color="k", linestyle=":", label="real time (60 ticks/s)")
        axis.set_xscale("log")
        axis.set_xlabel("ticks per second")
        axis.legend()
        report.save_figure(figure, args.out, "world.png")
    return 0
