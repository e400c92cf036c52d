"""``python -m game.bench frame``: frame time of the game (update + draw), dummy video driver, 1280x720.

Cases, each a play scene driven through :meth:`App.frame`'s parts exactly
as a 60 fps frame runs them (one world tick, then drawing):

- ``typical``: level 1 replayed from its solution in ``tests/replays/``
  (drawing the rope, walking, the pull, the flight, the win), again and
  again from a fresh world; without a replay, a looped rope drawn from the
  anchor to the hand, walked, released. Its stroke is played as a player
  gives it: released into the preview (fitted by the app's worker process
  while the frames go on, :mod:`game.app.background_fit`), then confirmed;
  every attempt starts with no fit remembered, as a redrawn stroke would;
- ``20 ropes``: level 1 with 20 extra anchors along the top, each with a
  hanging wavy rope, all swinging (anchors shaken kinematically);
- ``100 ropes``: the same with as many anchors as a level may have
  (:data:`~game.sim.level.MAX_ANCHORS`, level 1's own among them), a rope on
  each: the brief's "hundreds of ropes at 60 frames per second" at a
  level's limit.

Columns: median and 99th-percentile frame time (update + draw, wall
clock), the medians of update (world tick + view capture) and draw alone,
and the median and 99th percentile of the CPU time of a frame (this thread
only: the wall clock also counts the time the process was not running at
all, which on a shared or virtual machine puts stalls of 10 to 100 ms into
a few frames of any loop, game or not). Goals (issue 14): median <= 3 ms
for the typical case, <= 6 ms for 20 ropes; p99 <= 8 ms for the typical case;
a 60 fps frame has 16.7 ms in all.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pygame  # noqa: E402

from game.bench import report  # noqa: E402

SIZE = (1280, 720)
CASES = ("typical", "20 ropes", "100 ropes")
#: rope cases: (anchors added to level 1, whether its own anchors get a rope too)
ROPE_CASES = {"20 ropes": (20, False), "100 ropes": (None, True)}


def _app(screen, data_dir: Path, levels):
    from game.app.application import App
    from game.app.assets import Assets

    return App(Assets(audio=False).load_all(), levels, SIZE, screen=screen, progress_path=data_dir / "p.json",
               background_fits=True)


def _with_anchors(level, count: int):
    """``level`` with ``count`` moving anchors added in a row near its top."""
    from game.sim.level import Anchor, AnchorMotion

    x0, y0, x1, y1 = level.bounds
    extra = tuple(
        Anchor(position=(x0 + (x1 - x0) * (i + 0.5) / count, y1 - 40.0), angle=-math.pi / 2,
               motion=AnchorMotion(amplitude=(14.0, 6.0), period=0.9 + 0.04 * i, phase=0.4 * i))
        for i in range(count)
    )
    return level.with_changes(anchors=level.anchors + extra, max_arcs=max(level.max_arcs, 8))


def _solution_inputs(entry):
    """The tick inputs of the level's solution replay, or None when there is none."""
    from game.sim.replay import solution_replays

    replays, problems = solution_replays(entry.path.name)
    for problem in problems:
        print(f"replay skipped: {problem}", file=sys.stderr)
    if not replays:
        return None
    at = replays[0].tick_inputs()
    return [at(t) for t in range(replays[0].ticks)]


def _scripted_inputs(scene):
    from game.sim.input import TickInput
    from game.sim.strokes import looped_stroke

    anchor = scene.world.anchor_point(0)
    stroke = looped_stroke(anchor, scene.world.hand, 1, 50.0, n_arcs=scene.level.default_arcs)
    inputs = [TickInput(strokes=(stroke,))]
    inputs += [TickInput(held=frozenset({"right"}))] * 40 + [TickInput()] * 20
    inputs += [TickInput(pressed=frozenset({"action"}))] + [TickInput()] * 40
    inputs += [TickInput(pressed=frozenset({"action"}))]
    return inputs + [TickInput()] * 120


def _scene(app, case: str):
    from dataclasses import replace

    from game.app.scenes.play import PlayScene
    from game.sim.input import Stroke, TickInput

    if case == "typical":
        scene = app.reset(PlayScene(app, 0))
        return scene, _solution_inputs(app.levels[0])
    from game.sim.level import MAX_ANCHORS

    added, own = ROPE_CASES[case]
    entry = app.levels[0]
    added = MAX_ANCHORS - len(entry.level.anchors) if added is None else added
    app.levels[0] = replace(entry, level=_with_anchors(entry.level, added))
    scene = app.reset(PlayScene(app, 0))
    app.levels[0] = entry
    strokes = []
    for index in range(0 if own else len(entry.level.anchors), len(scene.level.anchors)):
        x, y = scene.world.anchor_point(index)
        s = np.linspace(0.0, 1.0, 60)
        points = tuple((x + 14.0 * math.sin(3.0 * math.pi * t), y - 150.0 * t) for t in s)
        strokes.append(Stroke(points, 8))
    return scene, [TickInput(strokes=tuple(strokes))]


