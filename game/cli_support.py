"""What every command line of the game shares: one-line argument errors, numbers as option values.

Standard library only, so that the solver (numpy only) and the app both use
this one parser: ``python -m game play|edit|sandbox|replay`` and
``python -m game.solver fit|rod|simulate``.
"""

from __future__ import annotations

import argparse
import math
import re

#: what argparse must read as a (negative) number, not as an option: ``-9e2``,
#: ``-.5``, ``-1E-3``, and ``-inf``/``-nan`` (refused later with a clear message)
_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line ``error: PROG: ...`` with exit status 2.

    Negative numbers in any notation are option values (``--gravity 0 -9e2``).
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NUMBER

    def error(self, message: str):  # noqa: D401 - argparse hook
        self.exit(2, f"error: {self.prog}: {message}\n")


def finite_float(text: str) -> float:
    """argparse type: a finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def bounded_int(low: int, high: int):
    """An argparse type for whole numbers from ``low`` to ``high``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be from {low} to {high}, not {value}")
        return value

    return parse
