"""``python -m game.solver rod CURVE.json --rho-s R --gravity GX GY [--ei E | --margin M]
[--bound exact|paper] [--tip-force FX FY]``: a curve to the rod that rests in it.

Reads a curve as printed by ``fit`` (extra keys ignored; ``-`` reads standard
input) and prints one JSON object: the keys of :meth:`Rod.to_dict
<game.solver.statics.rod.Rod.to_dict>` (the curve's keys, ``ei``, ``rho_s``, ``gravity``,
``natural_curvatures``, ``tip_force``, ``ei_min_exact``, ``ei_min_paper``), then
``hessian_min_eigenvalue``, ``stable``, ``bound``, ``margin`` (null when
``--ei`` is given) and the dual form at the chosen stiffness, ``rho_s_min``,
``rho_s_max`` (null when unbounded) and ``rho_s_max_paper``.
"""

from __future__ import annotations

import argparse
import math

from ..cli_support import finite_float
from .cli import check_arcs, load_json
from .curve import ArcCurve
from .statics.rest import BOUNDS, rest_rod, rho_s_limits


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("curve", help="curve JSON file as printed by fit ('-' for stdin)")
    parser.add_argument("--rho-s", type=finite_float, required=True, help="lineic mass (mass / unit), > 0")
    parser.add_argument(
        "--gravity", type=finite_float, nargs=2, required=True, metavar=("GX", "GY"), help="gravity vector"
    )
    stiffness = parser.add_mutually_exclusive_group()
    stiffness.add_argument("--ei", type=finite_float, help="given stiffness (force x unit^2); report its stability")
    stiffness.add_argument(
        "--margin", type=finite_float, default=1.5, help="default stiffness = margin x threshold (default 1.5)"
    )
    parser.add_argument("--bound", choices=BOUNDS, default="exact", help="threshold for the default stiffness")
    parser.add_argument("--tip-force", type=finite_float, nargs=2, metavar=("FX", "FY"), help="constant tip load")


def _finite_or_none(value: float) -> float | None:
    return value if math.isfinite(value) else None


def run(args: argparse.Namespace) -> dict:
    curve = ArcCurve.from_dict(load_json(args.curve))
    check_arcs(curve.n_arcs)
    rod = rest_rod(
        curve,
        args.rho_s,
        args.gravity,
        ei=args.ei,
        margin=args.margin,
        bound=args.bound,
        tip_force=args.tip_force,
    )
    limits = rho_s_limits(curve, rod.ei, rod.gravity, tip_force=rod.tip_force)
    return {
        **rod.to_dict(),
        "hessian_min_eigenvalue": rod.hessian_min_eigenvalue,
        "stable": rod.stable,
        "bound": args.bound,
        "margin": None if args.ei is not None else args.margin,
        "rho_s_min": limits.low,
        "rho_s_max": _finite_or_none(limits.high),
        "rho_s_max_paper": _finite_or_none(limits.paper),
    }
