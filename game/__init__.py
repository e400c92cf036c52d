"""Springline: sketch a curve, it becomes a rope that rests in exactly that shape.

Layers, imports pointing down only (a test enforces it):

- :mod:`game.solver` (numpy only): arcs fitting, rod statics and dynamics;
- :mod:`game.sim` (pymunk + solver, never pygame): levels, world, replays;
- :mod:`game.app` (pygame): the only code that opens a window or draws;
- :mod:`game.bench`: benchmarks, ``python -m game.bench NAME``.
"""

__version__ = "0.1.0"
