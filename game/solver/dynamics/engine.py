"""The rope engine: every rope of a scene advanced by one stateless call per step.

:func:`step` takes the ropes (:class:`RopeSet`, fixed while the scene's ropes
do not change), their state (:class:`EngineState`), what drives them over the
step (:class:`Drive`: the clamps at the step's start and end, tip forces, and
the hands holding tips, :class:`Holds`) and what the last step left to reuse
(:class:`Reuse`), and returns a new state, what the next step may reuse, and
the impulses the held tips took. Nothing is remembered between calls: a step
with ``reuse=None`` gives the same result bit for bit (tested), only slower.

One step, for the awake ropes, grouped by their number of elements N:

- the linearly implicit Euler system of each group,
  ``A q'_1 = (M + h (C - G)) q' + h f`` with ``A = M + h (C - G) + h^2 H``
  (:func:`implicit_system`), assembled at the step's start (clamp at its end);
- the held tips: one Schur-complement solve of every hand constraint at once,
  ``(J A^-1 J^T + W_hands) P = u_hand - (J q'_free + c) + beta e / h``
  (:func:`solve_holds`), so a rope and the body holding it move together in
  the same implicit step, for any mass ratio (the body's part of ``W`` comes
  from the caller: its inverse effective mass at the hand);
- a free rope whose step fails (non-finite, turning faster than
  :attr:`EngineSettings.max_turn_rate`, or turning an element by more than
  :attr:`EngineSettings.rotation_limit` in one step) is stepped again in halves,
  down to ``2^max_splits`` parts (one with contacts, where its contact step is
  non-finite or too fast: :func:`contact.split_rope_step`); one that still
  fails, and a held one that fails, is put back at rest in its drawn shape
  (``snapped``, the last resort);
- a free rope on a still clamp with no tip force never gains energy
  (:func:`guard_energy`): the explicit velocity terms can add a little in
  violent motion, and then its rates are scaled back to the old energy (and
  should the new shape alone hold more, the step is shortened). The held
  ropes' guard needs the bodies' energy after pymunk's step:
  :func:`scale_to_budget` gives the caller the factor;
- sleeping: a rope whose clamp is still, whose tip is free and whose shape
  moves slower than :attr:`EngineSettings.sleep_speed` for
  :attr:`EngineSettings.sleep_steps` steps sleeps (rates zero, not stepped,
  no cost) until its clamp moves, a force acts on its tip, or the caller sets
  its state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, NamedTuple, Sequence

import numpy as np

from . import contact, held_contact, small_linalg
from .assembly import _kinetic, _potential, assemble, energy, energy_parts, tip_motion
from .model import Clamp, RopeModel, RopeState, frozen
from ..errors import SolverInputError
from ..special import sinc

_CLAMP_FIELDS = ("position", "angle", "velocity", "angular_velocity", "acceleration", "angular_acceleration")

SPIN_LIMIT = 0.02
"""rad per step: below this bound on ``h sum |l q'|`` the centripetal force's
rate derivative changes a step by less than it costs to build, and is left out."""


@dataclass(frozen=True)
class EngineSettings:
    """The engine's limits and sleep rule.

    Attributes
    ----------
    rotation_limit : float
        Largest turn (rad) of an element in one step of a free rope; beyond,
        the step is split in halves (the linearization is only as good as the
        step is small against the motion).
    max_splits : int
        Depth of the halving: at most ``2^max_splits`` parts.
    max_turn_rate : float
        Fastest element turn rate ``|l q'|`` (rad/s) of a healthy step.
    sleep_speed : float
        A rope whose points all move slower than this (px/s) relative to its
        clamp (:func:`shape_speed`) ...
    sleep_steps : int
        ... for this many steps, on a still clamp with a free tip, sleeps.
    energy_guard : bool
        Free ropes on still clamps never gain energy.
    """

    rotation_limit: float = 0.5
    max_splits: int = 6
    max_turn_rate: float = 2000.0
    sleep_speed: float = 0.02
    sleep_steps: int = 30
    energy_guard: bool = True

    def __post_init__(self) -> None:
        if not (self.rotation_limit > 0.0 and self.max_turn_rate > 0.0 and self.sleep_speed >= 0.0):
            raise SolverInputError("engine limits must be positive")
        if self.max_splits < 0 or self.sleep_steps < 1:
            raise SolverInputError("engine needs max_splits >= 0 and sleep_steps >= 1")


DEFAULT_SETTINGS = EngineSettings()


class Evaluation(NamedTuple):
    """What a step needs at one state of B ropes of N elements (arrays not to be written).

    Attributes
    ----------
    mass : (B, N, N) M
    force : (B, N) f, every generalized force (tip forces included)
    stiffness : (B, N, N) H, ``EI diag(l)`` plus the load Hessian
    damping : (B, N, N) ``-df/dq'`` of friction and drag
    gyroscopic : (B, N, N) or None, ``df/dq'`` of the centripetal force
    momentum : (B, N) ``M q'``
    potential, kinetic : (B,) energies (an external tip force is not in the potential)
    tip_jacobian : (B, 2, N) ``dr(L)/dq``
    tip_position : (B, 2) ``r(L)`` (px)
    tip_velocity : (B, 2) ``r'(L)`` (px/s), the clamp's motion included
    """

    mass: np.ndarray
    force: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray | None
    momentum: np.ndarray
    potential: np.ndarray
    kinetic: np.ndarray
    tip_jacobian: np.ndarray
    tip_position: np.ndarray
    tip_velocity: np.ndarray


def evaluate(
    model: RopeModel, state: RopeState, clamp: Clamp, tip_force: np.ndarray | None = None, *, gyroscopic: bool = False
) -> Evaluation:
    """The :class:`Evaluation` of B ropes at ``state`` with clamps ``clamp`` (B,) and tip forces (B, 2)."""
    parts = assemble(model, state, clamp, tip_force, gyroscopic=gyroscopic)
    geo = parts.geometry
    v = state.rates
    momentum = (parts.mass @ v[:, :, None])[:, :, 0]
    jacobian = geo.tip_jacobian_pairs
    velocity = (jacobian @ v[:, :, None])[:, :, 0]
    if not clamp.all_still:
        spin = clamp.angular_velocity[:, None] * geo.tip_pairs
        velocity = velocity + clamp.velocity + np.stack((-spin[:, 1], spin[:, 0]), axis=1)
    return Evaluation(
        mass=parts.mass,
        force=parts.force,
        stiffness=parts.stiffness,
        damping=parts.damping,
        gyroscopic=parts.gyroscopic,
        momentum=momentum,
        potential=_potential(model, state, clamp, geo),
        kinetic=_kinetic(model, state, clamp, geo, momentum),
        tip_jacobian=jacobian,
        tip_position=clamp.position + geo.tip_pairs,
        tip_velocity=velocity,
    )


def stable_stiffness(stiffness: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """The stiffness (B, N, N) with its unstable modes (negative curvature) removed.

    A linearly implicit step treats the modes it is given implicitly; on a mode
    that falls (negative stiffness, a rope tipping over after leaving its
    stable rest) that gains energy, while treating it explicitly loses some
    (symplectic Euler on ``x'' = lambda x``: ``dE = -h^2 lambda (lambda x^2 + v1^2) / 2``).
    So negative eigenvalues of ``H x = lambda M x`` are set to zero, in the
    M-orthogonal modes. One batched Cholesky factorization finds the ropes
    whose H is not positive definite (its factor is NaN); only those are
    decomposed, together (ropes on shaken anchors lose definiteness often).
    """
    with np.errstate(invalid="ignore"):
        last = small_linalg.cholesky(stiffness)[:, -1, -1]
    failed = np.isnan(last)
    if not failed.any():
        return stiffness
    bad = np.flatnonzero(failed)
    fixed = stiffness.copy()
    # H x = lambda M x with M = L L^T: the symmetric problem L^-1 H L^-T
    factor = np.linalg.cholesky(mass[bad])
    inverse = np.linalg.inv(factor)
    values, vectors = np.linalg.eigh(inverse @ stiffness[bad] @ np.swapaxes(inverse, 1, 2))
    back = factor @ vectors
    fixed[bad] = (back * np.maximum(values, 0.0)[:, None, :]) @ np.swapaxes(back, 1, 2)
    return fixed


class ImplicitSystem(NamedTuple):
    """One linearly implicit step's system for B ropes: ``matrix q'_1 = rhs``."""

    matrix: np.ndarray
    rhs: np.ndarray


def implicit_system(
    model: RopeModel, state: RopeState, parts: Evaluation, h: float, clamp: Clamp, *, spinning_rows: np.ndarray | None = None
) -> ImplicitSystem:
    """``A = M + h (C - G) + h^2 H`` and ``(M + h (C - G)) q' + h f`` (B, N, N) and (B, N).

    The unstable modes of H are explicit (:func:`stable_stiffness`); ``G``
    only for the ropes that spin (:func:`spins`, or ``spinning_rows`` (B,)
    where the caller has them), so that a rope's step does not depend on the
    ropes batched with it.
    """
    v = state.rates
    matrix = parts.mass + (h * h) * stable_stiffness(parts.stiffness, parts.mass)
    rhs = parts.momentum + h * parts.force
    if model.constants.damped or model.constants.drag:
        matrix = matrix + h * parts.damping
        rhs = rhs + h * (parts.damping @ v[:, :, None])[:, :, 0]
    if parts.gyroscopic is not None:
        rows = spins(model, state, h, clamp) if spinning_rows is None else spinning_rows
        gyroscopic = parts.gyroscopic * rows[:, None, None]
        matrix = matrix - h * gyroscopic
        rhs = rhs - h * (gyroscopic @ v[:, :, None])[:, :, 0]
    return ImplicitSystem(matrix, rhs)


def spins(model: RopeModel, state: RopeState, h: float, clamp: Clamp | None = None) -> np.ndarray:
    """(B,) bool, the ropes that turn fast enough in one step (``h sum |l q'| > SPIN_LIMIT``) for ``G`` to matter."""
    turn_rates = np.abs(state.rates * model.lengths).sum(axis=1)
    if clamp is not None:
        turn_rates = turn_rates + np.abs(clamp.angular_velocity)
    return h * turn_rates > SPIN_LIMIT


def spinning(model: RopeModel, state: RopeState, clamp: Clamp, h: float) -> bool:
    """Whether any rope :func:`spins` (then the evaluation builds ``G``)."""
    return bool(spins(model, state, h, clamp).any())


# ------------------------------------------------------------------ the ropes
@dataclass(frozen=True, eq=False)
class RopeSet:
    """R ropes of any N: one :class:`RopeModel` of one rope each, and their drawn shapes.

    Immutable; the stacked models of the groups a step forms (ropes of one N)
    and each rope's contact samples are pure functions of it, made when first
    needed and kept on it.

    Attributes
    ----------
    models : tuple of RopeModel (one rope each)
    rests : tuple of (N_i,) arrays, the drawn (rest) curvatures
    """

    models: tuple
    rests: tuple
    _stacked: dict = field(default_factory=dict, repr=False, compare=False)
    _sampled: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def of(cls, models: Sequence[RopeModel], rests: Sequence[Any]) -> "RopeSet":
        models = tuple(models)
        if any(m.n_ropes != 1 for m in models):
            raise SolverInputError("a RopeSet takes one RopeModel per rope")
        rests = tuple(frozen(np.array(r, dtype=float).reshape(-1)) for r in rests)
        if len(rests) != len(models) or any(r.shape != (m.n_arcs,) for r, m in zip(rests, models)):
            raise SolverInputError("a RopeSet needs one rest shape of N curvatures per rope")
        return cls(models, rests)

    def __len__(self) -> int:
        return len(self.models)

    @cached_property
    def sizes(self) -> np.ndarray:
        """(R,) N of each rope."""
        return np.array([m.n_arcs for m in self.models], dtype=int)

    def stacked(self, members: tuple) -> RopeModel:
        """The model of the ropes ``members`` (all of one N), built once per set of members."""
        model = self._stacked.get(members)
        if model is None:
            if len(members) == 1:
                model = self.models[members[0]]
            else:
                parts = [self.models[i] for i in members]
                model = RopeModel(
                    *(np.concatenate([getattr(p, name) for p in parts]) for name in RopeModel.__dataclass_fields__)
                )
            self._stacked[members] = model
        return model

    def contact_sampling(self, rope: int, radius: np.ndarray) -> "contact.ContactSamples":
        """Rope ``rope``'s contact samples at capsule radii ``radius`` (2,) (:func:`contact.sampling`), made once per radii."""
        key = (rope, *radius.tolist())
        sampled = self._sampled.get(key)
        if sampled is None:
            sampled = self._sampled[key] = contact.sampling(self.models[rope].lengths[0], radius)
        return sampled


@dataclass(frozen=True, eq=False)
class EngineState:
    """The state of the R ropes of a :class:`RopeSet`.

    Attributes
    ----------
    curvatures : tuple of (N_i,) arrays (1/px)
    rates : tuple of (N_i,) arrays (1/(px s))
    calm : tuple of int, steps in a row each rope met the sleep rule
    asleep : tuple of bool
    """

    curvatures: tuple
    rates: tuple
    calm: tuple
    asleep: tuple

    @classmethod
    def at_rest(cls, ropes: RopeSet) -> "EngineState":
        """Every rope at rest in its drawn shape, awake."""
        r = len(ropes)
        return cls(ropes.rests, tuple(np.zeros_like(q) for q in ropes.rests), (0,) * r, (False,) * r)

    def rope(self, index: int) -> RopeState:
        """Rope ``index``'s state (1, N)."""
        return RopeState(self.curvatures[index][None], self.rates[index][None])

    def with_rope(self, index: int, curvatures: Any, rates: Any = None) -> "EngineState":
        """This state with rope ``index`` set (rates default zero), awake."""
        q = frozen(np.array(curvatures, dtype=float).reshape(-1))
        v = np.zeros_like(q) if rates is None else frozen(np.array(rates, dtype=float).reshape(-1))
        return self._set({index: (q, v)})

    def _set(self, rows: dict) -> "EngineState":
        curvatures, rates, calm, asleep = list(self.curvatures), list(self.rates), list(self.calm), list(self.asleep)
        for index, (q, v) in rows.items():
            curvatures[index], rates[index], calm[index], asleep[index] = q, v, 0, False
        return EngineState(tuple(curvatures), tuple(rates), tuple(calm), tuple(asleep))


# ------------------------------------------------------------- what drives
@dataclass(frozen=True, eq=False)
class Holds:
    """H hands holding rope tips over one step.

    The step ends with every held tip exactly at its hand (to
    :data:`HAND_TOLERANCE`): the hand constraint is solved at the level of
    positions, by Newton iterations of the same Schur complement.

    Attributes
    ----------
    ropes : (H,) int, the held rope of each hand (a rope is held by one hand at most)
    coupling : (H, H, 2, 2) the bodies' inverse effective masses between the
        hands: block (a, b) is the change of hand a's velocity per impulse at
        hand b (zero for hands on different bodies; 1/mass times the identity
        for a point mass)
    position : (H, 2) each hand's position at the step's start (px)
    velocity : (H, 2) each hand's velocity at the step's end if only the tip
        forces of the :class:`Drive` (and whatever else the caller's body
        feels: gravity) acted on its body (px/s); the hand moves at it over
        the step (the body's position update is ``x += h v_end``, pymunk's)
    """

    ropes: np.ndarray
    coupling: np.ndarray
    position: np.ndarray
    velocity: np.ndarray


HAND_TOLERANCE = 1e-3
"""px: a held tip ends a step at most this far from its hand (else more Newton iterations, up to :data:`HAND_ITERATIONS`)."""

HAND_ITERATIONS = 4
"""Newton iterations of the hand constraint after the linear solve."""

HAND_CHORD_LIMIT = 0.1
"""px: a miss up to this is iterated first with the step's own Jacobian (chord steps), a larger one with Newton's."""

HAND_LINE_SEARCH = 6
"""Halvings of a Newton step of the hand constraint that does not lower the residual."""


@dataclass(frozen=True, eq=False)
class Drive:
    """What moves the R ropes over one step.

    Attributes
    ----------
    start, end : Clamp (R,), the clamps at the step's start and end
        (linearly interpolated between, for split steps)
    tip_force : (R, 2) or None, external forces at the tips held over the step
        (a held tip's force found so far: the hand impulses then add to it)
    holds : Holds or None
    contacts : game.solver.dynamics.contact.Contacts or None, what the ropes may touch (a held
        rope's contacts are solved with its hand: :mod:`.held_contact`)
    """

    start: Clamp
    end: Clamp
    tip_force: np.ndarray | None = None
    holds: Holds | None = None
    contacts: "contact.Contacts | None" = None


class Reuse(NamedTuple):
    """What a step leaves for the next: per group of ropes, the evaluation of the state it returned.

    ``groups`` maps a tuple of rope indices to ``(curvatures, rates, clamp,
    tip forces, Evaluation)``; the next step uses an entry only where its
    state, end clamp and tip forces are equal to these (by value).
    ``touched``: the ropes that had a contact; the next step looks for
    theirs at once, without the screen that spares the detection of a rope
    merely near a block (:func:`contact.touching`: it would pass).
    ``clear``: per rope the screen found out of reach, its
    :class:`contact.Clearance`; the next steps skip the screen while the rope
    has not moved far enough from that shape to reach the same still obstacles.
    """

    groups: dict
    touched: frozenset = frozenset()
    clear: dict = {}


NO_REUSE = Reuse({})


@dataclass(frozen=True, eq=False)
class HeldTips:
    """The held tips after a step, for the caller's coupling (one row per hand of :class:`Holds`).

    Attributes
    ----------
    impulse : (H, 2) impulse the hands gave the tips in the step (force x s;
        the bodies take minus this)
    mobility : tuple of (N, 2) ``A^-1 J^T``: rate change per tip impulse
    inverse_mass : (H, 2, 2) ``J A^-1 J^T`` of the step's linearization (symmetrized)
    position : (H, 2) tip positions at the new state (px)
    clamp_velocity : (H, 2) the tip velocity the clamp's motion gives (px/s)
    start_energy : (H,) each held rope's energy at the step's start
    residual : float, largest hand-tip distance left (px)
    hand_velocity : (H, 2) the hands' velocity at the step's end the solve
        assumed: where the bodies end with it (no contact acted), nothing is
        left to project
    models, curvatures, ends : the held ropes' models, new curvatures (N,) and clamps (1,)
    """

    impulse: np.ndarray
    mobility: tuple
    inverse_mass: np.ndarray
    position: np.ndarray
    clamp_velocity: np.ndarray
    start_energy: np.ndarray
    residual: float
    hand_velocity: np.ndarray
    models: tuple
    curvatures: tuple
    ends: tuple

    @cached_property
    def jacobian(self) -> tuple:
        """(2, N) ``J(L)`` of each held rope at its new state (built when asked)."""
        return tuple(
            tip_motion(model, RopeState(q[None], np.zeros((1, len(q)))), end).jacobian[0]
            for model, q, end in zip(self.models, self.curvatures, self.ends)
        )

    def tip_velocity(self, rates: Sequence[np.ndarray]) -> np.ndarray:
        """(H, 2) tip velocities ``J q' + c`` for the held ropes' rates (in hand order)."""
        return np.array([j @ v for j, v in zip(self.jacobian, rates)]).reshape(-1, 2) + self.clamp_velocity


@dataclass(frozen=True, eq=False)
class EngineStep:
    """One step's result.

    Attributes
    ----------
    state : EngineState
    reuse : Reuse
    held : HeldTips or None (None without holds)
    snapped : (R,) bool, ropes put back at rest in their drawn shape (they let go of their hands)
    stepped : int, ropes advanced (awake)
    energy : (R,) float, each rope's energy at the new state where the step
        knows it (free ropes on still clamps), else NaN
    tips : (R, 2) tip positions at the new state where known, else NaN
    contacts : game.solver.dynamics.contact.ContactImpulses or None (None without contacts)
    """

    state: EngineState
    reuse: Reuse
    held: HeldTips | None
    snapped: np.ndarray
    stepped: int
    energy: np.ndarray
    tips: np.ndarray
    contacts: "contact.ContactImpulses | None" = None


# ------------------------------------------------------------------- stepping
def _clamp_take(clamp: Clamp, index: Sequence[int]) -> Clamp:
    """The clamps at ``index`` (increasing, distinct rows): ``clamp`` itself when that is all of them."""
    if len(index) == len(clamp.angle):
        return clamp
    index = np.asarray(index)
    return Clamp.unchecked(*(frozen(getattr(clamp, name)[index]) for name in _CLAMP_FIELDS))


def _same_clamp(a: Clamp, b: Clamp) -> bool:
    return a is b or all(np.array_equal(getattr(a, f), getattr(b, f)) for f in _CLAMP_FIELDS)


def _healthy(state: RopeState, lengths: np.ndarray, limit: float) -> np.ndarray:
    """(B,) finite curvatures and turn rates no faster than ``limit`` (a NaN rate fails the comparison)."""
    fastest = np.abs(state.rates * lengths).max(axis=1)
    return np.isfinite(state.curvatures).all(axis=1) & (fastest <= limit)


def _equal(a: np.ndarray, b: np.ndarray) -> bool:
    """``numpy.array_equal`` of two float arrays (NaN unequal), without its wrapper's conversions."""
    return a.shape == b.shape and bool((a == b).all())


def _evaluation(model, state, clamp, forces, gyroscopic, known, members):
    """The evaluation at the step's start: the last step's where it is the same, else a new one."""
    entry = known.groups.get(members)
    if entry is not None:
        q, v, at, f, parts = entry
        if (
            (parts.gyroscopic is not None or not gyroscopic)
            and _equal(q, state.curvatures)
            and _equal(v, state.rates)
            and _same_clamp(at, clamp)
            and ((f is None and forces is None) or (f is not None and forces is not None and _equal(f, forces)))
        ):
            return parts
    return evaluate(model, state, clamp, forces, gyroscopic=gyroscopic)


def guard_energy(
    model: RopeModel, old: RopeState, new: RopeState, clamp: Clamp, budget: np.ndarray, parts: "Evaluation | Energies"
) -> tuple[RopeState, np.ndarray, bool]:
    """``new``, or where a rope gained energy over ``budget`` (B,), its rates scaled back.

    ``parts`` is the evaluation (or the energies) of ``new``. Should the new shape alone hold
    more than the budget, the step is shortened along its own direction
    (bisection). Returns the state, its energies (B,) and whether it is
    ``new`` unchanged (so that ``parts`` still describes it).
    """
    # round-off of an energy is a few ulps of its largest term; a gain below this is noise
    slack = 1e-13 * np.abs(budget)
    potential, kinetic = parts.potential, parts.kinetic
    total = potential + kinetic
    gaining = total > budget + slack
    if not gaining.any():
        return new, total, True
    room = np.clip(budget - potential, 0.0, None)
    scale = np.where(gaining, np.sqrt(room / np.maximum(kinetic, np.finfo(float).tiny)), 1.0)
    scale = np.minimum(scale, 1.0)
    rates = new.rates * scale[:, None]
    curvatures = new.curvatures
    stuck = gaining & (potential > budget + slack)
    if stuck.any():
        low, high = np.zeros(len(budget)), np.ones(len(budget))
        for _ in range(30):
            middle = 0.5 * (low + high)
            trial = RopeState(
                old.curvatures + middle[:, None] * (new.curvatures - old.curvatures), middle[:, None] * new.rates
            )
            over = energy(model, trial, clamp) > budget + slack
            high = np.where(over, middle, high)
            low = np.where(over, low, middle)
        fraction = np.where(stuck, low, 1.0)[:, None]
        curvatures = old.curvatures + fraction * (new.curvatures - old.curvatures)
        rates = np.where(stuck[:, None], fraction * new.rates, rates)
    guarded = RopeState(curvatures, rates)
    return guarded, energy(model, guarded, clamp), False


def scale_to_budget(potential: np.ndarray, kinetic: np.ndarray, budget: np.ndarray, slack: np.ndarray) -> np.ndarray:
    """(C,) velocity scale factors in [0, 1] that bring ``potential + s^2 kinetic`` down to what is allowed.

    For a system whose kinetic energy is a quadratic form of its velocities
    (a held rope on a still clamp and the body holding it): scaling every
    velocity by one factor keeps the hand constraint (homogeneous in the
    velocities) and lowers the energy. The energy allowed is ``budget``
    while the potential is at least ``slack`` (C,) below it, ``budget + slack``
    once the potential reaches the budget, and the potential plus ``slack``
    between: near rest a position update moves the potential by about the
    body integrator's own error, and scaling the velocities to zero for a
    gain that small would freeze a swinging body. The allowance is
    continuous in every input, so that rounding cannot flip a step between
    two different scalings (another processor would then replay it
    differently); 1 where nothing was gained.
    """
    rows = zip(*(np.asarray(a, dtype=float).tolist() for a in (potential, kinetic, budget, slack)))
    return np.array([_scale_to_budget(*row) for row in rows], dtype=float)


def _clip(x: float, low: float, high: float) -> float:
    """``numpy.clip`` of one float, to the bit: NaN anywhere gives NaN; a value equal to a bound (a zero of either sign) stays."""
    if x != x or low != low or high != high:
        return math.nan
    x = low if x < low else x
    return high if x > high else x


def _scale_to_budget(potential: float, kinetic: float, budget: float, slack: float) -> float:
    """One cluster of :func:`scale_to_budget` in floats, to the bit (a substep has a cluster or two: numpy's wrappers cost more than the sums)."""
    allowance = _clip(potential - budget + slack, 0.0, slack)
    excess = budget + allowance - potential
    # numpy.clip(excess, 0.0, None) is numpy.maximum(excess, 0.0): 0.0 where equal
    room = excess if (excess > 0.0 or excess != excess) else 0.0
    if potential + kinetic <= budget + allowance:
        return 1.0
    if kinetic == 0.0 or room != room or kinetic != kinetic:
        return 1.0  # room / 0 is infinite or NaN: numpy's NaN and inf both give 1
    ratio = room / kinetic
    if ratio < 0.0 or ratio != ratio or ratio == math.inf:
        return 1.0  # the square root of a negative ratio is NaN
    return _clip(math.sqrt(ratio), 0.0, 1.0)


def _free_step(model, state, start, end, forces, h, settings, depth, known, members):
    """A step of free ropes (B,); the ropes where it fails are stepped again in halves.

    Returns the new state, which ropes are good (B,), and the evaluation of
    the start state.
    """
    rows = spins(model, state, h, end)
    with np.errstate(all="ignore"):
        parts = _evaluation(model, state, end, forces, bool(rows.any()), known, members)
        system = implicit_system(model, state, parts, h, end, spinning_rows=rows)
        rates = small_linalg.solve(system.matrix, system.rhs)
        new = RopeState(state.curvatures + h * rates, rates)
    ok = _healthy(new, model.lengths, settings.max_turn_rate)
    turning = h * np.abs(new.rates * model.lengths).max(axis=1) <= settings.rotation_limit
    again = ~(ok & turning)
    if not again.any() or depth >= settings.max_splits:
        return new, ok, parts
    rows = np.flatnonzero(again)
    sub_model, sub_state = model.take(rows), state.take(rows)
    sub_start, sub_end = _clamp_take(start, rows), _clamp_take(end, rows)
    sub_forces = None if forces is None else forces[rows]
    middle_clamp = sub_start.between(sub_end, 0.5)
    middle, ok_first, _ = _free_step(sub_model, sub_state, sub_start, middle_clamp, sub_forces, 0.5 * h, settings, depth + 1, NO_REUSE, None)
    last, ok_second, _ = _free_step(sub_model, middle, middle_clamp, sub_end, sub_forces, 0.5 * h, settings, depth + 1, NO_REUSE, None)
    curvatures, rates = new.curvatures.copy(), new.rates.copy()
    curvatures[rows], rates[rows] = last.curvatures, last.rates
    ok = ok.copy()
    ok[rows] = ok_first & ok_second
    return RopeState(curvatures, rates), ok, parts


class Energies(NamedTuple):
    """Potential and kinetic energies (B,) of a state, for the energy check alone."""

    potential: np.ndarray
    kinetic: np.ndarray


class GroupStep(NamedTuple):
    """One implicit-Euler step of B free ropes of one N (:func:`step_group`).

    Attributes
    ----------
    state : RopeState (B, N) after the step (failed ropes: as the solver left them)
    ok : (B,) bool, healthy ropes
    energy : (B,) energies after the step where guarded, else NaN
    after : Evaluation of ``state`` where the guard made one and left the state as it was, else None
    """

    state: RopeState
    ok: np.ndarray
    energy: np.ndarray
    after: Evaluation | None


def step_group(
    model: RopeModel,
    state: RopeState,
    start: Clamp,
    end: Clamp,
    h: float,
    forces: np.ndarray | None,
    guarded: np.ndarray,
    settings: EngineSettings = DEFAULT_SETTINGS,
    known: Reuse = NO_REUSE,
    members: tuple | None = None,
    keep: bool = False,
) -> GroupStep:
    """The linearly implicit Euler step of B free ropes of one N, split where it fails, energy-guarded.

    Parameters
    ----------
    model, state : B ropes and their state
    start, end : Clamp (B,) at the step's start and end
    h : float, s
    forces : (B, 2) or None, external tip forces over the step
    guarded : (B,) bool, ropes that must not gain energy (still clamps, no tip force)
    settings : EngineSettings
    known, members : a :class:`Reuse` and the key of this group in it
    keep : bool, the energy check evaluates the new state in full (for the next step to
        reuse) rather than its energies alone
    """
    result, ok, parts = _free_step(model, state, start, end, forces, h, settings, 0, known, members)
    energies = np.full(model.n_ropes, np.nan)
    guardable = settings.energy_guard & guarded & ok
    if not guardable.any():
        return GroupStep(result, ok, energies, None)
    with np.errstate(all="ignore"):
        if keep:
            after = evaluate(model, result, end, forces, gyroscopic=spinning(model, result, end, h))
        else:
            after = Energies(*energy_parts(model, result, end))
        # the start evaluation was made with the end clamp, the same as the start's where guarded
        budget = np.where(guardable, parts.potential + parts.kinetic, np.inf)
        guarded_state, total, unchanged = guard_energy(model, state, result, end, budget, after)
    result = RopeState(
        np.where(guardable[:, None], guarded_state.curvatures, result.curvatures),
        np.where(guardable[:, None], guarded_state.rates, result.rates),
    )
    kept = after if unchanged and keep else None
    return GroupStep(result, ok, np.where(guardable, total, np.nan), kept)


def step(
    ropes: RopeSet,
    state: EngineState,
    drive: Drive,
    h: float,
    *,
    settings: EngineSettings = DEFAULT_SETTINGS,
    reuse: Reuse = NO_REUSE,
) -> EngineStep:
    """Advance every awake rope of ``ropes`` by ``h`` seconds (see the module docstring).

    Parameters
    ----------
    ropes : RopeSet of R ropes
    state : EngineState at the step's start
    drive : Drive (clamps (R,), tip forces (R, 2), holds)
    h : float, the step (s), > 0
    settings : EngineSettings
    reuse : Reuse from the last step (or NO_REUSE: the same result, slower)
    """
    r = len(ropes)
    forces = drive.tip_force
    holds = drive.holds
    held = np.zeros(r, dtype=bool)
    if holds is not None:
        held[holds.ropes] = True
    pushed = np.zeros(r, dtype=bool) if forces is None else (forces != 0.0).any(axis=1)
    if drive.start is drive.end:
        # one Clamp for both ends of the step: it cannot have moved
        still = drive.end.still.copy()
    else:
        still = drive.start.still & drive.end.still
        moved = ~np.all([np.equal(getattr(drive.start, f), getattr(drive.end, f)).reshape(r, -1).all(axis=1) for f in _CLAMP_FIELDS], axis=0)
        still &= ~moved
    asleep = np.array(state.asleep, dtype=bool)
    wake = held | pushed | ~still
    awake = ~asleep | wake

    new_q, new_v = list(state.curvatures), list(state.rates)
    calm = list(state.calm)
    sleeping = list(state.asleep)
    energies = np.full(r, np.nan)
    tips = np.full((r, 2), np.nan)
    snapped = np.zeros(r, dtype=bool)
    new_reuse: dict = {}
    speeds = np.zeros(r)  # the shape speeds (px/s) the sleep rule reads; held ropes never sleep
    held_rows: dict[int, tuple] = {}  # rope -> (row, free rates, A^-1 J^T, parts, group state, end clamps, A)

    # ropes with a contact in the step take their own step (contact.step_touching); the others, this
    touching, held_touching, clear = {}, {}, {}
    if drive.contacts is not None:
        touching, clear = contact.touching(ropes, state, drive.end, drive.contacts, h, awake & ~held, reuse.touched,
                                           reuse.clear)
        if holds is not None:
            # a held rope's contacts are solved with its hand (held_contact), after its free step
            held_touching, held_clear = contact.touching(ropes, state, drive.end, drive.contacts, h, held,
                                                         reuse.touched, reuse.clear)
            clear.update(held_clear)
    plain = awake.copy()
    if touching:
        plain[list(touching)] = False

    sizes = ropes.sizes
    for n in sorted(set(sizes[plain].tolist())):
        index = np.flatnonzero(plain & (sizes == n))
        members = tuple(index.tolist())
        model = ropes.stacked(members)
        if len(members) == 1:  # one rope: its own arrays (read, never written)
            group_state = RopeState(state.curvatures[members[0]][None], state.rates[members[0]][None])
        else:
            # np.array of the rows: the same copy as np.stack at a third of its cost for many small rows
            group_state = RopeState(np.array([state.curvatures[i] for i in members]), np.array([state.rates[i] for i in members]))
        start, end = _clamp_take(drive.start, index), _clamp_take(drive.end, index)
        group_forces = None if forces is None or not pushed[index].any() else forces[index]
        group_held = held[index]
        if not group_held.any():
            guarded = still[index] & ~pushed[index]
            done = step_group(model, group_state, start, end, h, group_forces, guarded, settings, reuse, members, keep=True)
            result, ok = done.state, done.ok
            energies[index] = done.energy
            if done.after is not None:
                tips[index] = done.after.tip_position
                if group_forces is None:
                    new_reuse[members] = (result.curvatures, result.rates, end, None, done.after)
        else:
            # held ropes are not split: their hands' solve spans every group; a free rope
            # sharing their N is stepped with them, unguarded
            rows = spins(model, group_state, h, end)
            with np.errstate(all="ignore"):
                parts = _evaluation(model, group_state, end, group_forces, bool(rows.any()), reuse, members)
                system = implicit_system(model, group_state, parts, h, end, spinning_rows=rows)
                columns = np.concatenate((system.rhs[:, :, None], np.swapaxes(parts.tip_jacobian, 1, 2)), axis=2)
                solved = small_linalg.solve_columns(system.matrix, columns)
            rates = solved[:, :, 0]
            result = RopeState(group_state.curvatures + h * rates, rates)
            ok = None if group_held.all() else _healthy(result, model.lengths, settings.max_turn_rate)
            for row, rope in enumerate(members):
                if group_held[row]:
                    held_rows[rope] = (row, rates[row], solved[row, :, 1:], parts, group_state, end, system.matrix[row])
            if group_held.all():
                continue  # the hands' solve finishes these ropes
        curvatures, velocities = frozen(np.array(result.curvatures)), frozen(np.array(result.rates))
        speeds[index] = shape_speed(model.lengths, velocities)
        for row, rope in enumerate(members):
            if rope in held_rows:
                continue
            if ok[row]:
                new_q[rope], new_v[rope] = curvatures[row], velocities[row]
            else:
                new_q[rope], new_v[rope] = ropes.rests[rope], frozen(np.zeros(n))
                snapped[rope] = True
                speeds[rope] = 0.0

    impulses = None
    if drive.contacts is not None:
        impulses = contact.step_touching(ropes, state, drive, h, settings, touching, still & ~pushed, new_q, new_v, speeds, energies, snapped)

    held_tips = None
    if holds is not None:
        held_tips, held_impulses = _solve_holds(ropes, holds, held_rows, h, new_q, new_v, snapped, settings, drive.contacts, held_touching)
        if len(held_impulses.rope):
            impulses = held_impulses if impulses is None or not len(impulses.rope) else contact.ContactImpulses(
                *(np.concatenate((getattr(impulses, f), getattr(held_impulses, f))) for f in contact.ContactImpulses._fields))

    for rope in np.flatnonzero(held).tolist():
        calm[rope], sleeping[rope] = 0, False  # a held rope never sleeps
    stepped = np.flatnonzero(awake & ~held)
    if stepped.size:
        counts, now_asleep = sleep_rule(
            np.array([calm[rope] for rope in stepped], dtype=int), speeds[stepped], (still & ~pushed)[stepped], settings
        )
        for rope, count, asleep_now in zip(stepped.tolist(), counts.tolist(), now_asleep.tolist()):
            calm[rope], sleeping[rope] = count, asleep_now
            if asleep_now and new_v[rope].any():
                new_v[rope] = frozen(np.zeros_like(new_v[rope]))
    new_state = EngineState(tuple(new_q), tuple(new_v), tuple(calm), tuple(bool(s) for s in sleeping))
    return EngineStep(new_state, Reuse(new_reuse, frozenset(touching) | frozenset(held_touching), clear), held_tips, snapped,
                      int(awake.sum()), energies, tips, impulses)


def shape_speed(lengths: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """(B,) a bound on the speed (px/s) of every point of B ropes relative to their clamps.

    ``theta'`` is piecewise linear in s with the values ``cumsum(l q')`` at the
    element ends, so ``L max |cumsum(l q')|`` bounds it; ``lengths`` and
    ``rates`` are (B, N).
    """
    return np.abs(np.cumsum(lengths * rates, axis=1)).max(axis=1) * lengths.sum(axis=1)


def sleep_rule(calm: np.ndarray, speed: np.ndarray, quiet: np.ndarray, settings: EngineSettings) -> tuple[np.ndarray, np.ndarray]:
    """The engine's sleep rule for B ropes after a step: (calm counts (B,), asleep (B,)).

    ``calm`` (B,) the counts before the step, ``speed`` (B,) the
    :func:`shape_speed` after it (px/s), ``quiet`` (B,) whether the rope's
    clamp was still and its tip free. A rope sleeps after
    :attr:`EngineSettings.sleep_steps` calm steps in a row; a sleeping rope's
    rates are zero.
    """
    counts = np.where(quiet & (speed < settings.sleep_speed), calm + 1, 0)
    return counts, counts >= settings.sleep_steps


def solve_holds(inverse_masses: np.ndarray, coupling: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Impulses (H, 2) at the held tips: ``(blockdiag(W_rope) + coupling) P = target``.

    ``inverse_masses`` (H, 2, 2) the tips' ``J A^-1 J^T``; ``coupling`` (H, H, 2, 2)
    the bodies' part; ``target`` (H, 2) the relative velocity to remove.
    """
    count = len(target)
    if count == 1:
        # one hand: Cramer's rule on the 2 x 2 system (numpy's solve costs several microseconds of checks)
        (a, b), (c, d) = (inverse_masses[0] + coupling[0, 0]).tolist()
        x, y = target[0].tolist()
        determinant = a * d - b * c
        inverse = 1.0 / determinant if determinant != 0.0 else np.nan
        return np.array((((d * x - b * y) * inverse, (a * y - c * x) * inverse),))
    system = coupling.transpose(0, 2, 1, 3).reshape(2 * count, 2 * count).copy()
    for k in range(count):
        system[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] += inverse_masses[k]
    with np.errstate(all="ignore"):
        return np.linalg.solve(system, target.reshape(-1)).reshape(count, 2)


def tip_positions(lengths: np.ndarray, curvatures: np.ndarray, position: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(B, 2) tip positions of B ropes (lengths, curvatures (B, N); clamp positions (B, 2), angles (B,)).

    The chord of element e is ``l_e sinc(Y_e / 2) exp(i (theta_e + Y_e / 2))``,
    ``Y_e = q_e l_e`` its turn and ``theta_e`` its start angle: a few array
    operations, without the Jacobian or the mass matrix.
    """
    turn = curvatures * lengths
    middle = turn.cumsum(axis=1) - 0.5 * turn + angle[:, None]
    # the sums written out (the Newton iterations call this often: the wrappers cost more)
    chord = lengths * sinc(0.5 * turn)
    offset = np.empty((len(turn), 2))
    np.add.reduce(chord * np.cos(middle), axis=1, out=offset[:, 0])
    np.add.reduce(chord * np.sin(middle), axis=1, out=offset[:, 1])
    return position + offset



def _tips(ropes: RopeSet, holds: Holds, q: list, ends: list) -> np.ndarray:
    """Tip positions (H, 2) of the held ropes at curvatures ``q`` (list of (N,))."""
    if len(q) == 1:
        return tip_positions(ropes.models[int(holds.ropes[0])].lengths, q[0][None], ends[0].position, ends[0].angle)
    return np.concatenate([
        tip_positions(ropes.models[rope].lengths, q[k][None], ends[k].position, ends[k].angle)
        for k, rope in enumerate(holds.ropes.tolist())
    ])


def _tip_jacobians(ropes: RopeSet, holds: Holds, q: list, ends: list) -> list:
    """The held ropes' ``J(L)`` (list of (2, N)) at curvatures ``q``."""
    return [
        tip_motion(ropes.models[rope], RopeState(q[k][None], np.zeros((1, len(q[k])))), ends[k]).jacobian[0]
        for k, rope in enumerate(holds.ropes.tolist())
    ]


def _solve_holds(ropes, holds, held_rows, h, new_q, new_v, snapped, settings, contacts=None, touching=None) -> tuple:
    """The hands' solve (:class:`HeldTips`) and the held ropes' contact impulses (:mod:`.held_contact`)."""
    count = len(holds.ropes)
    mobility = []
    inverse_mass = np.zeros((count, 2, 2))
    free_velocity = np.zeros((count, 2))
    clamp_velocity = np.zeros((count, 2))
    start_tip = np.zeros((count, 2))
    start_energy = np.zeros(count)
    free_rates, starts, ends = [], [], []
    for k, rope in enumerate(holds.ropes.tolist()):
        row, rates, mob, parts, group_state, end, _ = held_rows[rope]
        jac = parts.tip_jacobian[row]
        mobility.append(mob)
        inverse_mass[k] = jac @ mob
        free_rates.append(rates)
        starts.append(group_state.curvatures[row])
        ends.append(_clamp_take(end, [row]))
        start_tip[k] = parts.tip_position[row]
        start_energy[k] = parts.potential[row] + parts.kinetic[row]
        offset = start_tip[k] - end.position[row]
        w = end.angular_velocity[row]
        clamp_velocity[k] = end.velocity[row] + w * np.array((-offset[1], offset[0]))
        free_velocity[k] = jac @ rates + clamp_velocity[k]
    # the tip at the step's end, to first order, is where the hand will be
    target = holds.velocity + (holds.position - start_tip) / h - free_velocity
    contact_impulses = contact.NO_IMPULSES
    if touching:
        free_rates, target, contact_impulses = _held_contacts(
            ropes, holds, held_rows, h, contacts, touching, free_rates, target, inverse_mass)
    impulse = solve_holds(inverse_mass, holds.coupling, target)
    flat = holds.coupling.transpose(0, 2, 1, 3).reshape(2 * count, 2 * count)

    def advanced(impulse):
        rates = [free_rates[k] + mobility[k] @ impulse[k] for k in range(count)]
        q = [starts[k] + h * rates[k] for k in range(count)]
        hands = holds.position + h * (holds.velocity - (flat @ impulse.reshape(-1)).reshape(count, 2))
        return rates, q, hands

    def tried(impulse):
        rates, q, hands = advanced(impulse)
        residual = hands - _tips(ropes, holds, q, ends)
        size = float(np.hypot(residual[:, 0], residual[:, 1]).max()) if np.all(np.isfinite(residual)) else np.inf
        return size, impulse, rates, q, residual

    best = tried(impulse)
    # a large miss (a rope going taut) needs the true Jacobian from the start
    exact = best[0] > HAND_CHORD_LIMIT
    for _ in range(HAND_ITERATIONS):
        size, impulse, rates, q, residual = best
        if size <= HAND_TOLERANCE or not np.isfinite(size):
            break
        # Newton on tip(q0 + h q'(P)) = hand(P): d tip / dP = h J(q) A^-1 J^T, d hand / dP = -h W_hands,
        # first with the step's own J (a chord step: no new Jacobian), then with J at the iterate.
        # Near a taut rope the constraint is nearly singular along the rope and a full step can
        # overshoot: halve it until the residual falls, else keep the best so far.
        if exact:
            jacobians = _tip_jacobians(ropes, holds, q, ends)
            slopes = np.array([jacobians[k] @ mobility[k] for k in range(count)])
        else:
            slopes = inverse_mass
        change = solve_holds(slopes, holds.coupling, residual / h)
        for _ in range(HAND_LINE_SEARCH):
            trial = tried(impulse + change)
            if trial[0] < size:
                best = trial
                break
            change = 0.5 * change
        else:
            if exact:
                break
            exact = True
    size, impulse, rates, q, residual = best
    tips = holds.position + h * (holds.velocity - (flat @ impulse.reshape(-1)).reshape(count, 2)) - residual
    for k, rope in enumerate(holds.ropes.tolist()):
        fastest = np.abs(rates[k] * ropes.models[rope].lengths[0]).max()
        if np.all(np.isfinite(q[k])) and np.all(np.isfinite(residual[k])) and fastest <= settings.max_turn_rate:
            new_q[rope], new_v[rope] = frozen(q[k]), frozen(rates[k])
        else:
            new_q[rope], new_v[rope] = ropes.rests[rope], frozen(np.zeros_like(q[k]))
            snapped[rope] = True
            impulse[k] = 0.0
    distance = float(np.hypot(residual[:, 0], residual[:, 1]).max()) if np.all(np.isfinite(residual)) else np.inf
    symmetric = 0.5 * (inverse_mass + inverse_mass.transpose(0, 2, 1))
    hand_velocity = holds.velocity - (flat @ impulse.reshape(-1)).reshape(count, 2)
    models = tuple(ropes.models[rope] for rope in holds.ropes.tolist())
    curvatures = tuple(new_q[rope] for rope in holds.ropes.tolist())
    return HeldTips(
        impulse, tuple(mobility), symmetric, tips, clamp_velocity, start_energy, distance, hand_velocity,
        models, curvatures, tuple(ends),
    ), contact_impulses


def _held_contacts(ropes, holds, held_rows, h, contacts, touching, free_rates, target, inverse_mass):
    """The held ropes' free rates and the hands' target with the contacts of the ropes in ``touching`` solved in."""
    count = len(holds.ropes)
    system = holds.coupling.transpose(0, 2, 1, 3).reshape(2 * count, 2 * count).copy()
    for k in range(count):
        system[2 * k: 2 * k + 2, 2 * k: 2 * k + 2] += inverse_mass[k]
    entries = []
    for k, rope in enumerate(holds.ropes.tolist()):
        if rope not in touching:
            continue
        row, _, mob, parts, group_state, end, matrix = held_rows[rope]
        clamp = _clamp_take(end, [row])
        which = contacts.near[rope]
        model = ropes.models[rope]
        margin = contact.speculative_margin(model, group_state.rates[row], clamp, contacts.obstacles, which, h)
        entries.append(held_contact.HeldRope(
            k, model, group_state.curvatures[row], clamp, matrix, mob, parts.tip_jacobian[row], touching[rope],
            which, contacts.radius[rope], margin, ropes.contact_sampling(rope, contacts.radius[rope])))
    hands = [entry.hand for entry in entries]
    rates, impulses = held_contact.held_contacts(entries, [free_rates[k] for k in hands], system, target.reshape(-1),
                                                 contacts.obstacles, h)
    free_rates = list(free_rates)
    target = target.copy()
    for entry, k, v in zip(entries, hands, rates):
        target[k] -= entry.tip_jacobian @ (v - free_rates[k])
        free_rates[k] = v
    rope_index = holds.ropes[np.array(hands, dtype=int)]
    return free_rates, target, impulses._replace(rope=rope_index[impulses.rope])


def with_rates(state: EngineState, rows: dict) -> EngineState:
    """``state`` with the rates of some ropes replaced (``{rope: (N,) rates}``), curvatures and sleep kept."""
    rates = list(state.rates)
    for rope, v in rows.items():
        rates[rope] = frozen(np.array(v, dtype=float))
    return replace(state, rates=tuple(rates))
