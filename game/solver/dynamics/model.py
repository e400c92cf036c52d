"""The value types of the rope dynamics: model, state, clamp, and the constants of a model.

Everything is batched over B ropes of the same number N of elements.
Positions are ``(x, y)`` pairs at the interfaces and complex numbers inside
the solver.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, Callable, Sequence, Union

import numpy as np

from ..errors import SolverInputError

def _batch(values: Any, shape: tuple[int, ...], name: str) -> np.ndarray:
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise SolverInputError(f"{name} must be numbers") from None
    if array.shape != shape:
        try:
            array = np.broadcast_to(array, shape).copy()
        except ValueError:
            raise SolverInputError(f"{name} must have shape {shape}, not {array.shape}") from None
    if not np.isfinite(array).all():
        raise SolverInputError(f"{name} must be finite numbers")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class RopeModel:
    """Physical parameters of B ropes of N elements each (the part that never moves).

    Attributes
    ----------
    lengths : (B, N) element lengths (unit), > 0
    ei : (B,) bending stiffness EI (force x unit^2), > 0
    rho_s : (B,) lineic mass (mass / unit), > 0
    gravity : (B, 2) gravity (unit / s^2)
    natural_curvatures : (B, N) kappa0 (1/unit)
    tip_load : (B, 2) constant conservative load at the tip (force), part of the energy
    damping : (B,) internal friction gamma (s): damping matrix ``gamma EI diag(l)``
    drag : (B,) air drag nu (mass / (unit s)): force ``-nu r'`` per unit length
    """

    lengths: np.ndarray
    ei: np.ndarray
    rho_s: np.ndarray
    gravity: np.ndarray
    natural_curvatures: np.ndarray
    tip_load: np.ndarray
    damping: np.ndarray
    drag: np.ndarray

    def __post_init__(self) -> None:
        lengths = np.atleast_2d(np.array(self.lengths, dtype=float))
        n_ropes, n_arcs = lengths.shape
        set_ = object.__setattr__
        set_(self, "lengths", _batch(lengths, (n_ropes, n_arcs), "lengths"))
        for name in ("ei", "rho_s", "damping", "drag"):
            set_(self, name, _batch(getattr(self, name), (n_ropes,), name))
        for name in ("gravity", "tip_load"):
            set_(self, name, _batch(getattr(self, name), (n_ropes, 2), name))
        set_(self, "natural_curvatures", _batch(self.natural_curvatures, (n_ropes, n_arcs), "natural_curvatures"))
        if np.any(self.lengths <= 0.0) or np.any(self.ei <= 0.0) or np.any(self.rho_s <= 0.0):
            raise SolverInputError("lengths, ei and rho_s must be > 0")
        if np.any(self.damping < 0.0) or np.any(self.drag < 0.0):
            raise SolverInputError("damping and drag must be >= 0")

    @classmethod
    def from_rods(cls, rods: Sequence[Any], *, damping: Any = 0.0, drag: Any = 0.0) -> "RopeModel":
        """The model of rods (``game.solver.statics.rod.Rod`` or alike) of the same N.

        Parameters
        ----------
        rods : sequence of B rods with ``curve``, ``ei``, ``rho_s``, ``gravity``,
            ``natural_curvatures``, ``tip_force``
        damping, drag : float or (B,), see the class attributes
        """
        rods = list(rods)
        if not rods:
            raise SolverInputError("no rods given")
        if len({rod.curve.n_arcs for rod in rods}) != 1:
            raise SolverInputError("a RopeModel holds ropes of one N; use RopeBatch for mixed N")
        return cls(
            lengths=np.stack([rod.curve.lengths for rod in rods]),
            ei=[rod.ei for rod in rods],
            rho_s=[rod.rho_s for rod in rods],
            gravity=np.stack([rod.gravity for rod in rods]),
            natural_curvatures=np.stack([rod.natural_curvatures for rod in rods]),
            tip_load=np.stack([rod.tip_force for rod in rods]),
            damping=damping,
            drag=drag,
        )

    @property
    def n_ropes(self) -> int:
        """B."""
        return int(self.lengths.shape[0])

    @property
    def n_arcs(self) -> int:
        """N."""
        return int(self.lengths.shape[1])

    def take(self, index: np.ndarray) -> "RopeModel":
        """The sub-model of the ropes at ``index`` (integer array).

        Its arrays are rows of these, already checked; its constants are the
        rows of these constants (:meth:`ModelConstants.take`): a step split
        in halves takes sub-models every substep, and building constants
        costs more than the step.
        """
        model = object.__new__(RopeModel)
        for name in _MODEL_FIELDS:
            object.__setattr__(model, name, frozen(getattr(self, name)[index]))
        model.__dict__["constants"] = self.constants.take(index, model)
        return model

    @cached_property
    def constants(self) -> "ModelConstants":
        """The per-model arrays every assembly uses, built once (:class:`ModelConstants`)."""
        return ModelConstants.of(self)


_MODEL_FIELDS = ("lengths", "ei", "rho_s", "gravity", "natural_curvatures", "tip_load", "damping", "drag")


def frozen(array: np.ndarray) -> np.ndarray:
    """``array``, made read-only."""
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class ModelConstants:
    """Arrays that depend on a :class:`RopeModel` alone, read-only (B ropes, N elements).

    Built once per model (``RopeModel.constants``). The assembly of a single
    rope costs the count of its numpy calls, and a call costs more when it
    mixes real with complex operands or broadcasts: so the lengths are kept
    here in every form the assembly multiplies by, complex where it
    multiplies complex values.

    Attributes
    ----------
    lengths, l2, l3, l4, l5 : (B, N) powers of the element lengths
    inverse_lengths : (B, N) ``1 / l``
    lengths_column : (B, N, 1) ``l``
    complex_lengths : (B, N) complex ``l``
    i_lengths, minus_i_l3 : (B, N) complex ``i l``, ``-i l^3``
    column_scales : (6, B, N) complex ``l, l^2, l^3, l^4, l^2, i l^3``: the factors of
        the first six element columns in :attr:`game.solver.dynamics.geometry.Geometry.scaled`
    coefficient_scales : (3, 1, B, N) ``l, 2 l^2, l^3``: the centripetal coefficients per rate product
    complex_beyond_lengths : (B, N) complex ``sum_{e > i} l_e``
    reach : (B, N) complex ``sum_{e >= i} l_e``
    beyond_real, beyond_complex : (N, N) ``x @ beyond`` is ``sum_{e > i} x_e`` (row e, column i)
    i_beyond : (N, N) complex ``i beyond``
    before, before_complex : (N, N) ``x @ before`` is ``sum_{e < i} x_e``
    up_to : (N, N) complex, ``x @ up_to`` is ``sum_{e <= i} x_e``
    ei_l : (B, N) ``EI l``
    damping_column : (B, 1) gamma
    friction : (B, N, N) ``gamma EI diag(l)``
    damped : bool, any rope has internal friction or air drag
    drag : bool, any rope has air drag
    drag_ratio : (B, 1, 1) ``nu / rhoS``
    rho_s_column : (B, 1) rhoS; ``rho_s_matrix`` (B, 1, 1)
    gravity : (B,) complex gravity
    weight_column : (B, 1) complex ``rhoS conj(g)``, the load per unit length of a still clamp
    upper : (N, N) bool, strictly upper triangle
    total_length : (B,) L
    tip_load_conj : (B,) complex conjugate of the constant tip load; ``tip_load_column`` (B, 1)
    loaded : bool, any rope has a constant tip load
    all_ropes : (B,) bool, all True
    """

    lengths: np.ndarray
    l2: np.ndarray
    l3: np.ndarray
    l4: np.ndarray
    l5: np.ndarray
    inverse_lengths: np.ndarray
    lengths_column: np.ndarray
    complex_lengths: np.ndarray
    i_lengths: np.ndarray
    minus_i_l3: np.ndarray
    column_scales: np.ndarray
    coefficient_scales: np.ndarray
    complex_beyond_lengths: np.ndarray
    reach: np.ndarray
    beyond_real: np.ndarray
    beyond_complex: np.ndarray
    i_beyond: np.ndarray
    before: np.ndarray
    before_complex: np.ndarray
    up_to: np.ndarray
    ei_l: np.ndarray
    damping_column: np.ndarray
    friction: np.ndarray
    damped: bool
    drag: bool
    drag_ratio: np.ndarray
    rho_s_column: np.ndarray
    rho_s_matrix: np.ndarray
    gravity: np.ndarray
    weight_column: np.ndarray
    upper: np.ndarray
    total_length: np.ndarray
    tip_load_conj: np.ndarray
    tip_load_column: np.ndarray
    loaded: bool
    all_ropes: np.ndarray

    def take(self, index: np.ndarray, model: "RopeModel") -> "ModelConstants":
        """The constants of ``model``, the ropes at ``index`` of this one, as rows of these.

        The same numbers as :meth:`of` (each rope's constants are computed
        from that rope alone, tested); the flags are found again from ``model``.
        """
        values = {}
        for name in ModelConstants.__dataclass_fields__:
            value = getattr(self, name)
            if name in _SHARED_CONSTANTS:
                values[name] = value
            elif name not in _FLAGS:
                axis = _ROPE_AXIS.get(name, 0)
                values[name] = frozen(value[(slice(None),) * axis + (index,)])
        return ModelConstants(
            **values,
            damped=bool(np.any(model.damping) or np.any(model.drag)),
            drag=bool(np.any(model.drag)),
            loaded=bool(np.any(model.tip_load)),
        )

    @classmethod
    def of(cls, model: "RopeModel") -> "ModelConstants":
        """The constants of ``model``."""
        lengths = model.lengths
        n = model.n_arcs
        l2 = lengths * lengths
        l3 = l2 * lengths
        running = lengths.cumsum(axis=1)
        beyond_lengths = running[:, -1:] - running
        ei_l = model.ei[:, None] * lengths
        index = np.arange(n)
        friction = np.zeros((model.n_ropes, n, n))
        friction[:, index, index] = model.damping[:, None] * ei_l
        upper = np.triu(np.ones((n, n), dtype=bool), k=1)
        beyond = upper.T.astype(float)
        gravity = model.gravity[:, 0] + 1j * model.gravity[:, 1]
        tip_load_conj = model.tip_load[:, 0] - 1j * model.tip_load[:, 1]
        return cls(
            lengths=frozen(lengths),
            l2=frozen(l2),
            l3=frozen(l3),
            l4=frozen(l2 * l2),
            l5=frozen(l3 * l2),
            inverse_lengths=frozen(1.0 / lengths),
            lengths_column=frozen(lengths[:, :, None].copy()),
            complex_lengths=frozen(lengths + 0j),
            i_lengths=frozen(1j * lengths),
            minus_i_l3=frozen(-1j * l3),
            column_scales=frozen(np.stack((lengths, l2, l3, l2 * l2, l2, 1j * l3)) + 0j),
            coefficient_scales=frozen(np.stack((lengths, 2.0 * l2, l3))[:, None]),
            complex_beyond_lengths=frozen(beyond_lengths + 0j),
            reach=frozen(beyond_lengths + lengths + 0j),
            beyond_real=frozen(beyond),
            beyond_complex=frozen(beyond + 0j),
            i_beyond=frozen(1j * beyond),
            before=frozen(upper.astype(float)),
            before_complex=frozen(upper + 0j),
            up_to=frozen(np.triu(np.ones((n, n))) + 0j),
            ei_l=frozen(ei_l),
            damping_column=frozen(model.damping[:, None].copy()),
            friction=frozen(friction),
            damped=bool(np.any(model.damping) or np.any(model.drag)),
            drag=bool(np.any(model.drag)),
            drag_ratio=frozen((model.drag / model.rho_s)[:, None, None]),
            rho_s_column=frozen(model.rho_s[:, None].copy()),
            rho_s_matrix=frozen(model.rho_s[:, None, None].copy()),
            gravity=frozen(gravity),
            weight_column=frozen((model.rho_s * np.conj(gravity))[:, None]),
            upper=frozen(upper),
            total_length=frozen(lengths.sum(axis=1)),
            tip_load_conj=frozen(tip_load_conj),
            tip_load_column=frozen(tip_load_conj[:, None].copy()),
            loaded=bool(np.any(model.tip_load)),
            all_ropes=frozen(np.ones(model.n_ropes, dtype=bool)),
        )


# the constants of :class:`ModelConstants` that are the same for every rope, the flags,
# and the axis of the rope index where it is not the first
_SHARED_CONSTANTS = frozenset(("beyond_real", "beyond_complex", "i_beyond", "before", "before_complex", "up_to", "upper"))
_FLAGS = frozenset(("damped", "drag", "loaded"))
_ROPE_AXIS = {"column_scales": 1, "coefficient_scales": 2}


@dataclass(frozen=True, eq=False)
class RopeState:
    """Curvatures and their rates of B ropes.

    Attributes
    ----------
    curvatures : (B, N) kappa (1/unit)
    rates : (B, N) d kappa / dt (1/(unit s))
    """

    curvatures: np.ndarray
    rates: np.ndarray

    @classmethod
    def at_rest(cls, rods: Sequence[Any]) -> "RopeState":
        """Rods in their drawn shape (``rod.curve.curvatures``), at rest."""
        curvatures = np.stack([np.asarray(rod.curve.curvatures, dtype=float) for rod in rods])
        return cls(curvatures, np.zeros_like(curvatures))

    def take(self, index: np.ndarray) -> "RopeState":
        """The states of the ropes at ``index``."""
        return RopeState(self.curvatures[index], self.rates[index])


@dataclass(frozen=True, eq=False)
class Clamp:
    """Where B ropes are clamped and how the clamps move, at one instant.

    Attributes
    ----------
    position : (B, 2) r0 (unit)
    angle : (B,) theta0 (rad)
    velocity : (B, 2) r0' (unit / s)
    angular_velocity : (B,) theta0' (rad / s)
    acceleration : (B, 2) r0'' (unit / s^2)
    angular_acceleration : (B,) theta0'' (rad / s^2)
    """

    position: np.ndarray
    angle: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    acceleration: np.ndarray
    angular_acceleration: np.ndarray

    def __post_init__(self) -> None:
        position = np.array(self.position, dtype=float).reshape(-1, 2)
        count = position.shape[0]
        set_ = object.__setattr__
        for name in ("position", "velocity", "acceleration"):
            set_(self, name, _batch(getattr(self, name), (count, 2), f"clamp {name}"))
        for name in ("angle", "angular_velocity", "angular_acceleration"):
            set_(self, name, _batch(getattr(self, name), (count,), f"clamp {name}"))

    @classmethod
    def fixed(cls, position: Any, angle: Any) -> "Clamp":
        """Clamps at rest at ``position`` (B, 2) and ``angle`` (B,)."""
        position = np.array(position, dtype=float).reshape(-1, 2)
        count = position.shape[0]
        return cls(position, angle, np.zeros((count, 2)), np.zeros(count), np.zeros((count, 2)), np.zeros(count))

    @classmethod
    def of_rods(cls, rods: Sequence[Any]) -> "Clamp":
        """The fixed clamps of rods, at their curves' origins and angles."""
        return cls.fixed(np.stack([rod.curve.origin for rod in rods]), [rod.curve.theta0 for rod in rods])

    @classmethod
    def unchecked(cls, *values: np.ndarray) -> "Clamp":
        """A Clamp from arrays already checked (hot paths skip the validation)."""
        clamp = object.__new__(cls)
        for name, value in zip(_CLAMP_FIELDS, values):
            object.__setattr__(clamp, name, value)
        return clamp

    def advanced(self, dt: float) -> "Clamp":
        """The clamps ``dt`` seconds later, at constant acceleration."""
        if self.all_still:
            return self
        return Clamp.unchecked(
            self.position + dt * self.velocity + 0.5 * dt * dt * self.acceleration,
            self.angle + dt * self.angular_velocity + 0.5 * dt * dt * self.angular_acceleration,
            self.velocity + dt * self.acceleration,
            self.angular_velocity + dt * self.angular_acceleration,
            self.acceleration,
            self.angular_acceleration,
        )

    @cached_property
    def still(self) -> np.ndarray:
        """(B,) bool, read-only: velocity and acceleration of the clamp are exactly zero.

        Computed once per Clamp (a clamp's arrays are not to be changed in place).
        """
        moving = (
            (self.velocity != 0.0).any(axis=1)
            | (self.acceleration != 0.0).any(axis=1)
            | (self.angular_velocity != 0.0)
            | (self.angular_acceleration != 0.0)
        )
        return frozen(~moving)

    @cached_property
    def all_still(self) -> bool:
        """Every clamp of the batch is still (:attr:`still`)."""
        return bool(self.still.all())

    @cached_property
    def complex_position(self) -> np.ndarray:
        """(B,) complex r0, read-only."""
        return frozen(self.position[:, 0] + 1j * self.position[:, 1])

    @cached_property
    def direction(self) -> np.ndarray:
        """(B,) complex ``exp(i theta0)``, read-only."""
        return frozen(np.exp(1j * self.angle))

    def take(self, index: np.ndarray) -> "Clamp":
        """The clamps at ``index``."""
        return Clamp.unchecked(*(getattr(self, name)[index] for name in _CLAMP_FIELDS))

    def between(self, end: "Clamp", w: float) -> "Clamp":
        """The clamps a fraction ``w`` of the way from these to ``end``, every field linearly (``end`` at 1)."""
        if w == 1.0:
            return end
        return Clamp.unchecked(*((1.0 - w) * getattr(self, f) + w * getattr(end, f) for f in _CLAMP_FIELDS))


_CLAMP_FIELDS = ("position", "angle", "velocity", "angular_velocity", "acceleration", "angular_acceleration")

ClampPath = Union[Clamp, Callable[[float], Clamp]]
"""A clamp for a step: a :class:`Clamp` (extrapolated at constant acceleration
over the step) or a function of the time since the start of the step."""


def clamp_at(clamp: ClampPath, dt: float) -> Clamp:
    """The clamp ``dt`` seconds into a step."""
    return clamp.advanced(dt) if isinstance(clamp, Clamp) else clamp(dt)


