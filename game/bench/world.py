"""``python -m game.bench world``: ticks per second of the world with 0, 1 and 20 ropes, and rope costs against a pymunk chain.

Cases of the first table (each a level built here, stepped headless):

- ``no rope``: the character walks on its block; the rope code must not run
  at all (the table counts the rope steps: 0);
- ``1 rope, held``: a looped rope held by the character, walked, released,
  swinging;
- ``20 ropes, moving``: 20 ropes on anchors shaken kinematically (all awake);
- ``20 ropes, resting``: the same ropes on still anchors (they may sleep).

Columns: ticks per second (one tick = 1/60 s of game time, 4 substeps), the
median time of a tick, the share of it spent in the solver's rope steps, and
the rope-steps taken per tick (ropes x substeps; sleeping ropes take none).

The second table (issue 14) puts the ropes beside what a pymunk game would
use instead: a chain rope of :data:`CHAIN_LINKS` small bodies joined by pivot
joints with damped rotary springs between neighbours, pinned at one end and
swinging, timed per ``space.step`` of one substep (1/240 s, the world's 20
solver iterations). Each row is a median over ``--rounds`` rounds, the chain
timed in every round beside the cases, in CPU time of this thread (a shared
machine's waits are not counted), and is printed as a ratio to one chain step:

- ``level 1, held rope, pull``: level 1 played from its solution replay; the
  ticks of its pull (phase ``pulled``: tip held, anchor still, no walking),
  ``World.step`` per substep, and the rope stepping alone (the solver's
  batched rope step, without the tip link) per rope-substep;
- ``20 wavy ropes, moving`` and ``20 looped ropes, moving``: the first
  table's shaken anchors with the same hanging wavy ropes, or with ropes of
  one full loop each; per rope-substep (all awake);
- ``20 looped shipped ropes, moving``: the same loops with the shipped
  levels' rope settings (``SHIPPED_ROPE``: stiffer, damped, with air drag), the
  ropes a player gets;
- ``100 wavy shipped ropes, moving``: 100 shaken anchors (a level's most)
  across the level's width, each with a wavy rope of the shipped settings: how
  the cost per rope falls when the engine's batch is large (the world's own
  work per rope is then what is left);
- ``20 ropes, asleep``: what 20 sleeping ropes add to a tick of the same
  level without ropes (nothing, ideally), and the rope-steps they take.

The third table (issue 15) is rope contact (``World(contact=True)``), median
CPU time of a tick: one rope on an anchor bobbing 40 px so that its lower end
dips onto a block, against the same without the block (the target: at most
2x) and without contact; and the 20 shaken ropes, no block near any, with
contact against without (the target: the same within the noise).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
import pymunk

from game.bench import report
from game.sim import rope_step as rope_step_module
from game.sim.input import Stroke, TickInput
from game.sim.level import DEFAULT_SUBSTEPS, SHIPPED_ROPE, TICK, level_from_dict
from game.sim.replay import default_replays_dir, find_level, load_replay
from game.sim.rules import PULLED
from game.sim.strokes import looped_stroke
from game.sim.world import World

#: bodies of the pymunk chain rope the ropes are compared with
CHAIN_LINKS = 30
#: the chain's links (px) and mass per px: a 180 px rope like the bench's hanging ones
CHAIN_LINK_LENGTH, CHAIN_RHO_S = 6.0, 0.0005
#: the chain's rotary springs: stiffness (mass px^2/s^2 per rad) and damping (mass px^2/s per rad)
CHAIN_STIFFNESS, CHAIN_DAMPING = 50.0, 0.05
#: the solution replay whose pull is timed
HELD_REPLAY = "01_first_swing.replay.json"


def _level(n_anchors: int, moving: bool) -> dict:
    anchors = []
    for i in range(n_anchors):
        motion = {"amplitude": [12.0, 6.0], "period": 0.8 + 0.05 * i, "phase": 0.3 * i} if moving else None
        # up to 20 a row 50 px apart; more across the level's width, in three staggered rows
        position = [100.0 + 50.0 * i, 600.0] if n_anchors <= 20 else [
            60.0 + 1160.0 * i / (n_anchors - 1), 600.0 - 30.0 * (i % 3)]
        anchors.append({"position": position, "angle": -math.pi / 2, "motion": motion})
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


def _looped_stroke(x: float, y: float) -> Stroke:
    # 20 px straight down along the clamp's arrow, then one loop (2 pi R > 160 px) down to 180 px below
    return looped_stroke((x, y), (x, y - 180.0), 1, 35.0, n_arcs=8, lead=20.0, lead_angle=-math.pi / 2)


def _ropes(count: int, moving: bool, stroke, with_ropes: bool = True, shipped: bool = False) -> World:
    """The ``count``-anchor level, anchors shaken or still, each with a rope drawn by ``stroke(x, y)`` (or none).

    ``shipped``: the ropes have the shipped levels' settings (:data:`SHIPPED_ROPE`)
    instead of the bench's soft, lightly damped ones.
    """
    data = _level(count, moving)
    if shipped:
        data["rope"].update(
            rho_s=SHIPPED_ROPE.rho_s, margin=SHIPPED_ROPE.margin, damping=SHIPPED_ROPE.damping, drag=SHIPPED_ROPE.drag
        )
    world = World(level_from_dict(data))
    for i in range(count if with_ropes else 0):
        event = world.add_stroke(stroke(*world.anchor_point(i)))
        if event.kind != "rope_made":
            raise SystemExit(f"bench rope refused: {event.detail}")
    return world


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
    return _ropes(20, case == "20 ropes, moving", _hanging_stroke), [TickInput()] * 10_000


class _RopeClock:
    """Times (by ``clock``) every rope-engine step the world makes and counts the rope-steps (awake ropes) in them."""

    def __init__(self, clock=time.perf_counter):
        self.seconds = 0.0
        self.rope_steps = 0
        self._clock = clock
        self._step = rope_step_module.engine.step

    def __enter__(self):
        def timed(*args, **kwargs):
            start = self._clock()
            done = self._step(*args, **kwargs)
            self.seconds += self._clock() - start
            self.rope_steps += done.stepped
            return done

        rope_step_module.engine.step = timed
        return self

    def __exit__(self, *exc):
        rope_step_module.engine.step = self._step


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


# ------------------------------------------------------- against a pymunk chain
def chain_space() -> pymunk.Space:
    """The pymunk chain rope (see the module docstring), pinned at the origin, let go 45 degrees from hanging."""
    space = pymunk.Space(threaded=False)
    space.gravity = (0.0, -900.0)
    space.iterations = 20  # as the world's space
    mass = CHAIN_RHO_S * CHAIN_LINK_LENGTH
    half = 0.5 * CHAIN_LINK_LENGTH
    moment = pymunk.moment_for_segment(mass, (-half, 0.0), (half, 0.0), 1.0)
    direction = np.array((math.cos(-math.pi / 4), math.sin(-math.pi / 4)))
    previous = space.static_body
    for i in range(CHAIN_LINKS):
        body = pymunk.Body(mass, moment)
        body.position = tuple((i + 0.5) * CHAIN_LINK_LENGTH * direction)
        body.angle = -math.pi / 4
        joint = pymunk.PivotJoint(previous, body, tuple(i * CHAIN_LINK_LENGTH * direction))
        space.add(body, joint)
        if i > 0:
            space.add(pymunk.DampedRotarySpring(previous, body, 0.0, CHAIN_STIFFNESS, CHAIN_DAMPING))
        previous = body
    return space


def chain_step_seconds(steps: int) -> float:
    """CPU seconds of one ``space.step`` of one substep of the chain: median of 10-step blocks, after a warm-up."""
    space = chain_space()
    h = TICK / DEFAULT_SUBSTEPS
    for _ in range(60):
        space.step(h)
    blocks = []
    for _ in range(max(1, steps // 10)):
        start = time.thread_time()
        for _ in range(10):
            space.step(h)
        blocks.append((time.thread_time() - start) / 10)
    if not all(math.isfinite(v) for body in space.bodies for v in (*body.position, *body.velocity)):
        raise SystemExit("the pymunk chain blew up: its timing would mean nothing")
    return statistics.median(blocks)


def _snaps(events) -> int:
    return sum(event.kind == "rope_snapped" for event in events)


def held_pull_seconds() -> tuple[float, float, float, int]:
    """Level 1's pull from its solution replay.

    Returns CPU seconds of ``World.step`` per substep and of the rope
    stepping per rope-substep, the rope-steps per pull tick, and the ropes
    that snapped during the pull.
    """
    replay = load_replay(default_replays_dir() / HELD_REPLAY)
    world = World(find_level(replay), seed=replay.seed)
    input_at = replay.tick_inputs()
    total, rope_seconds, ticks, substeps, rope_steps, snaps = 0.0, 0.0, 0, 0, 0, 0
    with _RopeClock(time.thread_time) as clock:
        for tick in range(replay.ticks):
            steps_before, rope_before = clock.rope_steps, clock.seconds
            start = time.thread_time()
            events = world.step(input_at(tick))
            elapsed = time.thread_time() - start
            if world.phase == PULLED:
                total += elapsed
                ticks += 1
                substeps += world.substeps
                rope_seconds += clock.seconds - rope_before
                rope_steps += clock.rope_steps - steps_before
                snaps += _snaps(events)
    if not substeps or not rope_steps:
        raise SystemExit(f"{HELD_REPLAY} has no pull with a rope stepped to time")
    return total / substeps, rope_seconds / rope_steps, rope_steps / ticks, snaps


def ropes_seconds(count: int, stroke, ticks: int, shipped: bool = False) -> tuple[float, float, float, int]:
    """``count`` ropes on shaken anchors: CPU seconds of ``World.step`` and of the rope stepping per rope-substep, rope-steps per tick, snaps."""
    world = _ropes(count, True, stroke, shipped=shipped)
    for _ in range(10):
        world.step()
    snaps = 0
    with _RopeClock(time.thread_time) as clock:
        start = time.thread_time()
        for _ in range(ticks):
            snaps += _snaps(world.step())
        total = time.thread_time() - start
    if not clock.rope_steps:
        raise SystemExit("the shaken ropes took no steps")
    return total / clock.rope_steps, clock.seconds / clock.rope_steps, clock.rope_steps / ticks, snaps


def asleep_seconds(ticks: int) -> tuple[float, float]:
    """CPU seconds 20 sleeping ropes add to a median tick of their level without ropes, and the rope-steps they take per tick."""
    medians, steps = [], 0
    for with_ropes in (True, False):
        world = _ropes(20, False, _hanging_stroke, with_ropes)
        # resting in their drawn shapes, the ropes fall asleep after SLEEP_SUBSTEPS
        for _ in range(rope_step_module.engine.DEFAULT_SETTINGS.sleep_steps // world.substeps + 10):
            world.step()
        times = []
        with _RopeClock(time.thread_time) as clock:
            for _ in range(ticks):
                start = time.thread_time()
                world.step()
                times.append(time.thread_time() - start)
        steps += clock.rope_steps
        medians.append(statistics.median(times))
    return medians[0] - medians[1], steps / ticks


def against_chain(rounds: int, ticks: int) -> list[list]:
    """Rows of the second table: each case's median cost over ``rounds``, in us and in chain steps."""
    samples: dict[str, list[float]] = {}

    def keep(name: str, value: float) -> None:
        samples.setdefault(name, []).append(value)

    for _ in report.progress(range(rounds), "world vs chain"):
        keep("chain", chain_step_seconds(10 * ticks))
        for name, value in zip(("world", "rope", "steps", "snaps"), held_pull_seconds()):
            keep(f"held {name}", value)
        for label, count, stroke, shipped in (
            ("wavy", 20, _hanging_stroke, False), ("looped", 20, _looped_stroke, False),
            ("shipped", 20, _looped_stroke, True), ("hundred", 100, _hanging_stroke, True),
        ):
            # the same rope-substeps in every case: a fifth of the ticks for five times the ropes
            steps = ropes_seconds(count, stroke, max(10, ticks * 20 // count), shipped)
            for name, value in zip(("world", "rope", "steps", "snaps"), steps):
                keep(f"{label} {name}", value)
        extra, steps = asleep_seconds(ticks)
        keep("asleep world", extra)
        keep("asleep steps", steps)
        keep("asleep snaps", 0)
    median = {name: statistics.median(values) for name, values in samples.items()}
    chain = median["chain"]
    rows = [["pymunk 30-body chain", "space.step (1 substep)", 1e6 * chain, 1.0, "-", "-"]]
    cases = [
        ("level 1, held rope, pull", "held", "substep", "rope-substep"),
        ("20 wavy ropes, moving", "wavy", "rope-substep", "rope-substep"),
        ("20 looped ropes, moving", "looped", "rope-substep", "rope-substep"),
        ("20 looped shipped ropes, moving", "shipped", "rope-substep", "rope-substep"),
        ("100 wavy shipped ropes, moving", "hundred", "rope-substep", "rope-substep"),
    ]
    for title, key, world_unit, rope_unit in cases:
        for part, name, unit in (("world", "World.step", world_unit), ("rope", "rope stepping", rope_unit)):
            value = median[f"{key} {part}"]
            rows.append([f"{title}: {name}", unit, 1e6 * value, value / chain, median[f"{key} steps"],
                         median[f"{key} snaps"]])
    rows.append(["20 ropes, asleep: added to a tick", "tick", 1e6 * median["asleep world"],
                 median["asleep world"] / chain, median["asleep steps"], 0])
    return rows


# ------------------------------------------------------------------ contact
def _bobbing_level(block: bool) -> dict:
    """One anchor bobbing 40 px over a 120 px block (or none) that its hanging rope's lower end dips onto."""
    data = _level(1, False)
    data["anchors"][0].update(position=[300.0, 620.0], motion={"amplitude": [0.0, 40.0], "period": 1.0, "phase": 0.0})
    if block:
        data["blocks"].append({"shape": "box", "center": [300.0, 400.0], "size": [120.0, 40.0], "angle": 0.0})
    return data


def _median_tick(world: World, ticks: int) -> float:
    for _ in range(10):
        world.step()
    times = []
    for _ in range(ticks):
        start = time.thread_time()
        world.step()
        times.append(time.thread_time() - start)
    return statistics.median(times)


def contact_rows(ticks: int, rounds: int = 3) -> list[list]:
    """Rows of the contact table (issue 15): median CPU ms of a tick, and each case against its reference."""
    def bobbing(block: bool, on: bool) -> World:
        world = World(level_from_dict(_bobbing_level(block)), contact=on)
        if world.add_stroke(_hanging_stroke(*world.anchor_point(0))).kind != "rope_made":
            raise SystemExit("bench rope refused")
        return world

    def twenty(on: bool) -> World:
        world = World(level_from_dict(_level(20, True)), contact=on)
        for i in range(20):
            world.add_stroke(_hanging_stroke(*world.anchor_point(i)))
        return world

    makers = {
        "on block": lambda: bobbing(True, True), "no block": lambda: bobbing(False, True),
        "block off": lambda: bobbing(True, False), "far on": lambda: twenty(True), "far off": lambda: twenty(False),
    }
    # the cases interleaved over rounds, each its fastest round: a shared machine's load falls on all alike
    best: dict[str, float] = {}
    for _ in range(rounds):
        for name, make in makers.items():
            best[name] = min(best.get(name, math.inf), _median_tick(make(), ticks))
    on_block, no_block, block_off, far_on, far_off = (best[name] for name in makers)
    return [
        ["1 rope bobbing onto a block, contact", 1e3 * on_block, on_block / no_block, "the same without the block"],
        ["1 rope bobbing, no block, contact", 1e3 * no_block, 1.0, "-"],
        ["1 rope bobbing onto a block, no contact", 1e3 * block_off, block_off / no_block, "the same without the block"],
        ["20 ropes moving, no block near, contact", 1e3 * far_on, far_on / far_off, "the same without contact"],
        ["20 ropes moving, no block near, no contact", 1e3 * far_off, 1.0, "-"],
    ]


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench world", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="a few ticks only (smoke test)")
    parser.add_argument("--ticks", type=int, default=600, help="ticks measured per case")
    parser.add_argument("--rounds", type=int, default=3, help="rounds of the comparison with the pymunk chain")
    parser.add_argument("--chain-ticks", type=int, default=60, help="ticks per 20-rope case and round of the comparison")
    args = parser.parse_args(argv)
    ticks = 20 if args.quick else args.ticks
    rows = [measure(case, ticks) for case in report.progress(CASES, "world")]
    headers = list(rows[0])
    report.print_table(headers, [[row[h] for h in headers] for row in rows])
    print()
    chain_rows = against_chain(1 if args.quick else args.rounds, 5 if args.quick else args.chain_ticks)
    report.print_table(["case", "per", "CPU us", "x chain step", "rope-steps/tick", "snaps"], chain_rows)
    print()
    report.print_table(["case", "CPU ms/tick", "ratio", "against"], contact_rows(ticks, 1 if args.quick else args.rounds))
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
