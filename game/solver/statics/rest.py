"""Inverse statics: the stable rod that rests under its loads in a given curve.

Paper section 6 (restated in the solver notes, sections 2 and 3), with a
constant tip load added. At the drawn curvatures ``kappa`` the gradient of the
energy is ``EI l_i (kappa_i - kappa0_i) + G_i`` with ``G`` the load gradient of
:mod:`game.solver.statics.rod`; it vanishes for the unique natural curvatures

``kappa0_i = kappa_i + G_i / (EI l_i)``        (paper eq. 9, O(N) once G is known).

The Hessian there, ``EI D + W``, does not depend on ``kappa0``: the stiffness is
chosen from the thresholds of :mod:`game.solver.statics.stability` first, then ``kappa0``
follows.

Default stiffness: ``margin * threshold`` with the exact threshold (or the
paper's bound with ``bound="paper"``), as in the paper's game. When the
threshold is 0 (the load part of the Hessian is positive semidefinite: a
hanging rope, a straight horizontal one) every stiffness is stable and the
default is ``margin * floor`` with ``floor`` from
:func:`~game.solver.statics.stability.default_stiffness_floor`: the stiffness at which
the same rope drawn straight up against gravity would just stand.

The threshold falls to 0 continuously as a drawn shape nears a hanging one, so the
default is never below ``margin * SOFTEST * floor`` either. Without that bound a
shape that nearly hangs got a stiffness some 1e-9 of the hanging shape's (08_two_anchors'
old solution: EI 0.27, its threshold 7e-10 of its floor): its elasto-gravity length
``(EI / (rhoS |g|))^(1/3)`` was about 1 px, shorter than its arcs, so it was a
chain of free links, and let go after a pull its 8 px tip arc whipped round its
neighbour and wound up 54 rad at 1300 rad/s until the engine reset the rope. At
``SOFTEST`` the elasto-gravity length is ``L (SOFTEST / 7.84)^(1/3)``, about 1 %
of the rope (9 px on an 800 px rope): the same inputs then leave no arc of that rope
turning faster than 5.5 rad/s in the 5 s after the let-go, and it is never reset. Every shipped
solution's rope is stiffer than the bound (the softest, 11_high_arch's, has a
threshold 4.3e-5 of its floor), so no level changes.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..curve import as_curve
from ..errors import SolverInputError
from .rod import Rod, load_hessian, load_moments, load_terms
from .stability import (
    MassLimits,
    batch_stiffness_thresholds,
    default_stiffness_floor,
    mass_limits,
    stiffness_thresholds,
)

BOUNDS = ("exact", "paper")
#: The default stiffness is at least ``margin * SOFTEST * floor`` (see the module docstring).
SOFTEST = 1e-5


def _pair(values: Any, name: str) -> np.ndarray:
    try:
        x, y = values
        x, y = float(x), float(y)
    except (TypeError, ValueError):
        raise SolverInputError(f"{name} must be two finite numbers [x, y]") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise SolverInputError(f"{name} must be two finite numbers [x, y]")
    return np.array((x, y))


def _positive(value: Any, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise SolverInputError(f"{name} must be a number, not {value!r}") from None
    if not (number > 0.0 and math.isfinite(number)):
        raise SolverInputError(f"{name} must be a finite number > 0, not {value!r}")
    return number


def rest_rod(
    curve: Any,
    rho_s: float,
    gravity: Any,
    *,
    ei: float | None = None,
    margin: float = 1.5,
    bound: str = "exact",
    tip_force: Any = None,
) -> Rod:
    """The rod that rests in ``curve`` under gravity (and a tip load), stably by default.

    Parameters
    ----------
    curve : ArcCurve or any object with ``origin``, ``theta0``, ``curvatures``, ``lengths``
        The rest shape, clamped at its origin.
    rho_s : float
        Lineic mass (mass / unit), > 0.
    gravity : (2,) float
        Gravity vector (unit / s^2), any direction, zero allowed with a tip load.
    ei : float, optional
        Stiffness (force x unit^2) > 0. Given, it is kept, and the rod reports
        whether its rest is stable (``Rod.stable``); ``margin`` and ``bound`` are
        then unused.
    margin : float
        Default ``ei = margin * max(threshold, SOFTEST * floor)``, or ``margin * floor``
        when the threshold is 0 (see module docstring); > 0.
    bound : {"exact", "paper"}
        Which threshold the default stiffness uses.
    tip_force : (2,) float, optional
        Constant load at the free end (force), carried in the rest shape.

    Returns
    -------
    Rod
        With ``natural_curvatures`` from paper eq. 9 and both thresholds.

    Raises
    ------
    SolverInputError
        For bad input, or when no load acts and no ``ei`` is given (every
        stiffness then rests in the curve, so none can be chosen from the loads).
    """
    curve = as_curve(curve)
    rho_s = _positive(rho_s, "rho_s")
    gravity = _pair(gravity, "gravity")
    tip = np.zeros(2) if tip_force is None else _pair(tip_force, "tip_force")
    if bound not in BOUNDS:
        raise SolverInputError(f"bound must be 'exact' or 'paper', not {bound!r}")
    lengths, kappa = curve.lengths, curve.curvatures
    moments = load_moments(
        curve.theta0, kappa, lengths, rho_s * complex(gravity[0], gravity[1]), complex(tip[0], tip[1])
    )
    gradient, hessian = load_terms(moments, lengths)
    exact, paper = stiffness_thresholds(hessian, lengths)
    if ei is None:
        threshold = exact if bound == "exact" else paper
        ei = float(_default_stiffness(threshold, curve.total_length, rho_s, gravity, tip, margin))
    else:
        ei = _positive(ei, "ei")
    natural = kappa + gradient / (ei * lengths)
    if not np.isfinite(natural).all():
        raise SolverInputError(f"ei = {ei!r} is too small for these loads: the natural curvatures overflow")
    return Rod._validated(curve, ei, rho_s, gravity, natural, tip, exact, paper)


def _default_stiffness(threshold, total_length, rho_s, gravity, tip, margin):
    """``margin * max(threshold, SOFTEST * floor)``, or ``margin * floor`` where the threshold is 0
    (scalars or arrays)."""
    margin = _positive(margin, "margin")
    weight = rho_s * math.hypot(gravity[0], gravity[1])
    floor = default_stiffness_floor(total_length, weight, math.hypot(tip[0], tip[1]))
    ei = margin * np.where(threshold > 0.0, np.maximum(threshold, SOFTEST * floor), floor)
    if not np.all(ei > 0.0):
        raise SolverInputError("no gravity and no tip load: every stiffness rests in the curve, give ei")
    return ei


def rest_rods(
    curves: Sequence[Any],
    rho_s: float,
    gravity: Any,
    *,
    ei: float | None = None,
    margin: float = 1.5,
    bound: str = "exact",
    tip_force: Any = None,
) -> list[Rod]:
    """:func:`rest_rod` of many curves at once, batched by element count.

    Same parameters as :func:`rest_rod`, shared by every curve; the result is
    the same as calling it curve by curve (to round-off: the node count is
    chosen per batch), for a fraction of the time per rope when many ropes are
    made at once (a head of strands, a level's ropes).

    Returns
    -------
    list of Rod, in the order of ``curves``
    """
    curves = [as_curve(curve) for curve in curves]
    rho_s = _positive(rho_s, "rho_s")
    gravity = _pair(gravity, "gravity")
    tip = np.zeros(2) if tip_force is None else _pair(tip_force, "tip_force")
    if bound not in BOUNDS:
        raise SolverInputError(f"bound must be 'exact' or 'paper', not {bound!r}")
    if ei is not None:
        ei = _positive(ei, "ei")
    rods: list[Rod | None] = [None] * len(curves)
    groups: dict[int, list[int]] = {}
    for index, curve in enumerate(curves):
        groups.setdefault(curve.n_arcs, []).append(index)
    for members in groups.values():
        batch = [curves[i] for i in members]
        lengths = np.stack([c.lengths for c in batch])
        kappa = np.stack([c.curvatures for c in batch])
        theta0 = np.array([c.theta0 for c in batch])
        moments = load_moments(theta0, kappa, lengths, rho_s * complex(gravity[0], gravity[1]), complex(tip[0], tip[1]))
        gradient, hessian = load_terms(moments, lengths)
        exact, paper = batch_stiffness_thresholds(hessian, lengths)
        if ei is None:
            threshold = exact if bound == "exact" else paper
            stiffness = _default_stiffness(threshold, lengths.sum(axis=1), rho_s, gravity, tip, margin)
        else:
            stiffness = np.full(len(batch), ei)
        natural = kappa + gradient / (stiffness[:, None] * lengths)
        if not np.isfinite(natural).all():
            raise SolverInputError(f"ei = {ei!r} is too small for these loads: the natural curvatures overflow")
        for row, index in enumerate(members):
            rods[index] = Rod._validated(
                curves[index], float(stiffness[row]), rho_s, gravity.copy(), natural[row], tip.copy(),
                float(exact[row]), float(paper[row]),
            )
    return rods


def rho_s_limits(curve: Any, ei: float, gravity: Any, *, tip_force: Any = None) -> MassLimits:
    """The dual form: the stable lineic masses at a fixed stiffness.

    Parameters
    ----------
    curve : ArcCurve or curve-like, the rest shape
    ei : float, stiffness (force x unit^2), > 0
    gravity : (2,) float, gravity vector (unit / s^2)
    tip_force : (2,) float, optional constant tip load (force)

    Returns
    -------
    MassLimits
        The rest is stable exactly for ``low < rho_s < high`` (``low = 0``
        without a tip load; ``high`` may be ``inf``); ``paper`` is the paper's
        sufficient bound. Build the rod with
        ``rest_rod(curve, rho_s, gravity, ei=ei, tip_force=tip_force)``.
    """
    curve = as_curve(curve)
    ei = _positive(ei, "ei")
    gravity = _pair(gravity, "gravity")
    tip = np.zeros(2) if tip_force is None else _pair(tip_force, "tip_force")
    lengths, kappa = curve.lengths, curve.curvatures
    weight = load_hessian(load_moments(curve.theta0, kappa, lengths, complex(gravity[0], gravity[1]), 0j), lengths)
    load = load_hessian(load_moments(curve.theta0, kappa, lengths, 0j, complex(tip[0], tip[1])), lengths)
    return mass_limits(ei, weight, load, lengths)
