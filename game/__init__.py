"""Springline: sketch a curve, it becomes a rope that rests in exactly that shape.

Layers, imports pointing down only (a test enforces it):

- :mod:`game.solver` (numpy only): arcs fitting, rod statics and dynamics;
- :mod:`game.sim` (pymunk + solver, never pygame): levels, world, replays;
- :mod:`game.app` (pygame): the only code that opens a window or draws;
- :mod:`game.bench`: benchmarks, ``python -m game.bench NAME``.
"""

import os

# Every matrix the game multiplies or solves is small (a few hundred rows at most): a second
# BLAS thread only spins beside the first, the same wall time for 60 % more processor time on
# the fit's 210 x 37 J^T J, and test workers fight over the cores. It must be set before numpy
# loads OpenBLAS, so here, before any module of the game imports numpy; a value the user set is kept.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"
