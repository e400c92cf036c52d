"""Command line of the solver: ``python -m game.solver {fit,rod,simulate} ...``.

Each subcommand lives in its own module ``cli_<name>`` with two functions:
``add_arguments(parser)`` and ``run(args) -> dict``; the dict is printed as one
JSON object on standard output. Bad input of any kind (unreadable file, not
JSON, missing keys, NaN, values out of range) ends with exit status 2 and a
single line ``error: ...`` on standard error, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from importlib import import_module
from typing import Any, Sequence

from .errors import SolverInputError

SUBCOMMANDS = {
    "fit": "a stroke {\"points\": [[x, y], ...]} to a curve of N arcs",
    "rod": "a curve to the stable rod that rests in it under gravity",
    "simulate": "a rod's motion over time",
}


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, like every other error here."""

    def error(self, message: str):  # noqa: D401 - argparse hook
        raise SolverInputError(f"{self.prog}: {message}")


def load_json(path: str) -> Any:
    """The JSON document in ``path`` (``-`` reads standard input).

    Raises
    ------
    SolverInputError
        When the file cannot be read or is not JSON (NaN and Infinity included).
    """
    try:
        if path == "-":
            text = sys.stdin.read()
        else:
            with open(path, encoding="utf-8") as handle:
                text = handle.read()
    except OSError as error:
        raise SolverInputError(f"cannot read {path}: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise SolverInputError(f"{path} is not UTF-8 text") from None

    def no_constants(name: str):
        raise SolverInputError(f"{path}: {name} is not a finite number")

    try:
        return json.loads(text, parse_constant=no_constants)
    except json.JSONDecodeError as error:
        raise SolverInputError(f"{path} is not JSON: {error.msg} at line {error.lineno}") from None


def finite_float(text: str) -> float:
    """argparse type: a finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def build_parser() -> OneLineParser:
    parser = OneLineParser(prog="python -m game.solver", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    for name, help_text in SUBCOMMANDS.items():
        sub = subparsers.add_parser(name, help=help_text, description=help_text)
        import_module(f"{__package__}.cli_{name}").add_arguments(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one subcommand; returns the process exit status."""
    try:
        args = build_parser().parse_args(argv)
        result = import_module(f"{__package__}.cli_{args.command}").run(args)
        print(json.dumps(result, allow_nan=False))
    except SolverInputError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except ValueError as error:
        # a NaN reaching json.dumps, or numpy refusing a shape: still input
        print(f"error: {str(error).splitlines()[0]}", file=sys.stderr)
        return 2
    return 0
