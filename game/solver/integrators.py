"""Time steppers for super-circle ropes, behind one interface.

Each integrator advances B ropes of the same N by one step ``h`` and declares
its ``order`` (tests measure it: log-log slope of the error against ``h``):

- :class:`LinearlyImplicitEuler` (``"implicit-euler"``, order 1): one
  linear solve per step, ``(M + h C + h^2 H) dv = h (f - h H v)``,
  ``v += dv``, ``q += h v`` (Baraff-Witkin). For a linear rope it is
  unconditionally stable and dissipative; it is the game's default at 1/60 s.
- :class:`ImplicitMidpoint` (``"midpoint"``, order 2): symmetric, near energy
  conserving; solves ``M(q_m)(v_m - v_0) = h/2 f(q_m, v_m, t + h/2)``,
  ``q_m = q_0 + h/2 v_m`` by Newton iterations with the matrix
  ``M + h/2 C + h^2/4 H`` (the mass-derivative terms are left to the
  iteration), then ``v_1 = 2 v_m - v_0``, ``q_1 = q_0 + h v_m``.

A step takes the clamp as a :class:`~game.solver.dynamics.Clamp` at the start
of the step (extrapolated at constant acceleration) or as a function of the
time since the step's start, and an optional external tip force held over the
step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dynamics import ClampPath, RopeModel, RopeState, assemble, clamp_at
from .errors import SolverInputError


@dataclass(frozen=True, eq=False)
class StepResult:
    """One step of B ropes.

    Attributes
    ----------
    state : RopeState after the step
    accelerations : (B, N) mean ``q''`` over the step, ``(q'_1 - q'_0) / h``
        (what :func:`~game.solver.dynamics.clamp_reaction` wants)
    iterations : int, linear solves made
    converged : (B,) bool, False where an iterative solve ran out of iterations
    """

    state: RopeState
    accelerations: np.ndarray
    iterations: int
    converged: np.ndarray


class Integrator:
    """Interface: ``name``, ``order`` and :meth:`step`."""

    name: str = ""
    order: int = 0

    def step(
        self,
        model: RopeModel,
        state: RopeState,
        h: float,
        clamp: ClampPath,
        tip_force: np.ndarray | None = None,
    ) -> StepResult:
        """Advance B ropes by ``h`` seconds.

        Parameters
        ----------
        model : RopeModel of B ropes
        state : RopeState (B, N) at the start of the step
        h : float, step (s), > 0
        clamp : Clamp (B,) at the start of the step, or a function ``dt -> Clamp``
        tip_force : (B, 2), optional external force at the tips over the step
        """
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


def _solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    return np.linalg.solve(matrix, rhs[..., None])[..., 0]


class LinearlyImplicitEuler(Integrator):
    """First order, one linear solve per step, stable for stiff ropes at game steps."""

    name = "implicit-euler"
    order = 1

    def step(self, model, state, h, clamp, tip_force=None):
        end = clamp_at(clamp, h)
        parts = assemble(model, state, end, tip_force)
        v = state.rates
        hv = (parts.stiffness @ v[:, :, None])[:, :, 0]
        matrix = parts.mass + h * parts.damping + (h * h) * parts.stiffness
        dv = _solve(matrix, h * (parts.force - h * hv))
        rates = v + dv
        new = RopeState(state.curvatures + h * rates, rates)
        return StepResult(new, dv / h, 1, np.ones(model.n_ropes, dtype=bool))


class ImplicitMidpoint(Integrator):
    """Second order, symmetric; Newton iterations on the midpoint velocity.

    Parameters
    ----------
    tolerance : float
        Stop when every rope's shape moves by less than this angle (rad) per
        iteration, ``h max_i |l_i dv_i|``.
    max_iterations : int
    """

    name = "midpoint"
    order = 2

    def __init__(self, tolerance: float = 1e-10, max_iterations: int = 25):
        if not tolerance > 0.0 or max_iterations < 1:
            raise SolverInputError("midpoint needs tolerance > 0 and max_iterations >= 1")
        self.tolerance = float(tolerance)
        self.max_iterations = int(max_iterations)

    def step(self, model, state, h, clamp, tip_force=None):
        middle = clamp_at(clamp, 0.5 * h)
        q0, v0 = state.curvatures, state.rates
        vm = v0
        converged = np.zeros(model.n_ropes, dtype=bool)
        iterations = 0
        # the iteration converges geometrically (ratio ~1e-3 at game steps), so
        # stopping at a change below the tolerance leaves an error far below it
        while iterations < self.max_iterations:
            parts = assemble(model, RopeState(q0 + 0.5 * h * vm, vm), middle, tip_force)
            residual = (parts.mass @ (vm - v0)[:, :, None]) - 0.5 * h * parts.force[:, :, None]
            matrix = parts.mass + (0.5 * h) * parts.damping + (0.25 * h * h) * parts.stiffness
            delta = -np.linalg.solve(matrix, residual)[:, :, 0]
            vm = vm + delta
            iterations += 1
            converged = h * np.max(np.abs(delta * model.lengths), axis=1) <= self.tolerance
            if np.all(converged):
                break
        rates = 2.0 * vm - v0
        return StepResult(RopeState(q0 + h * vm, rates), (rates - v0) / h, iterations, converged)


INTEGRATORS = {cls.name: cls for cls in (LinearlyImplicitEuler, ImplicitMidpoint)}
"""Integrator classes by name."""

DEFAULT_INTEGRATOR = LinearlyImplicitEuler.name


def integrator(name: str) -> Integrator:
    """A new integrator by name (:data:`INTEGRATORS`).

    Raises
    ------
    SolverInputError
        For an unknown name.
    """
    try:
        return INTEGRATORS[name]()
    except KeyError:
        raise SolverInputError(f"unknown integrator {name!r}; choose from {', '.join(INTEGRATORS)}") from None
