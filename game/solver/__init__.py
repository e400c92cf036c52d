"""The super-circle solver: pure numpy, no pygame, no pymunk.

Public names are imported lazily so that ``import game.solver`` stays cheap
and each stage loads only when used:

- :class:`ArcCurve` (``curve``): the G1 curve of N circular arcs;
- :func:`fit_arcs` (``fit``): a stroke to a curve of exactly N arcs;
- :func:`rest_rod` (``statics``): the stable rod that rests in a curve;
- :class:`SolverInputError` (``errors``): bad input, with a one-line message.
"""

from importlib import import_module

_EXPORTS = {
    "ArcCurve": ".curve",
    "SolverInputError": ".errors",
    "fit_arcs": ".fit",
    "rest_rod": ".statics",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(import_module(_EXPORTS[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
