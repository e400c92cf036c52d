"""A solver rope living in the world: its rod, its state, its clamp, and the batched step.

All rope physics is the solver's (:mod:`game.solver.dynamics`); this module
only keeps one rope's state between substeps and offers what the coupling
needs (:mod:`game.sim.coupling`): tip position, velocity and inverse
effective mass, impulses at the tip, position shifts of the tip, the clamp
reaction.

:func:`step_ropes` advances every awake rope of the world in one solver call
per group of equal N (the solver batches ropes of one N). A rope falls asleep
when its clamp is still, nothing holds or pulls its tip and its rates stay
below :data:`SLEEP_RATE` for :data:`SLEEP_SUBSTEPS` substeps; asleep it is not
stepped (on a static body its clamp is not even read), and any impulse, state
change or clamp motion wakes it. A solver step that fails is retried in halves
and quarters; a rope it still cannot follow is put back at rest in its drawn
shape and flagged :attr:`Rope.snapped`.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import fields
from typing import Sequence

import numpy as np

from game.solver.curve import ArcCurve
from game.solver.dynamics import (
    Clamp,
    RopeModel,
    RopeState,
    TipCoupling,
    apply_tip_impulse,
    clamp_reaction,
    energy,
    tip_coupling,
    tip_motion,
)
from game.solver import small_linalg
from game.solver.rope_model import frozen
from game.solver.integrators import LinearlyImplicitEuler

from .coupling import AnchorPoint, ClampMotion

_INTEGRATOR = LinearlyImplicitEuler()
_MODEL_FIELDS = tuple(f.name for f in fields(RopeModel))
_CLAMP_FIELDS = tuple(f.name for f in fields(Clamp))
#: a rope whose fastest curvature rate times its length (rad/s) stays below this ...
SLEEP_RATE = 1e-6
#: ... for this many substeps in a row, with a still clamp and a free tip, sleeps
SLEEP_SUBSTEPS = 30
#: fastest element turning rate (rad/s, ``|l_i kappa_i'|``) a healthy step may give
MAX_TURN_RATE = 2000.0
#: times a failing step is halved before the rope is reset to its rest
MAX_SPLITS = 2


def _clamps(motions: Sequence[ClampMotion]) -> Clamp:
    """The solver's clamp of several ropes, shape (B,).

    Every substep builds one: the values go into one array checked at once
    (a non-finite one gets the validating constructor and its error).
    """
    values = np.array([motion.as_row() for motion in motions], dtype=float)
    columns = [values[:, 0:2], values[:, 2], values[:, 3:5], values[:, 5], values[:, 6:8], values[:, 8]]
    if not np.isfinite(values).all():
        return Clamp(*columns)
    return Clamp._trusted(*(frozen(column.copy()) for column in columns))


class Rope:
    """One rope: ``rod`` (from :func:`game.solver.rest_rod`) clamped at ``clamp``.

    Parameters
    ----------
    rod : the stable rod (its curve is the rest shape)
    clamp : AnchorPoint
    damping : float
        Internal friction gamma (s).
    drag : float
        Air drag nu (mass/(px s)).

    Attributes
    ----------
    held : bool
        Set by the world while a :class:`~game.sim.coupling.TipLink` holds the tip.
    asleep : bool
    """

    def __init__(self, rod, clamp: AnchorPoint, *, damping: float = 0.0, drag: float = 0.0):
        self.rod = rod
        self.clamp = clamp
        # A rod made for a tip load (loaded statics) gets that load from the
        # body holding it, through the tip constraint: not as a constant force.
        self.model = RopeModel(
            lengths=rod.curve.lengths[None], ei=[rod.ei], rho_s=[rod.rho_s], gravity=rod.gravity[None],
            natural_curvatures=rod.natural_curvatures[None], tip_load=np.zeros((1, 2)), damping=[damping], drag=[drag],
        )
        self.state = RopeState.at_rest([rod])
        self.motion = clamp.motion(1.0)
        self.held = False
        self.asleep = False
        self.calm_substeps = 0
        self.tip_force = np.zeros(2)
        self.snapped = False
        self._coupling = None
        self._clamp: Clamp | None = None
        self._implicit: tuple[np.ndarray, np.ndarray] | None = None
        self._reaction: tuple[np.ndarray, float] | None = None

    # ------------------------------------------------------------- reading
    @property
    def curvatures(self) -> np.ndarray:
        """Current curvatures (N,), 1/px."""
        return self.state.curvatures[0]

    @property
    def rates(self) -> np.ndarray:
        """Current curvature rates (N,), 1/(px s)."""
        return self.state.rates[0]

    def shape(self) -> ArcCurve:
        """The rope's centre line now: clamp pose now, curvatures now."""
        return ArcCurve(self.motion.position, self.motion.angle, self.curvatures, self.rod.curve.lengths)

    def energy(self) -> float:
        """Kinetic plus potential energy (mass px^2/s^2)."""
        return float(energy(self.model, self.state, self._clamp_now())[0])

    def _clamp_now(self) -> Clamp:
        if self._clamp is None:
            self._clamp = _clamps([self.motion])
        return self._clamp

    def _tip(self):
        if self._coupling is None:
            if self._implicit is not None:
                # The step was implicit: an impulse at its end moves the rope
                # as the step's own matrix says (see _implicit_mobility); only
                # the tip's kinematics are left to compute.
                mobility, inverse_mass = self._implicit
                motion = tip_motion(self.model, self.state, self._clamp_now())
                coupling = TipCoupling(motion.position, motion.velocity, inverse_mass[None], mobility[None])
            else:
                coupling = tip_coupling(self.model, self.state, self._clamp_now())
            self._coupling = coupling
        return self._coupling

    def tip_position(self) -> np.ndarray:
        return self._tip().position[0]

    def tip_velocity(self) -> np.ndarray:
        return self._tip().velocity[0]

    def tip_inverse_mass(self) -> np.ndarray:
        """The tip's inverse effective mass (2, 2): ``J A^-1 J^T`` after an implicit step, else ``J M^-1 J^T``."""
        return self._tip().inverse_mass[0]

    # ------------------------------------------------------------- writing
    def _set(self, state: RopeState, *, wake: bool = True) -> None:
        self.state = state
        self._coupling = None
        if wake:
            self.asleep = False
            self.calm_substeps = 0

    def apply_tip_impulse(self, impulse: np.ndarray) -> None:
        """An impulse (2,) at the tip changes the rates by ``M^-1 J^T P``."""
        coupling = self._tip()
        self._set(apply_tip_impulse(self.state, coupling, impulse[None]))
        # The tip velocity is linear in the rates; nothing else moved.
        self._coupling = TipCoupling(
            coupling.position, coupling.velocity + coupling.inverse_mass @ impulse, coupling.inverse_mass,
            coupling.mobility,
        )

    def shift_tip(self, shift: np.ndarray) -> None:
        """Move the curvatures by ``M^-1 J^T shift`` (the tip moves by about ``W shift``), rates untouched."""
        mobility = self._tip().mobility[0]
        self._set(RopeState(self.state.curvatures + (mobility @ shift)[None], self.state.rates))

    def reset(self, curvatures, rates=None) -> None:
        """Put the rope in another state (curvatures (N,), rates (N,) default zero), awake."""
        curvatures = np.asarray(curvatures, dtype=float).reshape(1, -1)
        rates = np.zeros_like(curvatures) if rates is None else np.asarray(rates, dtype=float).reshape(1, -1)
        self._implicit = None
        self._set(RopeState(curvatures, rates))

    def apply_clamp_reaction(self) -> None:
        """Push the last step's clamp reaction onto a dynamic anchor body."""
        if self._reaction is not None:
            force, torque = self._reaction
            self.clamp.apply_reaction(-force, -torque)

    def _after_step(self, state: RopeState, motion: ClampMotion, h: float) -> None:
        previous = self.state
        self.motion = motion
        self._clamp = None
        self._set(state, wake=False)
        if self.clamp.dynamic:
            accelerations = (state.rates - previous.rates) / h
            force, torque = clamp_reaction(
                self.model, state, self._clamp_now(), accelerations, self.tip_force[None]
            )
            self._reaction = (force[0], float(torque[0]))


