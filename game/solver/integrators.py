"""Time steppers for super-circle ropes, behind one interface.

Each integrator advances B ropes of the same N by one step ``h`` and declares
its ``order`` (tests measure it: log-log slope of the error against ``h``):

- :class:`LinearlyImplicitEuler` (``"implicit-euler"``, order 1): one
  linear solve per step, ``(M + h (C - G) + h^2 H) dv = h (f - h H v)``
  (``C = -df/dv`` of friction and drag, ``G = df/dv`` of the centripetal force),
  ``v += dv``, ``q += h v`` (Baraff-Witkin), with the unstable modes of H
  (if any) treated explicitly (:func:`stable_stiffness`). For a linear rope
  it is unconditionally stable and dissipative; it is the game's default at
  1/60 s. A lone rope that :mod:`game.solver.node_assembly` covers is
  assembled from Gauss nodes and solves the same system for the new rates,
  ``(M + h C + h^2 H) v_1 = (M + h C) v + h f``.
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
from functools import cached_property

import numpy as np

from . import node_assembly, small_linalg
from .dynamics import (
    Assembly,
    Clamp,
    ClampPath,
    RopeModel,
    RopeState,
    assemble,
    clamp_at,
    energy,
    energy_parts,
)
from .errors import SolverInputError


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
    linearized : (RopeState, Clamp, Assembly or NodeEvaluation), the configuration
        the step linearized about; :attr:`assembled` reads it
    """

    state: RopeState
    start_rates: np.ndarray
    h: float
    iterations: int
    converged: np.ndarray
    linearized: tuple[RopeState, Clamp, Assembly | node_assembly.NodeEvaluation]

    @cached_property
    def assembled(self) -> tuple[RopeState, Clamp, Assembly]:
        """(RopeState, Clamp, Assembly) the step linearized about, for a clamp reaction without another assembly."""
        state, clamp, parts = self.linearized
        if isinstance(parts, node_assembly.NodeEvaluation):
            parts = parts.assembly()
        return state, clamp, parts

    @cached_property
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