#: frames a stroke waits in its preview for the worker's fit, at most
PREVIEW_WAIT = 120


def _as_played(scene, inputs):
    """The tick inputs as a player gives them: each stroke drawn, previewed until fitted, then confirmed."""
    from dataclasses import replace

    from game.sim.input import NO_INPUT

    for tick_input in inputs:
        if not tick_input.strokes:
            yield tick_input
            continue
        strokes = []
        for stroke in tick_input.strokes:
            draft = scene.draft
            draft.begin(stroke.points[0])
            # the replay's points exactly, so that the attempt stays the recorded
            # one (the draft's spacing filter would thin a scripted stroke)
            draft.points = [(float(x), float(y)) for x, y in stroke.points]
            draft.finish()
            if stroke.n_arcs is not None:
                draft.change_arcs(stroke.n_arcs - draft.n_arcs)
            for _ in range(PREVIEW_WAIT):
                preview = draft.preview
                if preview is None or not preview.pending:
                    break
                yield NO_INPUT
            confirmed = draft.confirm()
            strokes.append(stroke if confirmed is None else confirmed)
        yield replace(tick_input, strokes=tuple(strokes))


def _frames(app, scene, inputs, repeat: bool):
    """Tick inputs frame after frame.

    With ``repeat`` (the typical case) the attempt is played as a player
    plays it (:func:`_as_played`), again and again from a fresh world;
    without, the inputs are given once as they are (20 strokes in one tick
    is no player's input), then nothing.
    """
    from game.sim import fit_memory
    from game.sim.input import NO_INPUT

    while True:
        fit_memory.forget()
        yield from (_as_played(scene, inputs) if repeat else inputs)
        if not repeat:
            break
        # the attempt is over: play it again from a fresh world, as a retry does
        app.reset(scene)
        scene.restart()
    while True:
        yield NO_INPUT


def measure(case: str, frames: int, screen, levels) -> dict:
    """Frame times of ``case`` over ``frames`` frames (after a short warm-up)."""
    with tempfile.TemporaryDirectory() as data:
        app = _app(screen, Path(data), levels)
        try:
            scene, inputs = _scene(app, case)
            if inputs is None:
                inputs = _scripted_inputs(scene)
            update, draw, cpu = [], [], []
            source = _frames(app, scene, inputs, repeat=case == "typical")
            for index in range(frames + 10):
                tick_input = next(source)
                times = report.time_frame(lambda: scene.step_with(tick_input), lambda: app.draw(screen, 0.5))
                if index >= 10:
                    update.append(times[0])
                    draw.append(times[1])
                    cpu.append(times[2])
        finally:
            app.fits.close()
        total = 1e3 * (np.array(update) + np.array(draw))
        return {
            "case": case,
            "ropes": len(scene.world.ropes),
            "frames": frames,
            "median ms": float(np.median(total)),
            "p99 ms": float(np.percentile(total, 99)),
            "update median ms": 1e3 * float(np.median(update)),
            "draw median ms": 1e3 * float(np.median(draw)),
            "cpu median ms": 1e3 * float(np.median(cpu)),
            "cpu p99 ms": 1e3 * float(np.percentile(cpu, 99)),
            "_total": total,
        }


def main(argv: list[str]) -> int:
    from game.app.application import load_entries

    parser = argparse.ArgumentParser(prog="python -m game.bench frame", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="a few frames only (smoke test)")
    parser.add_argument("--frames", type=int, default=600, help="frames measured per case")
    parser.add_argument("--levels", type=Path, default=None, help="levels folder (default: levels/)")
    args = parser.parse_args(argv)
    levels = [e for e in load_entries(args.levels) if e.level is not None]
    if not levels:
        print("error: no playable level in levels/", file=sys.stderr)
        return 2
    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode(SIZE)
    frames = 30 if args.quick else args.frames
    rows = [measure(case, frames, screen, levels) for case in report.progress(CASES, "frame")]
    headers = [h for h in rows[0] if not h.startswith("_")]
    report.print_table(headers, [[row[h] for h in headers] for row in rows])
    plt = report.pyplot()
    if plt is not None:
        figure, axis = plt.subplots(figsize=(6, 3))
        for row in rows:
            axis.plot(np.sort(row["_total"]), np.linspace(0, 1, len(row["_total"])), label=row["case"])
        axis.axvline(3.0, color="k", linestyle=":", label="goal: median 3 ms (typical)")
        axis.axvline(6.0, color="k", linestyle="-.", label="goal: median 6 ms (20 ropes)")
        axis.axvline(8.0, color="k", linestyle="--", label="goal: p99 8 ms")
        axis.axvline(1e3 / 60.0, color="r", linestyle=":", label="60 fps: 16.7 ms")
        axis.set_xlabel("frame time, update + draw (ms)")
        axis.set_ylabel("fraction of frames")
        axis.legend()
        report.save_figure(figure, args.out, "frame.png")
    pygame.quit()
    return 0
