"""Command line of the solver: ``python -m game.solver {fit,rod,simulate} ...``.

Each subcommand lives in its own module ``cli_<name>`` with two functions:
``add_arguments(parser)`` and ``run(args) -> dict``; the dict is printed as one
JSON object on standard output. Bad input of any kind (unreadable file, not
JSON, missing keys, NaN, values out of range) ends with exit status 2 and a
single line ``error: ...`` on standard error, never a traceback.
"""

from __future__ import annotations

import json
import sys
import warnings
from importlib import import_module
from typing import Any, Sequence

import numpy as np

from .. import json_file
from ..cli_support import OneLineParser
from .errors import SolverInputError
from .limits import MAX_ARCS

SUBCOMMANDS = {
    "fit": "a stroke {\"points\": [[x, y], ...]} to a curve of N arcs",
    "rod": "a curve to the stable rod that rests in it under gravity",
    "simulate": "a rod's motion over time",
}


def load_json(path: str) -> Any:
    """The JSON document in ``path`` (``-`` reads standard input); SolverInputError when unusable."""
    return json_file.load_json(path, SolverInputError, "input", lambda value: value)


def check_arcs(n_arcs: int) -> None:
    """Refuse a curve or rod of more than :data:`~game.solver.limits.MAX_ARCS` arcs."""
    if n_arcs > MAX_ARCS:
        raise SolverInputError(f"{n_arcs} arcs is more than the {MAX_ARCS} the solver takes")


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog="python -m game.solver", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    for name, help_text in SUBCOMMANDS.items():
        sub = subparsers.add_parser(name, help=help_text, description=help_text)
        import_module(f"{__package__}.cli_{name}").add_arguments(sub)
    return parser


def _run_strictly(run, args):
    """``run(args)`` with floating-point trouble raised, so that it ends in one line, not in warnings."""
    with np.errstate(over="raise", invalid="raise", divide="raise"), warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        return run(args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; returns the process exit status."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as stop:
        # argparse's own exits: --help (0) and one-line argument errors (2)
        return int(stop.code or 0)
    try:
        result = _run_strictly(import_module(f"{__package__}.cli_{args.command}").run, args)
        print(json.dumps(result, allow_nan=False))
    except SolverInputError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except (FloatingPointError, np.linalg.LinAlgError, RuntimeWarning) as error:
        # finite input whose magnitudes overflow the arithmetic on the way
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        print(f"error: the input's magnitudes are too extreme to compute with ({reason})", file=sys.stderr)
        return 2
    except ValueError as error:
        # a NaN reaching json.dumps, or numpy refusing a shape: still input
        print(f"error: {str(error).splitlines()[0]}", file=sys.stderr)
        return 2
    return 0
