"""Many ropes, of any N, advanced together: one array step per N, and sleep.

:class:`RopeBatch` owns the state of R ropes (indices ``0 .. R-1`` in the
order given). Ropes with the same element count form a group stepped by one
integrator call on stacked arrays; there is no Python loop over ropes.

Sleep. A rope whose clamp is still, with no tip force, whose shape moves by
less than ``sleep_speed`` (rad/s per element) and accelerates by less than
``sleep_speed`` per second for ``sleep_steps`` steps in a row falls asleep: it
is left out of the arrays the step works on (it costs nothing) and its state
is kept bit for bit, residual rates included, so waking resumes it exactly
where it stopped. It wakes when its clamp moves or is moved, when a tip force
or impulse is applied, or on :meth:`RopeBatch.wake`.

Coupling API (for the world): :meth:`RopeBatch.set_clamp` (the clamp follows a
body point: position, angle and their rates), :meth:`RopeBatch.tip_coupling`
(tip position, velocity and the inverse effective mass ``W = J M^-1 J^T``),
:meth:`RopeBatch.apply_tip_impulse` (``q' += M^-1 J^T P``) and
:meth:`RopeBatch.reaction` (force and torque the clamp exerts on the rope over
the last step; the body gets the opposite).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from .dynamics import Clamp, RopeModel, RopeState, clamp_reaction, energy, tip_coupling
from .errors import SolverInputError
from .integrators import DEFAULT_INTEGRATOR, INTEGRATORS, Integrator, integrator as make_integrator

DEFAULT_SLEEP_SPEED = 1e-7
"""rad/s (per element, ``|l_i kappa_i'|``): below it, and the same in rad/s^2, a rope is still."""
DEFAULT_SLEEP_STEPS = 30


@dataclass(frozen=True, eq=False)
class BatchTip:
    """Tip coupling quantities of k ropes (any N), in the order asked.

    Attributes
    ----------
    position : (k, 2) world tip positions (unit)
    velocity : (k, 2) tip velocities (unit / s)
    inverse_mass : (k, 2, 2) ``W = J(L) M^-1 J(L)^T`` (1 / mass)
    """

    position: np.ndarray
    velocity: np.ndarray
    inverse_mass: np.ndarray


class _Group:
    """The ropes of one N: model, state and the integrator that steps them."""

    def __init__(self, members: np.ndarray, model: RopeModel, state: RopeState, stepper: Integrator):
        self.members = members
        self.model = model
        self.state = state
        self.stepper = stepper
        self.mobility = np.zeros((members.size, model.n_arcs, 2))
        self.mobility_valid = np.zeros(members.size, dtype=bool)
        self.clamp: Clamp | None = None  # cached Clamp of all members, rebuilt when a clamp changes


class RopeBatch:
    """R ropes stepped together (see the module docstring).

    Parameters
    ----------
    rods : sequence of rods (``game.solver.rod.Rod`` or alike), any N
    integrator : str, a name of :data:`~game.solver.integrators.INTEGRATORS`
    damping, drag : float or (R,), internal friction gamma (s) and air drag nu
    sleep : bool, let still ropes sleep
    sleep_speed : float, rad/s, see the module docstring
    sleep_steps : int, steps in a row below the speed before sleeping
    reactions : bool, compute the clamp reactions at every step (for two-way coupling)
    """

    def __init__(
        self,
        rods: Sequence[Any],
        *,
        integrator: str = DEFAULT_INTEGRATOR,
        damping: Any = 0.0,
        drag: Any = 0.0,
        sleep: bool = True,
        sleep_speed: float = DEFAULT_SLEEP_SPEED,
        sleep_steps: int = DEFAULT_SLEEP_STEPS,
        reactions: bool = False,
    ):
        rods = list(rods)
        if not rods:
            raise SolverInputError("a batch needs at least one rod")
        if integrator not in INTEGRATORS:
            make_integrator(integrator)  # raises the one-line error
        count = len(rods)
        damping = np.broadcast_to(np.asarray(damping, dtype=float), (count,))
        drag = np.broadcast_to(np.asarray(drag, dtype=float), (count,))
        self.n_ropes = count
        self.n_arcs = np.array([rod.curve.n_arcs for rod in rods])
        self.sleep = bool(sleep)
        self.sleep_speed = float(sleep_speed)
        self.sleep_steps = int(sleep_steps)
        self.reactions = bool(reactions)
        fixed = Clamp.of_rods(rods)
        self._clamp = {name: np.array(getattr(fixed, name)) for name in _CLAMP_NAMES}
        self._tip_force = np.zeros((count, 2))
        self._asleep = np.zeros(count, dtype=bool)
        self._quiet = np.zeros(count, dtype=int)
        self._reaction_force = np.zeros((count, 2))
        self._reaction_torque = np.zeros(count)
        self._group_of = np.zeros(count, dtype=int)
        self._slot = np.zeros(count, dtype=int)
        self._groups: list[_Group] = []
        for n in sorted(set(self.n_arcs.tolist())):
            members = np.flatnonzero(self.n_arcs == n)
            chosen = [rods[i] for i in members]
            model = RopeModel.from_rods(chosen, damping=damping[members], drag=drag[members])
            self._group_of[members] = len(self._groups)
            self._slot[members] = np.arange(members.size)
            self._groups.append(_Group(members, model, RopeState.at_rest(chosen), INTEGRATORS[integrator]()))
        self.steps_taken = 0
        self.rope_steps = 0  # rope-steps actually computed (sleepers excluded)

    # ------------------------------------------------------------- access
    def _indices(self, indices: Any) -> np.ndarray:
        array = np.atleast_1d(np.asarray(indices, dtype=int))
        if array.size and (array.min() < 0 or array.max() >= self.n_ropes):
            raise SolverInputError(f"rope index out of range 0..{self.n_ropes - 1}")
        return array

    def state(self, index: int) -> RopeState:
        """The state (1, N) of one rope."""
        group = self._groups[self._group_of[index]]
        return group.state.take(np.array([self._slot[index]]))

    def set_state(self, index: int, curvatures: Any, rates: Any = None) -> None:
        """Replace one rope's curvatures (and rates, default zero); wakes it."""
        group = self._groups[self._group_of[index]]
        slot = self._slot[index]
        n = group.model.n_arcs
        curvatures = np.asarray(curvatures, dtype=float).reshape(-1)
        rates = np.zeros(n) if rates is None else np.asarray(rates, dtype=float).reshape(-1)
        if curvatures.size != n or rates.size != n or not np.all(np.isfinite(curvatures)) or not np.all(np.isfinite(rates)):
            raise SolverInputError(f"rope {index} needs {n} finite curvatures and rates")
        new_curvatures, new_rates = group.state.curvatures.copy(), group.state.rates.copy()
        new_curvatures[slot], new_rates[slot] = curvatures, rates
        group.state = RopeState(new_curvatures, new_rates)
        group.mobility_valid[slot] = False
        self.wake(index)

    @property
    def awake(self) -> np.ndarray:
        """(R,) bool, which ropes the next step will compute."""
        return ~self._asleep

    def wake(self, indices: Any) -> None:
        """Wake ropes (they sleep again once still for ``sleep_steps`` steps)."""
        indices = self._indices(indices)
        self._asleep[indices] = False
        self._quiet[indices] = 0

    def energy(self, indices: Any = None) -> np.ndarray:
        """(k,) total mechanical energy of ropes (all by default)."""
        indices = np.arange(self.n_ropes) if indices is None else self._indices(indices)
        out = np.empty(indices.size)
        for group, positions, slots in self._by_group(indices):
            sub = group.model.take(slots)
            out[positions] = energy(sub, group.state.take(slots), self._clamp_of(indices[positions]))
        return out

    # ------------------------------------------------------------- inputs
    def set_clamp(
        self,
        indices: Any,
        position: Any,
        angle: Any,
        velocity: Any = 0.0,
        angular_velocity: Any = 0.0,
        acceleration: Any = 0.0,
        angular_acceleration: Any = 0.0,
    ) -> None:
        """Where the clamps of ropes are and how they move (k,2) / (k,) each, broadcast.

        A clamp that moves or is moved wakes its rope.
        """
        indices = self._indices(indices)
        new = Clamp(
            np.broadcast_to(np.asarray(position, dtype=float), (indices.size, 2)),
            np.broadcast_to(np.asarray(angle, dtype=float), (indices.size,)),
            np.broadcast_to(np.asarray(velocity, dtype=float), (indices.size, 2)),
            np.broadcast_to(np.asarray(angular_velocity, dtype=float), (indices.size,)),
            np.broadcast_to(np.asarray(acceleration, dtype=float), (indices.size, 2)),
            np.broadcast_to(np.asarray(angular_acceleration, dtype=float), (indices.size,)),
        )
        changed = ~new.still
        changed |= np.any(new.position != self._clamp["position"][indices], axis=1)
        changed |= new.angle != self._clamp["angle"][indices]
        for name in _CLAMP_NAMES:
            self._clamp[name][indices] = getattr(new, name)
        for group in {self._group_of[i] for i in indices.tolist()}:
            self._groups[group].clamp = None
        if np.any(changed):
            self.wake(indices[changed])

    def set_tip_force(self, indices: Any, forces: Any) -> None:
        """External tip forces (k, 2) held until changed; a nonzero one wakes its rope."""
        indices = self._indices(indices)
        forces = np.broadcast_to(np.asarray(forces, dtype=float), (indices.size, 2))
        if not np.all(np.isfinite(forces)):
            raise SolverInputError("tip forces must be finite")
        self._tip_force[indices] = forces
        loaded = np.any(forces != 0.0, axis=1)
        if np.any(loaded):
            self.wake(indices[loaded])

    # --------------------------------------------------------------- step
    def step(self, h: float) -> int:
        """Advance every awake rope by ``h`` seconds; returns how many were computed."""
        if not h > 0.0:
            raise SolverInputError("the time step must be > 0")
        computed = 0
        for group in self._groups:
            members = group.members
            awake = ~self._asleep[members]
            if not np.any(awake):
                continue
            everyone = bool(np.all(awake))
            slots = np.arange(members.size) if everyone else np.flatnonzero(awake)
            ropes = members[slots]
            if everyone:
                model, state = group.model, group.state
                if group.clamp is None:
                    group.clamp = self._clamp_of(members)
                clamp = group.clamp
            else:
                model, state, clamp = group.model.take(slots), group.state.take(slots), self._clamp_of(ropes)
            forces = self._tip_force[ropes]
            loaded = np.any(forces != 0.0, axis=1)
            result = group.stepper.step(model, state, h, clamp, forces if np.any(loaded) else None)
            if everyone:
                group.state = result.state
            else:
                curvatures, rates = group.state.curvatures.copy(), group.state.rates.copy()
                curvatures[slots], rates[slots] = result.state.curvatures, result.state.rates
                group.state = RopeState(curvatures, rates)
            group.mobility_valid[slots] = False
            if self.reactions:
                at, at_clamp, parts = result.assembled
                force, torque = clamp_reaction(
                    model, at, at_clamp, result.accelerations, forces if np.any(loaded) else None, parts
                )
                self._reaction_force[ropes], self._reaction_torque[ropes] = force, torque
            if self.sleep:
                self._update_sleep(model, ropes, result, clamp.still & ~loaded)
            computed += slots.size
        self.steps_taken += 1
        self.rope_steps += computed
        return computed

    def _update_sleep(self, model: RopeModel, ropes: np.ndarray, result, free: np.ndarray) -> None:
        speed = np.max(np.abs(result.state.rates * model.lengths), axis=1)
        accel = np.max(np.abs(result.accelerations * model.lengths), axis=1)
        quiet = free & (speed <= self.sleep_speed) & (accel <= self.sleep_speed)
        self._quiet[ropes] = np.where(quiet, self._quiet[ropes] + 1, 0)
        self._asleep[ropes] = self._quiet[ropes] >= self.sleep_steps

    # ----------------------------------------------------------- coupling
    def tip_coupling(self, indices: Any) -> BatchTip:
        """Tip position, velocity and inverse effective mass of ropes, at their current state."""
        indices = self._indices(indices)
        position, velocity = np.empty((indices.size, 2)), np.empty((indices.size, 2))
        inverse = np.empty((indices.size, 2, 2))
        for group, positions, slots in self._by_group(indices):
            ropes = indices[positions]
            sub, state, clamp = group.model.take(slots), group.state.take(slots), self._clamp_of(ropes)
            coupling = tip_coupling(sub, state, clamp)
            group.mobility[slots], group.mobility_valid[slots] = coupling.mobility, True
            position[positions] = coupling.position
            velocity[positions] = coupling.velocity
            inverse[positions] = coupling.inverse_mass
        return BatchTip(position, velocity, inverse)

    def apply_tip_impulse(self, indices: Any, impulses: Any) -> None:
        """Impulses (k, 2) (force x s) at the tips: ``q' += M^-1 J(L)^T P``; wakes the ropes.

        Uses the mobility of the last :meth:`tip_coupling` when the shape has
        not changed since (an impulse changes rates, not the shape).
        """
        indices = self._indices(indices)
        impulses = np.broadcast_to(np.asarray(impulses, dtype=float), (indices.size, 2))
        if not np.all(np.isfinite(impulses)):
            raise SolverInputError("tip impulses must be finite")
        for group, positions, slots in self._by_group(indices):
            stale = ~group.mobility_valid[slots]
            if np.any(stale):
                self.tip_coupling(indices[positions][stale])
            change = np.einsum("bnk,bk->bn", group.mobility[slots], impulses[positions])
            rates = group.state.rates.copy()
            np.add.at(rates, slots, change)
            group.state = RopeState(group.state.curvatures, rates)
        self.wake(indices)

    def reaction(self, indices: Any) -> tuple[np.ndarray, np.ndarray]:
        """Force (k, 2) and torque (k,) the clamps exerted on the ropes in the last step.

        Needs ``reactions=True``; a body carrying a clamp receives the opposite.
        Sleeping ropes keep the reaction of their last computed step (static).
        """
        if not self.reactions:
            raise SolverInputError("this batch was made without reactions=True")
        indices = self._indices(indices)
        return self._reaction_force[indices].copy(), self._reaction_torque[indices].copy()

    # ------------------------------------------------------------ helpers
    def _clamp_of(self, ropes: np.ndarray) -> Clamp:
        return Clamp._trusted(*(self._clamp[name][ropes] for name in _CLAMP_NAMES))

    def _by_group(self, indices: np.ndarray):
        groups = self._group_of[indices]
        for number in np.unique(groups):
            positions = np.flatnonzero(groups == number)
            yield self._groups[number], positions, self._slot[indices[positions]]


_CLAMP_NAMES = ("position", "angle", "velocity", "angular_velocity", "acceleration", "angular_acceleration")
