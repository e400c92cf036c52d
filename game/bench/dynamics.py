"""``python -m game.bench dynamics``: work-precision of the integrators, cost per
rope-step alone and batched, beside a pymunk chain rope.

Ropes are game ropes: 300 px, an S-shaped stroke standing up from its clamp,
gravity (0, -900) px/s^2, rhoS = 5e-4, EI = 1.5 x the exact threshold
(``rest_rod``'s default).

Tables:

- work-precision: the rope pulled sideways by a third of its weight at the
  tip (its equilibrium under that load), let go at rest, undamped, clamp
  fixed; the errors at t = 1 s are the tip's distance (px) and the largest
  element angle ``max |l_i (kappa_i - kappa_ref,i)|`` (rad) from a reference
  run of the implicit midpoint at 1/8000 s; time per step is the mean CPU
  time of a step over the run (CPU, not wall: the machine is shared);
- cost per rope-step: wall and CPU time (CPU time is blind to other
  processes sharing the cores) of one step of the stable integrator at
  1/60 s for N = 10, 30, 50 alone (closed forms), 200 ropes of N = 10 batched
  (one :func:`game.solver.dynamics.engine.step`, all awake; then all asleep), the
  implicit midpoint for N = 10, and a pymunk chain of 30 bodies with pivot
  joints and damped rotary springs stepped at the same 1/60 s; the ratio
  column divides CPU times by the pymunk chain's, measured in the same run.

``--stress`` adds the survival table of both integrators on the clamp shaken
at 5 Hz with amplitude L/5 (slow: minutes). The plot ``dynamics.png`` in
``--out`` shows error against time per step.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from game.bench import report
from game.solver.dynamics import engine
from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, RopeState, assemble, energy, tip_motion
from game.solver.dynamics.integrators import INTEGRATORS
from game.solver.statics.rod import Rod
from game.solver.statics import rest_rod

GRAVITY = (0.0, -900.0)
RHO_S = 5e-4
LENGTH = 300.0
GOALS_US = {"alone N=10": 60.0, "batched 200 x N=10": 15.0}
CELL_SECONDS = 90.0  # wall-time cap of one stress cell
COIL = 100.0  # rad: an element wound into 16 loops is reported (finite, but no longer a rope)


def game_rod(n: int, *, factor: float | None = None, shift: float = 0.0):
    """An S-shaped rope standing up, ``n`` arcs, stiffness ``factor`` x threshold (default 1.5)."""
    arc = (np.arange(n) + 0.5) / n
    curve = ArcCurve([shift, 0.0], 1.2, 2.5 / LENGTH * np.sin(2.0 * math.pi * arc), np.full(n, LENGTH / n))
    rod = rest_rod(curve, RHO_S, GRAVITY)
    if factor is not None:
        rod = rest_rod(curve, RHO_S, GRAVITY, ei=factor * rod.ei_min_exact)
    return rod


def _trajectory(name: str, model, state, clamp, h: float, duration: float):
    stepper = INTEGRATORS[name]()
    steps = int(round(duration / h))
    times = []
    for _ in range(steps):
        start = time.thread_time()
        state = stepper.step(model, state, h, clamp).state
        times.append(time.thread_time() - start)
    return state, float(np.mean(times))


def pulled_shape(rod, force) -> np.ndarray:
    """The rod's equilibrium with a constant force at its tip (Newton on the energy)."""
    loaded = Rod(rod.curve, rod.ei, rod.rho_s, rod.gravity, rod.natural_curvatures, tip_force=force)
    kappa = np.array(rod.curve.curvatures)
    for _ in range(50):
        step = np.linalg.solve(loaded.hessian(kappa), loaded.gradient(kappa))
        kappa = kappa - step
        if np.max(np.abs(step * rod.curve.lengths)) < 1e-13:
            break
    return kappa


def work_precision(quick: bool):
    rod = game_rod(10)
    model, clamp = RopeModel.from_rods([rod]), Clamp.of_rods([rod])
    rest = RopeState.at_rest([rod])
    # pulled sideways by a third of its weight, then let go: smooth, low modes
    weight = RHO_S * abs(GRAVITY[1]) * LENGTH
    start = RopeState(pulled_shape(rod, [weight / 3.0, 0.0])[None], np.zeros_like(rest.curvatures))
    reference, _ = _trajectory("midpoint", model, start, clamp, 1.0 / (2000.0 if quick else 8000.0), 1.0)
    steps = [30, 60, 120] if quick else [30, 60, 120, 240, 480, 960]
    rows, points = [], {}
    for name in report.progress(sorted(INTEGRATORS), "work-precision"):
        for rate in steps:
            final, per_step = _trajectory(name, model, start, clamp, 1.0 / rate, 1.0)
            error = float(np.max(np.abs((final.curvatures - reference.curvatures) * model.lengths)))
            tip_error = float(np.linalg.norm(_tip(model, final, clamp) - _tip(model, reference, clamp)))
            drift = float(energy(model, final, clamp)[0] - energy(model, start, clamp)[0])
            excess = float(energy(model, start, clamp)[0] - energy(model, rest, clamp)[0])
            rows.append([name, f"1/{rate}", tip_error, error, per_step * 1e6, drift / excess])
            points.setdefault(name, []).append((per_step, tip_error, rate))
    report.print_table(
        ["integrator", "h (s)", "tip error at 1 s (px)", "angle error (rad)", "CPU us/step", "energy change / energy put in"],
        rows,
    )
    top = np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(assemble(model, rest, clamp).mass[0], assemble(model, rest, clamp).stiffness[0])).real))
    print(f"\nfastest mode of this rope: {top:.0f} rad/s (omega h = {top / 30:.1f} at 1/30 s, {top / 960:.2f} at 1/960 s);"
          " the angle error is the phase of those modes, the tip error that of the slow ones.")
    return points


