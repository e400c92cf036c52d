"""Time steppers for super-circle ropes, behind one interface.

Each integrator advances B ropes of the same N by one step ``h`` and declares
its ``order`` (tests measure it: log-log slope of the error against ``h``):

- :class:`LinearlyImplicitEuler` (``"implicit-euler"``, order 1): the rope
  engine's step (:func:`game.solver.dynamics.engine.step_group`): one linear solve,
  ``(M + h (C - G) + h^2 H) q'_1 = (M + h (C - G)) q' + h f``
  (``C = -df/dv`` of friction and drag, ``G = df/dv`` of the centripetal force),
  ``q += h q'_1`` (Baraff-Witkin), with the unstable modes of H (if any)
  treated explicitly, split in halves where an element would turn too far,
  and never gaining energy on a still clamp without tip force. For a linear
  rope it is unconditionally stable and dissipative; it is the game's.
- :class:`ImplicitMidpoint` (``"midpoint"``, order 2): symmetric, near energy
  conserving; solves ``M(q_m)(v_m - v_0) = h/2 f(q_m, v_m, t + h/2)``,
  ``q_m = q_0 + h/2 v_m`` by Newton iterations with the matrix
  ``M + h/2 C + h^2/4 H`` (the mass-derivative terms are left to the
  iteration), then ``v_1 = 2 v_m - v_0``, ``q_1 = q_0 + h v_m``.

A step takes the clamp as a :class:`~game.solver.dynamics.Clamp` at the start
of the step (extrapolated at constant acceleration) or as a function of the
time since the step's start, and an optional external tip force held over the
step. Integrators keep no state between steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import engine
from .assembly import ClampPath, RopeModel, RopeState, assemble, clamp_at
from ..errors import SolverInputError


@dataclass(frozen=True, eq=False)
class StepResult:
    """One step of B ropes.

    Attributes
    ----------
    state : RopeState after the step
    start_rates : (B, N) ``q'_0``, the rates at the start of the step
    h : float, the step (s)
    iterations : int, linear solves made
    converged : (B,) bool, False where an iterative solve ran out of iterations
        or (implicit Euler) where the step failed even when split
    """

    state: RopeState
    start_rates: np.ndarray
    h: float
    iterations: int
    converged: np.ndarray

    @property
    def accelerations(self) -> np.ndarray:
        """(B, N) mean ``q''`` over the step, ``(q'_1 - q'_0) / h`` (what :func:`~game.solver.dynamics.clamp_reaction` wants)."""
        return (self.state.rates - self.start_rates) / self.h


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


class LinearlyImplicitEuler(Integrator):
    """First order, one linear solve per step, stable for stiff ropes at game steps.

    Parameters
    ----------
    settings : game.solver.dynamics.engine.EngineSettings
        Its rotation limit, splitting depth and energy guard (the sleep rule
        is the engine's, not a single step's).
    """

    name = "implicit-euler"
    order = 1

    def __init__(self, settings: engine.EngineSettings = engine.DEFAULT_SETTINGS):
        self.settings = settings

    def step(self, model, state, h, clamp, tip_force=None):
        # (a split step interpolates the clamp linearly between these ends)
        start, end = clamp_at(clamp, 0.0), clamp_at(clamp, h)
        forces = None if tip_force is None else np.asarray(tip_force, dtype=float).reshape(-1, 2)
        pushed = np.zeros(model.n_ropes, dtype=bool) if forces is None else (forces != 0.0).any(axis=1)
        still = start.still & end.still & np.all(start.position == end.position, axis=1) & (start.angle == end.angle)
        done = engine.step_group(model, state, start, end, h, forces, still & ~pushed, self.settings)
        return StepResult(done.state, state.rates, h, 1, done.ok)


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
            at = RopeState(q0 + 0.5 * h * vm, vm)
            parts = assemble(model, at, middle, tip_force, gyroscopic=engine.spinning(model, at, middle, h))
            residual = (parts.mass @ (vm - v0)[:, :, None]) - 0.5 * h * parts.force[:, :, None]
            matrix = parts.mass + (0.5 * h) * parts.damping + (0.25 * h * h) * parts.stiffness
            if parts.gyroscopic is not None:
                matrix -= (0.5 * h) * parts.gyroscopic
            delta = -np.linalg.solve(matrix, residual)[:, :, 0]
            vm = vm + delta
            iterations += 1
            converged = h * np.max(np.abs(delta * model.lengths), axis=1) <= self.tolerance
            if np.all(converged):
                break
        rates = 2.0 * vm - v0
        return StepResult(RopeState(q0 + h * vm, rates), v0, h, iterations, converged)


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
        cls = INTEGRATORS[name]
    except KeyError:
        raise SolverInputError(f"unknown integrator {name!r}; choose from {', '.join(INTEGRATORS)}") from None
    return cls()