def _implicit_mobility(result, h: float, rows: list[int]) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """``A^-1 J^T`` (N, 2) and ``J A^-1 J^T`` (2, 2) of held ropes, ``A = M + h C + h^2 H`` the step's matrix.

    A body holding the tip is a load the implicit step did not see. Its
    impulse, applied after the step, should move the rope as the step would
    have had the load been in it: through ``A``, not ``M``. With ``M`` alone a
    light, stiff rope tip (``h^2 H`` much larger than ``M``) would answer every
    correction with a large spurious velocity that the next projection then
    destroys, draining energy from the motion (a bungee that creeps instead of
    bouncing).
    """
    if not rows or result is None or getattr(result, "assembled", None) is None:
        return {}
    if result.iterations != 1:
        # the solver halved the step: its last assembly belongs to a shorter step than h
        return {}
    parts = result.assembled[2]
    if parts.stiffness is None:
        return {}
    index = slice(None) if len(rows) == parts.mass.shape[0] else np.array(rows)
    # without the step's gyroscopic part: W = J A^-1 J^T must stay symmetric
    # positive definite for the tip constraint's impulses
    matrix = parts.mass[index] + (h * h) * parts.stiffness[index]
    if parts.model.constants.damped:
        matrix += h * parts.damping[index]
    jacobian = parts.tip_jacobian[index]
    with np.errstate(invalid="ignore"):
        mobility = small_linalg.solve_columns(matrix, np.swapaxes(jacobian, 1, 2))
    if not np.all(np.isfinite(mobility)):
        return {}
    inverse_mass = jacobian @ mobility
    return {row: (mobility[k], inverse_mass[k]) for k, row in enumerate(rows)}


