"""How much air drag a rope gets so that, let go, it settles: the level's drag ratio made into ``nu``.

A long rope's slowest motion is a swing held mostly by gravity; internal
friction (``damping``, which acts on bending rates through the stiffness)
hardly touches it. Air drag ``nu`` (mass/(px s)) is proportional to the mass
matrix (``nu / rho_s M``): it slows every motion at the same rate
``nu / (2 rho_s)``, and it damps the slowest one, of angular frequency
``omega`` at rest, critically at ``nu = 2 rho_s omega``; no damping of that kind
calms the rope faster. A level's ``rope.drag`` is the fraction of that
critical drag each of its ropes gets, so one setting suits every rope.
``omega`` comes from the rest: the stiffness ``EI diag(l) + W`` (the elastic
part and the load Hessian, :mod:`game.solver.statics.rod`) against the mass matrix
(:mod:`game.solver.dynamics.geometry`).
"""

from __future__ import annotations

import numpy as np

from game.solver.dynamics import RopeModel
from game.solver.dynamics.geometry import geometry
from game.solver.statics.rod import load_hessian, load_moments


def slowest_frequency(rod) -> float:
    """Angular frequency (rad/s) of the slowest small motion of ``rod`` about its rest, free tip."""
    curve = rod.curve
    lengths = np.asarray(curve.lengths, dtype=float)
    weight = rod.rho_s * complex(rod.gravity[0], rod.gravity[1])
    moments = load_moments(curve.theta0, curve.curvatures, lengths, weight, 0j)
    stiffness = load_hessian(moments, lengths, rod.ei * lengths)
    model = RopeModel.from_rods([rod])
    mass = geometry(model, np.asarray(curve.curvatures, dtype=float)[None], np.array([curve.theta0]))
    # K v = omega^2 M v through the Cholesky factor of M: one symmetric eigenproblem
    factor = np.linalg.cholesky(mass.mass[0])
    inverse = np.linalg.inv(factor)
    lowest = float(np.linalg.eigvalsh(inverse @ stiffness @ inverse.T)[0])
    return float(np.sqrt(max(lowest, 0.0)))


def air_drag(ratio: float, rod) -> float:
    """``nu`` of a rope: ``ratio`` times the drag that critically damps its slowest motion."""
    if ratio == 0.0:
        return 0.0
    return ratio * 2.0 * rod.rho_s * slowest_frequency(rod)
