"""``python -m game.solver simulate ROD.json --dt H --duration T [--integrator NAME]
[--damping GAMMA] [--drag NU] [--tip-force FX FY [--force-duration T1]]
[--start-curvatures K1 K2 ...] [--every K]``: a rod's motion, clamp fixed.

Reads a rod as printed by ``rod`` (``-`` reads standard input), starts at its
drawn (rest) curvatures with zero rates unless ``--start-curvatures`` is
given, and advances it by ``round(T / H)`` steps of ``H`` seconds. The tip
force (force units, world frame) acts over the steps that start before
``T1`` (default: the whole run). Damping (internal friction gamma, s) and air
drag (nu, mass / (unit s)) are off by default, so that the energy is a check.

Prints one JSON object: ``t`` (s), ``curvatures`` (one list of N per kept
step), ``tip`` ([x, y] per kept step), ``energy`` (total mechanical energy per
kept step: kinetic + elastic + gravity + the rod's own tip load; the external
``--tip-force`` works on the rod and is not part of it), kept at step 0 and at
every K-th step; then ``integrator``, ``order``, ``dt``, ``steps`` and
``converged`` (false when an implicit-midpoint iteration ran out of iterations).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..cli_support import finite_float
from .cli import check_arcs, load_json
from .dynamics import Clamp, RopeModel, RopeState, energy, tip_motion
from .errors import SolverInputError
from .dynamics.integrators import DEFAULT_INTEGRATOR, INTEGRATORS, integrator
from .statics.rod import Rod

#: most work one run may ask for, in units of one step of a one-arc rod: a step
#: of N arcs costs 1 + (N / 16)**4 units (measured 2026-12-16, implicit Euler,
#: one core: 0.17 ms a step at N = 1, 0.34 ms at 16, 0.44 ms at 32, 54 ms at 64),
#: so that a run stays under about a minute of work
MAX_WORK = 300_000
#: most numbers one run may print (the kept steps times N + 4)
MAX_OUTPUT = 2_000_000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rod", help="rod JSON file as printed by rod ('-' for stdin)")
    parser.add_argument("--dt", type=finite_float, required=True, help="time step H (s), > 0")
    parser.add_argument("--duration", type=finite_float, required=True, help="simulated time T (s), >= 0")
    parser.add_argument(
        "--integrator", choices=sorted(INTEGRATORS), default=DEFAULT_INTEGRATOR, help="time stepper (default %(default)s)"
    )
    parser.add_argument("--damping", type=finite_float, default=0.0, help="internal friction gamma (s), default 0")
    parser.add_argument("--drag", type=finite_float, default=0.0, help="air drag nu (mass/(unit s)), default 0")
    parser.add_argument("--tip-force", type=finite_float, nargs=2, metavar=("FX", "FY"), help="external tip force")
    parser.add_argument("--force-duration", type=finite_float, metavar="T1", help="seconds the tip force acts")
    parser.add_argument(
        "--start-curvatures", type=finite_float, nargs="+", metavar="K", help="initial curvatures (N numbers)"
    )
    parser.add_argument("--every", type=int, default=1, metavar="K", help="keep every K-th step (default 1)")


def _check(args: argparse.Namespace, rod: Rod) -> int:
    if not args.dt > 0.0:
        raise SolverInputError(f"--dt must be > 0, not {args.dt!r}")
    if args.duration < 0.0:
        raise SolverInputError(f"--duration must be >= 0, not {args.duration!r}")
    if args.every < 1:
        raise SolverInputError(f"--every must be >= 1, not {args.every}")
    if args.damping < 0.0 or args.drag < 0.0:
        raise SolverInputError("--damping and --drag must be >= 0")
    if args.force_duration is not None:
        if args.tip_force is None:
            raise SolverInputError("--force-duration needs --tip-force")
        if args.force_duration < 0.0:
            raise SolverInputError("--force-duration must be >= 0")
    if args.start_curvatures is not None and len(args.start_curvatures) != rod.n_arcs:
        raise SolverInputError(
            f"--start-curvatures needs {rod.n_arcs} numbers (one per arc), not {len(args.start_curvatures)}"
        )
    steps = args.duration / args.dt
    cost = 1.0 + (rod.n_arcs / 16.0) ** 4
    if steps * cost > MAX_WORK:
        raise SolverInputError(
            f"--duration / --dt is {steps:.3g} steps of {rod.n_arcs} arcs: more than about a minute of work "
            f"(at most {MAX_WORK / cost:.0f} steps for this rod)"
        )
    if (steps / args.every + 1) * (rod.n_arcs + 4) > MAX_OUTPUT:
        raise SolverInputError(f"the output would exceed {MAX_OUTPUT} numbers; keep fewer steps with a larger --every")
    return int(round(steps))


def run(args: argparse.Namespace) -> dict:
    rod = Rod.from_dict(load_json(args.rod))
    check_arcs(rod.n_arcs)
    steps = _check(args, rod)
    stepper = integrator(args.integrator)
    model = RopeModel.from_rods([rod], damping=args.damping, drag=args.drag)
    clamp = Clamp.of_rods([rod])
    start = rod.curve.curvatures if args.start_curvatures is None else np.array(args.start_curvatures)
    state = RopeState(np.array(start, dtype=float)[None], np.zeros((1, rod.n_arcs)))
    force = None if args.tip_force is None else np.array([args.tip_force], dtype=float)
    force_until = math.inf if args.force_duration is None else args.force_duration

    times, curvatures, tips, energies = [], [], [], []
    converged = True

    def keep(k: int, state: RopeState) -> None:
        tip = tip_motion(model, state, clamp).position
        values = (state.curvatures, tip, energy(model, state, clamp))
        if not all(np.all(np.isfinite(v)) for v in values):
            raise SolverInputError(
                f"the simulation diverged at t = {k * args.dt:g} s; try a smaller --dt or --integrator implicit-euler"
            )
        times.append(k * args.dt)
        curvatures.append([float(c) for c in state.curvatures[0]])
        tips.append([float(c) for c in tip[0]])
        energies.append(float(values[2][0]))

    keep(0, state)
    for k in range(steps):
        # integer tick counter: the force acts over the steps that start before T1
        pulling = force is not None and k * args.dt < force_until
        result = stepper.step(model, state, args.dt, clamp, force if pulling else None)
        state = result.state
        converged &= bool(np.all(result.converged))
        if not np.all(np.isfinite(state.curvatures)) or not np.all(np.isfinite(state.rates)):
            keep(k + 1, state)  # raises with the time
        if (k + 1) % args.every == 0:
            keep(k + 1, state)
    return {
        "t": times,
        "curvatures": curvatures,
        "tip": tips,
        "energy": energies,
        "integrator": stepper.name,
        "order": stepper.order,
        "dt": args.dt,
        "steps": steps,
        "converged": converged,
    }