def _healthy(state: RopeState, lengths: np.ndarray) -> np.ndarray:
    """(B,) finite curvatures and turn rates no faster than :data:`MAX_TURN_RATE` (a NaN rate fails the comparison)."""
    fastest = np.abs(state.rates * lengths).max(axis=1)
    return np.isfinite(state.curvatures).all(axis=1) & (fastest <= MAX_TURN_RATE)


def _integrate(model: RopeModel, state: RopeState, h: float, path, forces, depth: int = 0):
    """One solver step; where it fails (raises, NaN, absurd rates), two half steps, down to quarter steps.

    Returns the new state, which ropes (B,) it is good for, and the solver's
    step result when one whole step did it (else None).
    """
    try:
        with np.errstate(all="ignore"):
            result = _INTEGRATOR.step(model, state, h, path, forces)
        new = result.state
        ok = _healthy(new, model.lengths)
    except (np.linalg.LinAlgError, FloatingPointError, ValueError):
        result, new, ok = None, state, np.zeros(model.n_ropes, dtype=bool)
    if np.all(ok) or depth >= MAX_SPLITS:
        return new, ok, (result if depth == 0 else None)
    half = 0.5 * h
    middle, ok_first, _ = _integrate(model, state, half, path, forces, depth + 1)
    later = path if isinstance(path, Clamp) else (lambda dt: path(half + dt))
    end, ok_second, _ = _integrate(model, middle, half, later, forces, depth + 1)
    return end, ok_first & ok_second, None