def stable_stiffness(stiffness: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """The stiffness with its unstable modes (negative curvature) removed, (B, N, N).

    A linearly implicit step treats the modes it is given implicitly; on a mode
    that falls (negative stiffness, a rope tipping over after leaving its
    stable rest) that gains energy, while treating it explicitly loses some
    (symplectic Euler on ``x'' = lambda x``: ``dE = -h^2 lambda (lambda x^2 + v1^2) / 2``).
    So negative eigenvalues of ``H x = lambda M x`` are set to zero, in the
    M-orthogonal modes where the 1-D argument holds mode by mode. One batched
    Cholesky factorization finds the ropes whose H is not positive definite
    (its factor is NaN); only those are decomposed. Call under
    ``numpy.errstate(invalid="ignore")`` (see :mod:`game.solver.small_linalg`).
    """
    last = small_linalg.cholesky(stiffness)[:, -1, -1]
    # the sum is NaN where any rope's factor is
    if not np.isnan(np.add.reduce(last)):
        return stiffness
    falling = np.isnan(last)
    which = np.flatnonzero(falling)
    lower = np.linalg.cholesky(mass[which])
    half = np.linalg.solve(lower, stiffness[which])
    scaled = np.linalg.solve(lower, np.swapaxes(half, 1, 2))  # L^-1 H L^-T, symmetric
    values, vectors = np.linalg.eigh(0.5 * (scaled + np.swapaxes(scaled, 1, 2)))
    back = lower @ vectors
    fixed = stiffness.copy()
    fixed[which] = (back * np.maximum(values, 0.0)[:, None, :]) @ np.swapaxes(back, 1, 2)
    return fixed


SPIN_LIMIT = 0.02
"""rad per step: below this bound on ``h |theta'|`` the centripetal force's
rate derivative changes a step by less than it costs to build, and is left out."""


def _spinning(model: RopeModel, state: RopeState, clamp: Clamp, h: float, turn_rates: np.ndarray | None = None) -> bool:
    """Whether any rope turns fast enough in one step for the gyroscopic matrix to matter.

    ``turn_rates`` (B,), ``sum |l q'|`` of the state, when the caller has it.
    """
    if turn_rates is None:
        turn_rates = np.add.reduce(np.abs(state.rates * model.lengths), axis=1)
    if not clamp.all_still:
        turn_rates = turn_rates + np.abs(clamp.angular_velocity)
    return bool(h * np.maximum.reduce(turn_rates) > SPIN_LIMIT)


class LinearlyImplicitEuler(Integrator):
    """First order, one linear solve per step, stable for stiff ropes at game steps.

    Parameters
    ----------
    rotation_limit : float
        Largest turn (rad) of any element in one step: a step that would turn
        one further is redone as two half steps (recursively, at most
        ``max_halvings`` times). The linearization is only as good as the
        step is small against the motion; a soft rope whipped by a shaken
        clamp spins at thousands of rad/s, and at game steps its centripetal
        terms would otherwise run away. Calm ropes never trigger it.
    max_halvings : int
        Depth limit of the halving (``2^max_halvings`` substeps at most).
    energy_guard : bool
        Where a rope's clamp is still and no external tip force acts, the step
        never raises its mechanical energy: the linear solve dissipates on
        every mode it linearizes, but the velocity terms (centripetal, the
        change of M along the step) are explicit and can add a little energy
        in violent motion (a rope falling over). Then the new rates are scaled
        down to the old energy, and should the new shape alone hold more
        energy, the step is shortened along its own direction (bisection). The
        check needs the assembly at the new state, which the next step reuses
        when it is called with the returned state and the same clamp object.
    """

    name = "implicit-euler"
    order = 1

    def __init__(self, energy_guard: bool = True, rotation_limit: float = 0.5, max_halvings: int = 6):
        if not rotation_limit > 0.0 or max_halvings < 0:
            raise SolverInputError("implicit-euler needs rotation_limit > 0 and max_halvings >= 0")
        self.energy_guard = bool(energy_guard)
        self.rotation_limit = float(rotation_limit)
        self.max_halvings = int(max_halvings)
        # (model, state, clamp, energy, node evaluation or None) of the last guarded step's result, by identity
        self._known: tuple | None = None
        # (state, sum |l q'| per rope) of the last step's result, for the next step's spin test
        self._turn_rates: tuple | None = None

    def step(self, model, state, h, clamp, tip_force=None):
        with np.errstate(invalid="ignore"):
            return self._adaptive(model, state, h, clamp, tip_force, self.max_halvings)

    def _adaptive(self, model, state, h, clamp, tip_force, halvings):
        result, bound = self._single(model, state, h, clamp, tip_force)
        # the largest sum of turn rates bounds the largest turn rate: most steps stop at it
        if halvings == 0 or h * bound <= self.rotation_limit:
            return result
        if h * np.abs(result.state.rates * model.lengths).max() <= self.rotation_limit:
            return result
        first = self._adaptive(model, state, 0.5 * h, clamp, tip_force, halvings - 1)
        second = self._adaptive(
            model, first.state, 0.5 * h, lambda dt: clamp_at(clamp, 0.5 * h + dt), tip_force, halvings - 1
        )
        return StepResult(
            second.state,
            state.rates,
            h,
            result.iterations + first.iterations + second.iterations,
            second.converged,
            second.linearized,
        )

    def _single(self, model, state, h, clamp, tip_force):
        """One step, and the largest ``sum_e |l_e q'_e|`` (rad/s) of a rope after it."""
        end = clamp_at(clamp, h)
        known_rates = self._turn_rates
        spinning = _spinning(model, state, end, h, known_rates[1] if known_rates and known_rates[0] is state else None)
        evaluation = self._nodes(model, state, end, spinning, tip_force)
        if evaluation is not None:
            guarded = self._guarded(clamp, end, tip_force)
            return self._lone(model, state, h, end, evaluation, guarded is not None and bool(guarded[0]), spinning)
        parts = assemble(model, state, end, tip_force, gyroscopic=spinning)
        v = state.rates
        stiffness = stable_stiffness(parts.stiffness, parts.mass)
        matrix = parts.mass + (h * h) * stiffness
        if model.constants.damped:
            matrix += h * parts.damping
        if parts.gyroscopic is not None:
            matrix -= h * parts.gyroscopic
        rhs = parts.force - h * (stiffness @ v[:, :, None])[:, :, 0]
        rates = v + small_linalg.solve(matrix, h * rhs)
        new = RopeState(state.curvatures + h * rates, rates)
        guarded = self._guarded(clamp, end, tip_force)
        if guarded is not None and guarded.any():
            new = self._guard(model, state, new, end, None if guarded is end.still and end.all_still else guarded)
        sums = np.add.reduce(np.abs(new.rates * model.lengths), axis=1)
        self._turn_rates = (new, sums)
        result = StepResult(new, v, h, 1, model.constants.all_ropes, (state, end, parts))
        return result, np.maximum.reduce(sums)

    def _guarded(self, clamp, end, tip_force):
        """(B,) bool, the ropes whose step must not raise their energy, or None for none.

        Those of a clamp still over the whole step (``end.still``, read-only),
        not pulled at the tip.
        """
        if not self.energy_guard or not (isinstance(clamp, Clamp) or clamp_at(clamp, 0.0).all_still):
            return None
        if tip_force is None:
            return end.still
        return end.still & ~(np.asarray(tip_force) != 0.0).any(axis=1)

    def _lone(self, model, state, h, clamp, evaluation, guard, spinning):
        """:meth:`_single` of a lone rope at a still clamp assembled from nodes, in (N,)-shaped arithmetic.

        The same step as the batched path (a test compares them); for one
        rope every numpy call is most of its own cost, so this path makes
        fewer: no batch axes, and the energy check in Python floats.
        """
        stiffness, v = evaluation.stiffness, state.rates[0]
        last = small_linalg.cholesky(stiffness)[-1, -1]
        if last != last:  # NaN: H is not positive definite
            stiffness = stable_stiffness(stiffness[None], evaluation.mass[None])[0]
        matrix = evaluation.mass + (h * h) * stiffness
        # (M + h (C - G) + h^2 H) q'_1 = (M + h (C - G)) q' + h f: the batched path's system for
        # the new rates themselves, whose right-hand side reuses the evaluation's M q'
        rhs = h * evaluation.force
        rhs += evaluation.momentum
        if model.constants.damped:
            damping = model.constants.friction[0]
            matrix += h * damping
            rhs += h * (damping @ v)
        if spinning:
            gyroscopic = evaluation.gyroscopic
            matrix -= h * gyroscopic
            rhs -= h * (gyroscopic @ v)
        rates = small_linalg.solve(matrix, rhs)
        new = RopeState((state.curvatures[0] + h * rates)[None], rates[None])
        sums = np.abs(new.rates) @ model.lengths[0]
        if guard:
            known = self._remembered(model, state, clamp)
            if known is not None:
                budget = known[3][0]
            else:
                budget = float(energy(model, state, clamp)[0])
            # the evaluation of the new state is the next step's: with the rate derivative if that spins
            after = self._nodes(model, new, clamp, h * sums[0] > SPIN_LIMIT)
            total = None if after is None else after.potential + after.kinetic
            if total is not None and total <= budget + 1e-13 * abs(budget):
                self._known = (model, new, clamp, np.array((total,)), after)
            else:
                new = self._guard(model, state, new, clamp, None, after)
                sums = np.abs(new.rates) @ model.lengths[0]
        self._turn_rates = (new, sums)
        result = StepResult(new, state.rates, h, 1, model.constants.all_ropes, (state, clamp, evaluation))
        return result, sums[0]

    def _remembered(self, model, state, clamp):
        """What the last guarded step remembered of its result (see ``_known``) if it is this state, else None."""
        known = self._known
        if known is not None and known[0] is model and known[1] is state and known[2] is clamp:
            return known
        return None

    def _nodes(self, model, state, clamp, gyroscopic=False, tip_force=None):
        """:func:`~game.solver.node_assembly.evaluate` of a lone rope at a still clamp, or None.

        The last guarded step's evaluation of its result (made without a tip
        force) is reused by identity when it has the rate derivative or
        ``gyroscopic`` is False, and there is no tip force.
        """
        known = None if tip_force is not None else self._remembered(model, state, clamp)
        if known is not None and (known[4] is None or not gyroscopic or known[4].gyroscopic is not None):
            return known[4]
        if not clamp.all_still:
            return None
        return node_assembly.evaluate(model, state, clamp, gyroscopic, None if tip_force is None else np.asarray(tip_force, dtype=float))

    def _guard(self, model, old, new, clamp, guarded, evaluation=None):
        """``new``, or where a guarded rope gained energy, its rates scaled back.

        ``guarded`` (B,) bool, or None for all ropes; ``evaluation``, the node
        evaluation of ``new`` when the caller has made it.
        """
        known = self._remembered(model, old, clamp)
        if known is not None:
            budget = known[3]
        else:
            budget = energy(model, old, clamp)
        # round-off of an energy is a few ulps of its largest term; a gain
        # below this is noise, not the integrator
        slack = 1e-13 * np.abs(budget)
        if evaluation is None:
            evaluation = self._nodes(model, new, clamp)
        if evaluation is None:
            potential, kinetic = energy_parts(model, new, clamp)
        else:
            potential, kinetic = np.array((evaluation.potential,)), np.array((evaluation.kinetic,))
        total = potential + kinetic
        gaining = total > budget + slack
        if guarded is not None:
            gaining &= guarded
        if not np.logical_or.reduce(gaining):
            self._known = (model, new, clamp, total, evaluation)
            return new
        room = np.clip(budget - potential, 0.0, None)
        scale = np.where(gaining, np.sqrt(room / np.maximum(kinetic, np.finfo(float).tiny)), 1.0)
        scale = np.minimum(scale, 1.0)
        rates = new.rates * scale[:, None]
        curvatures = new.curvatures
        stuck = gaining & (potential > budget + slack)
        if np.any(stuck):
            curvatures, rates = self._shorten(model, old, new, clamp, budget + slack, stuck)
        guarded_state = RopeState(curvatures, rates)
        self._known = (model, guarded_state, clamp, energy(model, guarded_state, clamp), None)
        return guarded_state

    def _shorten(self, model, old, new, clamp, limit, stuck):
        """Bisection on the fraction of the step for the ropes whose new shape exceeds the budget."""
        low, high = np.zeros(model.n_ropes), np.ones(model.n_ropes)
        for _ in range(30):
            middle = 0.5 * (low + high)
            trial = RopeState(
                old.curvatures + middle[:, None] * (new.curvatures - old.curvatures), middle[:, None] * new.rates
            )
            over = energy(model, trial, clamp) > limit
            high = np.where(over, middle, high)
            low = np.where(over, low, middle)
        fraction = np.where(stuck, low, 1.0)[:, None]
        return old.curvatures + fraction * (new.curvatures - old.curvatures), fraction * new.rates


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
            parts = assemble(model, at, middle, tip_force, gyroscopic=_spinning(model, at, middle, h))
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
        return StepResult(RopeState(q0 + h * vm, rates), v0, h, iterations, converged, (at, middle, parts))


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