def _tip(model, state, clamp) -> np.ndarray:
    return tip_motion(model, state, clamp).position[0]


def _cost(function, repeat: int) -> tuple[float, float]:
    return report.median_time(function, repeat=repeat), report.median_cpu_time(function, repeat=repeat)


def _single(name: str, n: int):
    rod = game_rod(n)
    model, clamp = RopeModel.from_rods([rod]), Clamp.of_rods([rod])
    rest = RopeState.at_rest([rod])
    box = {"state": RopeState(rest.curvatures * 1.05, rest.rates)}
    stepper = INTEGRATORS[name]()

    def step():
        box["state"] = stepper.step(model, box["state"], 1.0 / 60.0, clamp).state

    return step


def _batched(count: int, asleep: bool):
    """One engine step of ``count`` N = 10 ropes on still clamps (asleep: after they fell asleep)."""
    rods = [game_rod(10, shift=5.0 * k) for k in range(count)]
    ropes = engine.RopeSet.of([RopeModel.from_rods([rod]) for rod in rods], [rod.curve.curvatures for rod in rods])
    clamp = Clamp.of_rods(rods)
    drive = engine.Drive(clamp, clamp)
    state = engine.EngineState.at_rest(ropes)
    settings = engine.EngineSettings(sleep_steps=1)
    if asleep:
        for _ in range(2):
            state = engine.step(ropes, state, drive, 1.0 / 60.0, settings=settings).state
        assert all(state.asleep)
    else:
        for k, rod in enumerate(rods):
            state = state.with_rope(k, rod.curve.curvatures * 1.05)
    box = {"state": state, "reuse": engine.NO_REUSE}

    def step():
        done = engine.step(ropes, box["state"], drive, 1.0 / 60.0, settings=settings, reuse=box["reuse"])
        box["state"], box["reuse"] = done.state, done.reuse

    return step


def _pymunk_chain(bodies: int = 30):
    import pymunk

    space = pymunk.Space()
    space.gravity = GRAVITY
    segment = LENGTH / bodies
    mass = RHO_S * segment
    previous = space.static_body
    anchor = (0.0, 0.0)
    for k in range(bodies):
        body = pymunk.Body(mass, pymunk.moment_for_segment(mass, (0, 0), (segment, 0), 1.0))
        body.position = (math.cos(1.2) * segment * (k + 0.5), math.sin(1.2) * segment * (k + 0.5))
        body.angle = 1.2
        space.add(body, pymunk.PivotJoint(previous, body, anchor))
        space.add(pymunk.DampedRotarySpring(previous, body, 0.0 if k else 1.2, 5e3, 0.0))
        previous = body
        anchor = (body.position.x + math.cos(1.2) * segment / 2, body.position.y + math.sin(1.2) * segment / 2)
    return lambda: space.step(1.0 / 60.0)


