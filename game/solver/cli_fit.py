"""``python -m game.solver fit STROKE.json --arcs N``: a stroke file to a curve of N arcs.

Input: a JSON object with a ``points`` list of ``[x, y]`` pairs (other keys
are ignored; ``-`` reads standard input). Output: one JSON object with the
curve's ``origin``, ``theta0``, ``curvatures`` and ``lengths``, plus
``n_arcs``, ``total_length``, ``rms`` (stroke-to-curve distance, unit) and
``suggested_min_arcs``. Every bad input ends with one ``error: ...`` line and
exit status 2 (see :mod:`game.solver.cli`).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping

from .cli import load_json
from .errors import SolverInputError
from .fitting.fit import fit_stroke, suggest_min_arcs
from .fitting.stroke import prepare_stroke
from .limits import MAX_ARCS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("stroke", help='JSON file {"points": [[x, y], ...]}, or - for standard input')
    parser.add_argument("--arcs", type=int, required=True, metavar="N", help=f"number of arcs (1 to {MAX_ARCS})")


def read_points(document) -> list:
    """The ``points`` list of a stroke document; SolverInputError when it is missing or empty."""
    if not isinstance(document, Mapping):
        raise SolverInputError('a stroke must be a JSON object {"points": [[x, y], ...]}')
    if "points" not in document:
        raise SolverInputError('the stroke has no "points" key')
    points = document["points"]
    if not isinstance(points, list) or not points:
        raise SolverInputError('"points" must be a non-empty list of [x, y] pairs')
    for index, point in enumerate(points):
        if (not isinstance(point, list) or len(point) != 2
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in point)):
            raise SolverInputError(f"point {index} is not an [x, y] pair of numbers: {point!r}"[:120])
    return points


def run(args: argparse.Namespace) -> dict:
    if not 1 <= args.arcs <= MAX_ARCS:
        raise SolverInputError(f"--arcs must be at least 1 and at most {MAX_ARCS}, not {args.arcs}"[:120])
    prepared = prepare_stroke(read_points(load_json(args.stroke)))
    result = fit_stroke(prepared, args.arcs)
    output = result.curve.to_dict()
    output.update(
        n_arcs=result.curve.n_arcs,
        total_length=result.curve.total_length,
        rms=result.rms,
        suggested_min_arcs=suggest_min_arcs(prepared),
    )
    return output
