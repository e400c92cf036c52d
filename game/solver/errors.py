"""Errors the solver raises for bad input.

Every public entry point of :mod:`game.solver` validates its input once, at the
boundary, and raises :class:`SolverInputError` with a one-line message that
names the problem. The command line prints that message and exits with
status 2; the game shows it to the player.
"""


class SolverInputError(ValueError):
    """Input the solver cannot work with; the message is one line for a person."""