def cost_table(quick: bool):
    repeat = 20 if quick else 200
    chain_wall, chain_cpu = _cost(_pymunk_chain(), repeat)
    cases = [
        ("implicit-euler, N=10 alone", _single("implicit-euler", 10), 1, "alone N=10"),
        ("implicit-euler, N=30 alone", _single("implicit-euler", 30), 1, None),
        ("implicit-euler, N=50 alone", _single("implicit-euler", 50), 1, None),
        ("midpoint, N=10 alone", _single("midpoint", 10), 1, None),
        ("implicit-euler, 200 x N=10 batched", _batched(200, False), 200, "batched 200 x N=10"),
        ("200 x N=10 batched, all asleep", _batched(200, True), 200, None),
    ]
    rows = []
    for label, function, ropes, goal in report.progress(cases, "cost"):
        wall, cpu = _cost(function, max(5, repeat // (10 if ropes > 1 else 1)))
        per_wall, per_cpu = wall / ropes * 1e6, cpu / ropes * 1e6
        rows.append([label, per_wall, per_cpu, GOALS_US.get(goal, "-"), per_cpu / (chain_cpu * 1e6)])
    rows.append(["pymunk chain, 30 bodies, pivots + rotary springs", chain_wall * 1e6, chain_cpu * 1e6, "-", 1.0])
    report.print_table(["case (h = 1/60 s)", "wall us / rope-step", "CPU us / rope-step", "goal (us)", "CPU ratio to pymunk"], rows)


def stress_table(quick: bool):
    """Survival of both integrators on a clamp shaken at 5 Hz, amplitude L/5, for 10 s."""
    factors = (1.01, 10.0, 1e4)
    sizes = (1, 10) if quick else (1, 10, 50)
    rates = (30, 240) if quick else (30, 60, 240, 1000)
    rows = []
    for name in sorted(INTEGRATORS):
        for n in report.progress(sizes, f"stress {name}"):
            rods = [game_rod(n, factor=f) for f in factors]
            model = RopeModel.from_rods(rods)
            for rate in rates:
                h = 1.0 / rate
                verdict, seconds = _shake(name, model, RopeState.at_rest(rods), h, 2.0 if quick else 10.0)
                rows.append([name, n, f"1/{rate}", *verdict, seconds])
    report.print_table(["integrator", "N", "h (s)", *[f"EI {f:g} x min" for f in factors], "wall s"], rows)


def _shake(name, model, state, h, duration):
    stepper = INTEGRATORS[name]()
    w, amplitude = 2.0 * math.pi * 5.0, LENGTH / 5.0
    count = model.n_ropes

    def clamp_at(t):
        x, v, a = amplitude * math.sin(w * t), amplitude * w * math.cos(w * t), -amplitude * w * w * math.sin(w * t)
        return Clamp(
            np.tile([x, 0.0], (count, 1)), np.full(count, 1.2), np.tile([v, 0.0], (count, 1)), np.zeros(count),
            np.tile([a, 0.0], (count, 1)), np.zeros(count),
        )

    verdict = np.array(["ok"] * count, dtype=object)
    start = time.perf_counter()
    for k in range(int(round(duration / h))):
        t = k * h
        result = stepper.step(model, state, h, lambda dt, t=t: clamp_at(t + dt))
        state = result.state
        alive = verdict == "ok"
        finite = np.all(np.isfinite(state.curvatures), axis=1) & np.all(np.isfinite(state.rates), axis=1)
        turn = np.max(np.abs(np.where(np.isfinite(state.curvatures), state.curvatures, 0.0) * model.lengths), axis=1)
        # a midpoint iteration that ran out of iterations is a failure too
        verdict[alive & ~np.asarray(result.converged, dtype=bool)] = f"no convergence at {t:.2f} s"
        verdict[alive & (turn > COIL)] = f"coiled > {COIL:g} rad at {t:.2f} s"
        verdict[alive & ~finite] = f"NaN at {t:.2f} s"
        alive = verdict == "ok"
        if not np.any(alive):
            break
        if time.perf_counter() - start > CELL_SECONDS:
            verdict[alive] = f"ok to {t:.1f} s"
            break
        if not np.all(alive):
            state = RopeState(np.where(alive[:, None], state.curvatures, 0.0), np.where(alive[:, None], state.rates, 0.0))
    return list(verdict), time.perf_counter() - start


def plot(points, out_dir: str) -> None:
    plt = report.pyplot()
    if plt is None:
        return
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for name, rows in points.items():
        per_step, errors, rates = (np.array(column) for column in zip(*rows))
        label = f"{name} (order {INTEGRATORS[name].order})"
        left.loglog(per_step * 1e6, errors, "o-", label=label)
        right.loglog(per_step * rates * 1e3, errors, "o-", label=label)
        for x, y, rate in zip(per_step * rates * 1e3, errors, rates):
            right.annotate(f"1/{rate:.0f}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    left.set_xlabel("CPU time per step (us)")
    right.set_xlabel("CPU time to simulate 1 s (ms)")
    left.set_ylabel("tip error at t = 1 s (px)")
    figure.suptitle("work-precision, N = 10 game rope (300 px), h = 1/30 .. 1/960 s")
    for axes in (left, right):
        axes.grid(True, which="both", alpha=0.3)
        axes.legend()
    report.save_figure(figure, out_dir, "dynamics.png")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench dynamics", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="smoke test: fewer steps and repeats")
    parser.add_argument("--stress", action="store_true", help="also the shaken-clamp survival table (slow)")
    args = parser.parse_args(argv)
    print("## work-precision (N = 10, undamped, fixed clamp)\n")
    points = work_precision(args.quick)
    print("\n## cost per rope-step\n")
    cost_table(args.quick)
    if args.stress:
        print("\n## stress: clamp shaken at 5 Hz, amplitude L/5\n")
        stress_table(args.quick)
    plot(points, args.out)
    return 0