def step_ropes(ropes: Sequence[Rope], h: float) -> None:
    """Advance the awake ropes by ``h`` seconds, batched by N, clamps read from their bodies."""
    groups: dict[int, list[tuple[Rope, ClampMotion]]] = defaultdict(list)
    for rope in ropes:
        if rope.asleep and rope.clamp.static and not rope.held and not np.any(rope.tip_force):
            continue  # a static clamp never moves: a sleeping rope on it costs nothing
        motion = rope.clamp.motion(h)
        if rope.asleep and motion.still and not rope.held and not np.any(rope.tip_force):
            rope.motion, rope._clamp = motion, None
            continue
        groups[rope.rod.n_arcs].append((rope, motion))
    for members in groups.values():
        _step_group(members, h)


_GROUP_MODELS: dict[tuple, RopeModel] = {}


def _group_model(ropes: list[Rope]) -> RopeModel:
    """The stacked model of a group, built once per set of ropes (validation is not free)."""
    key = tuple(ropes)
    model = _GROUP_MODELS.get(key)
    if model is None:
        if len(ropes) == 1:
            model = ropes[0].model
        else:
            model = RopeModel(*(np.concatenate([getattr(r.model, name) for r in ropes]) for name in _MODEL_FIELDS))
        if len(_GROUP_MODELS) >= 16:
            _GROUP_MODELS.clear()
        _GROUP_MODELS[key] = model
    return model


def _same_still_clamp(start: Clamp, end: Clamp) -> bool:
    """Both clamps still and at the same place and angle (then one of them serves the whole step)."""
    return bool(
        start.all_still
        and end.all_still
        and np.array_equal(start.position, end.position)
        and np.array_equal(start.angle, end.angle)
    )


def _step_group(members: list[tuple[Rope, ClampMotion]], h: float) -> None:
    ropes = [rope for rope, _ in members]
    model = _group_model(ropes)
    if len(ropes) == 1:
        state = ropes[0].state
    else:
        state = RopeState(
            np.concatenate([r.state.curvatures for r in ropes]), np.concatenate([r.state.rates for r in ropes])
        )
    # The integrator wants the clamp over the step: it moves from where the
    # body was (the rope's last motion) to where pymunk has put it.
    # (a lone rope's clamps are reused: building a validated Clamp is not free)
    start = ropes[0]._clamp_now() if len(ropes) == 1 else _clamps([rope.motion for rope in ropes])
    end = _clamps([motion for _, motion in members])
    if _same_still_clamp(start, end):
        # a clamp that has not moved: the same object over and over, so that the
        # solver's remembered shapes and energies of the last substep are found again
        clamp_path = end = start
    else:

        def clamp_path(dt: float) -> Clamp:
            if dt == h:
                return end
            w = dt / h
            return Clamp._trusted(*((1.0 - w) * getattr(start, f) + w * getattr(end, f) for f in _CLAMP_FIELDS))

    forces = np.array([rope.tip_force for rope in ropes])
    new_state, ok, result = _integrate(model, state, h, clamp_path, forces if np.any(forces) else None)
    implicit = _implicit_mobility(result, h, [i for i, rope in enumerate(ropes) if rope.held and ok[i]])
    for index, (rope, motion) in enumerate(members):
        rope._implicit = implicit.get(index)
        if ok[index] and len(ropes) == 1:
            own = new_state
        elif ok[index]:
            own = RopeState(new_state.curvatures[index : index + 1], new_state.rates[index : index + 1])
        else:
            # The solver could not follow this rope even in quarter steps:
            # it springs back to its rest shape and lets go of whatever it held.
            own = RopeState.at_rest([rope.rod])
            rope.snapped = True
        rope._after_step(own, motion, h)
        if len(ropes) == 1:
            rope._clamp = end
        calm = motion.still and not rope.held
        calm = calm and float(np.max(np.abs(rope.rates))) * rope.rod.curve.total_length < SLEEP_RATE
        rope.calm_substeps = rope.calm_substeps + 1 if calm else 0
        rope.asleep = rope.calm_substeps >= SLEEP_SUBSTEPS
