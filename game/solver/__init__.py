"""The super-circle solver: pure numpy, no pygame, no pymunk.

Public names are imported lazily so that ``import game.solver`` stays cheap
and each stage loads only when used:

- :class:`ArcCurve` (``curve``): the G1 curve of N circular arcs;
- :func:`fit_arcs` (``fitting.fit``): a stroke to a curve of exactly N arcs;
- :func:`suggest_min_arcs` (``fitting.fit``): a sensible smallest N for a stroke;
- :func:`rest_rod`, :func:`rest_rods` (``statics``): the stable rod that
  rests in a curve (one, or many batched); :func:`rho_s_limits`: the dual
  form (stable masses for a given stiffness); :class:`Rod` (``statics.rod``);
- :class:`RopeModel`, :class:`RopeState`, :class:`Clamp` (``dynamics``),
  :func:`integrator` (``dynamics.integrators``), the rope engine (``dynamics.engine``: every
  rope of a scene, any N, one stateless step): the rope's motion;
- :class:`SolverInputError` (``errors``): bad input, with a one-line message.
"""

from importlib import import_module

_EXPORTS = {
    "ArcCurve": ".curve",
    "SolverInputError": ".errors",
    "Clamp": ".dynamics",
    "Rod": ".statics.rod",
    "RopeModel": ".dynamics",
    "RopeState": ".dynamics",
    "integrator": ".dynamics.integrators",
    "fit_arcs": ".fitting.fit",
    "suggest_min_arcs": ".fitting.fit",
    "rest_rod": ".statics",
    "rest_rods": ".statics",
    "rho_s_limits": ".statics",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(import_module(_EXPORTS[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
