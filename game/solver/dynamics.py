"""Super-circle dynamics: mass matrix, generalized forces, tip coupling, clamp reaction.

The generalized coordinates are the curvatures ``q = kappa`` of the N elements
(solver notes section 4). The clamp moves: its position ``r0``, angle
``theta0`` and their first and second time derivatives are inputs
(:class:`Clamp`). Virtual work gives ``M(q) q'' = f`` with

- ``M = rhoS int J^T J ds``,
- ``f = rhoS int J^T (g - b) ds - EI l (q - kappa0) - gamma EI l q'
  - nu int J^T r' ds + J(L)^T F``,
- ``b = r0'' + theta0'' i (r - r0) - sigma``, ``sigma(s) = int_0^s theta'^2 t du``,
- ``r' = r0' + theta0' i (r - r0) + J q'``.

Positions are complex numbers. Beyond its own element a Jacobian column is
affine in the position, ``J_i(s) = i l_i (r(s) - r0) - d_i``, and inside its
element it is ``o(s) = i exp(i theta_i) int_0^u v exp(i kappa_i v) dv``. So
every integral above reduces to a handful of per-element integrals
(``int rho``, ``int |rho|^2``, ``int o``, ``int |o|^2``, ``int rho x o`` with
``rho = r - r0``, and their centripetal counterparts) and suffix sums over the
elements beyond: the mass matrix is ``M_ij = rhoS (l_i P_j + Re(conj(d_i) Z_j))``
for ``i < j`` (``P``, ``Z`` per element, ``-Z_j = int J_j ds``), built in
O(N^2) without the (N Q, N) Jacobian and without quadrature nodes. The
per-element integrals are functions of the element's turn alone, all of them
from one real matmul of its powers with a constant table
(:func:`element_integrals`). Everything is batched over B ropes of the same N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Any, Callable, Sequence, Union

import numpy as np

from .errors import SolverInputError
from .kinematics import gauss_unit, nodes_needed
from .rod import load_hessian
from .special import psi_moments

SERIES_TURN_LIMIT = math.pi
"""Largest element turn ``|kappa l|`` (rad) evaluated by the series of :func:`element_integrals`."""

_TRUNCATION = 1e-18

# Columns of element_integrals: I_k(1) for k = 0..3, J_k for k = 0..2, then
# L_ab for (a, b) = (0,0), (0,1), (0,2), (1,1), (1,2)
_PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2))
ELEMENT_COLUMNS = 4 + 3 + len(_PAIRS)


# ------------------------------------------------------- element integrals
def _series_terms(turn: float) -> int:
    """Number of Taylor terms (even) with ``(2 turn)^n / n!`` below the truncation."""
    n, term = 0, 1.0
    while term > _TRUNCATION or n < 4:
        n += 1
        term *= 2.0 * turn / n
    return n + 1 + (n + 1) % 2


def _series_coefficients(p: int) -> list[float]:
    """Real ``r_p`` of every column: each integral is ``sum_p (i Y)^p r_p``."""
    f = math.factorial
    ends = [1.0 / (f(p) * (p + k + 1)) for k in range(4)]
    means = [1.0 / (f(p) * (p + k + 1) * (p + k + 2)) for k in range(3)]
    products = [
        sum(
            (-1.0) ** m / (f(m) * (m + a + 1) * f(p - m) * (p - m + b + 1) * (p + a + b + 3))
            for m in range(p + 1)
        )
        for a, b in _PAIRS
    ]
    return ends + means + products


@lru_cache(maxsize=None)
def _series_terms_cached(turn: float) -> int:
    return _series_terms(turn)


@lru_cache(maxsize=None)
def _series_table(terms: int) -> np.ndarray:
    """Coefficients (terms / 2, 2 * columns) of the even powers ``Y^(2m)``.

    ``(i Y)^p`` is real for even p and imaginary for odd p; the odd powers are
    the even ones times ``Y``, so one table of pairs (real part from
    ``Y^(2m)``, imaginary part from ``Y^(2m+1)`` divided by ``Y``) serves
    both, and the matmul's output is viewed in place as complex.
    """
    table = np.zeros((terms // 2, ELEMENT_COLUMNS, 2))
    for m in range(terms // 2):
        sign = (-1.0) ** m
        table[m, :, 0] = sign * np.array(_series_coefficients(2 * m))
        table[m, :, 1] = sign * np.array(_series_coefficients(2 * m + 1))
    table = table.reshape(terms // 2, -1)
    table.setflags(write=False)
    return table


def element_integrals(turn: np.ndarray) -> np.ndarray:
    """The integrals over one element that the dynamics needs, per element.

    With ``I_k(x) = int_0^x xi^k exp(i Y xi) d xi`` (an arc of turn ``Y = kappa l``
    traversed up to the fraction x of its length):

    - ``I_k(1)``, ``k = 0..3`` (chord, moments),
    - ``J_k = int_0^1 I_k(x) dx``, ``k = 0..2``,
    - ``L_ab = int_0^1 conj(I_a(x)) I_b(x) dx`` for ``(a, b)`` in
      (0,0), (0,1), (0,2), (1,1), (1,2).

    Parameters
    ----------
    turn : (B, N) element turns (rad)

    Returns
    -------
    complex ndarray, shape (B, N, 12), in the order above.

    Notes
    -----
    Every column is a power series ``sum_p (i Y)^p r_p`` with real ``r_p``
    bounded by ``2^p / p!``: one real matmul of the powers of ``Y`` with a
    constant table, losing at most two digits for ``|Y| <= pi``. Larger turns
    (more than half a loop in one element) integrate the closed forms of
    :func:`~game.solver.special.psi_moments` by Gauss-Legendre quadrature instead.
    """
    turn = np.asarray(turn, dtype=float)
    largest = float(np.max(np.abs(turn)))
    if largest > SERIES_TURN_LIMIT:
        return _quadrature_integrals(turn)
    # terms for the largest turn rounded up to 1/64 rad: a few cached counts
    terms = _series_terms_cached(math.ceil(largest * 64.0) / 64.0)
    rows = turn.reshape(-1, 1)
    even = (rows * rows) ** np.arange(terms // 2)
    values = (even @ _series_table(terms)).reshape(rows.shape[0], -1, 2)
    values[:, :, 1] *= rows
    return values.view(complex).reshape(*turn.shape, ELEMENT_COLUMNS)


@lru_cache(maxsize=None)
def _quadrature_rule(nodes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes x, weights w and ``x^(k+1)`` (Q, 3) for k = 0..2, read-only."""
    x, w = gauss_unit(nodes)
    powers = x[:, None] ** np.arange(1, 4)
    powers.setflags(write=False)
    return x, w, powers


# the (a, b) of _PAIRS as index arrays into the last axis of the partial moments
_PAIR_LEFT = np.array([a for a, _ in _PAIRS])
_PAIR_RIGHT = np.array([b for _, b in _PAIRS])


def _quadrature_integrals(turn: np.ndarray) -> np.ndarray:
    x, w, powers = _quadrature_rule(nodes_needed(2.0 * turn, 1.0))
    z = 1j * turn[..., None] * x
    partial = psi_moments(z) * powers  # I_k(x) at the nodes, (B, N, Q, 3)
    third = (powers[:, 2] * np.exp(z)) @ w  # I_3(1)
    means = np.swapaxes(partial, -1, -2) @ w
    products = np.swapaxes(np.conj(partial[..., _PAIR_LEFT]) * partial[..., _PAIR_RIGHT], -1, -2) @ w
    return np.concatenate((psi_moments(1j * turn), third[..., None], means, products), axis=-1)


# ------------------------------------------------------------- value types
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
        """The model of rods (``game.solver.rod.Rod`` or alike) of the same N.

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
        """The sub-model of the ropes at ``index`` (integer array)."""
        return RopeModel(*(getattr(self, name)[index] for name in _MODEL_FIELDS))

    @cached_property
    def constants(self) -> "ModelConstants":
        """The per-model arrays every assembly uses, built once (:class:`ModelConstants`)."""
        return ModelConstants.of(self)


_MODEL_FIELDS = ("lengths", "ei", "rho_s", "gravity", "natural_curvatures", "tip_load", "damping", "drag")


def _frozen(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class ModelConstants:
    """Arrays that depend on a :class:`RopeModel` alone, read-only (B ropes, N elements).

    Built once per model (``RopeModel.constants``) so that an assembly, whose
    cost for a single rope is the count of numpy calls, does not rebuild them.

    Attributes
    ----------
    l2, l3, l5, two_l2 : (B, N) powers of the element lengths (and ``2 l^2``)
    beyond_lengths : (B, N) ``sum_{e > i} l_e``
    reach : (N, B) complex ``sum_{e >= i} l_e``, transposed as the stiffness wants it
    length_powers : (B, N, 4) complex ``l^k``, k = 0..3
    lengths_column : (B, N, 1) the lengths as a column
    ei_l : (B, N) ``EI l``
    damping_column : (B, 1) gamma
    friction : (B, N, N) ``gamma EI diag(l)``
    drag : bool, any rope has air drag
    drag_ratio : (B, 1, 1) ``nu / rhoS``
    rho_s_matrix : (B, 1, 1) rhoS
    gravity : (B,) complex gravity
    upper : (N, N) bool, strictly upper triangle
    index : (N,) int, 0 .. N-1
    beyond_j : (B, N, N) ``l_j`` where ``e > j`` (row j, column e), else 0
    zero_matrix : (B, N, N) zeros
    complex_lengths, complex_l2, complex_beyond_lengths : (B, N) the same, complex
    i_lengths, i_l3 : (B, N) ``i l``, ``i l^3``
    total_length : (B,) L
    tip_load_conj : (B,) complex conjugate of the constant tip load
    """

    l2: np.ndarray
    l3: np.ndarray
    l5: np.ndarray
    two_l2: np.ndarray
    beyond_lengths: np.ndarray
    reach: np.ndarray
    length_powers: np.ndarray
    lengths_column: np.ndarray
    ei_l: np.ndarray
    damping_column: np.ndarray
    friction: np.ndarray
    drag: bool
    drag_ratio: np.ndarray
    rho_s_matrix: np.ndarray
    gravity: np.ndarray
    upper: np.ndarray
    index: np.ndarray
    beyond_j: np.ndarray
    zero_matrix: np.ndarray
    complex_lengths: np.ndarray
    complex_l2: np.ndarray
    complex_beyond_lengths: np.ndarray
    i_lengths: np.ndarray
    i_l3: np.ndarray
    total_length: np.ndarray
    tip_load_conj: np.ndarray

    @classmethod
    def of(cls, model: RopeModel) -> "ModelConstants":
        """The constants of ``model``."""
        lengths = model.lengths
        n = model.n_arcs
        l2 = lengths * lengths
        l3 = l2 * lengths
        beyond_lengths = _beyond(lengths)
        ei_l = model.ei[:, None] * lengths
        index = np.arange(n)
        friction = np.zeros((model.n_ropes, n, n))
        friction[:, index, index] = model.damping[:, None] * ei_l
        upper = np.triu(np.ones((n, n), dtype=bool), k=1)
        return cls(
            l2=_frozen(l2),
            l3=_frozen(l3),
            l5=_frozen(l3 * l2),
            two_l2=_frozen(2.0 * l2),
            beyond_lengths=_frozen(beyond_lengths),
            reach=_frozen((beyond_lengths + lengths).T + 0j),
            length_powers=_frozen(lengths[:, :, None] ** np.arange(4) + 0j),
            lengths_column=_frozen(lengths[:, :, None].copy()),
            ei_l=_frozen(ei_l),
            damping_column=_frozen(model.damping[:, None].copy()),
            friction=_frozen(friction),
            drag=bool(np.any(model.drag)),
            drag_ratio=_frozen((model.drag / model.rho_s)[:, None, None]),
            rho_s_matrix=_frozen(model.rho_s[:, None, None].copy()),
            gravity=_frozen(model.gravity[:, 0] + 1j * model.gravity[:, 1]),
            upper=_frozen(upper),
            index=_frozen(index),
            beyond_j=_frozen(np.where(upper[None], lengths[:, :, None], 0.0)),
            zero_matrix=_frozen(np.zeros((model.n_ropes, n, n))),
            complex_lengths=_frozen(lengths + 0j),
            complex_l2=_frozen(l2 + 0j),
            complex_beyond_lengths=_frozen(beyond_lengths + 0j),
            i_lengths=_frozen(1j * lengths),
            i_l3=_frozen(1j * l3),
            total_length=_frozen(lengths.sum(axis=1)),
            tip_load_conj=_frozen(model.tip_load[:, 0] - 1j * model.tip_load[:, 1]),
        )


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
    def _trusted(cls, *values: np.ndarray) -> "Clamp":
        """A Clamp from arrays already checked (hot paths skip the validation)."""
        clamp = object.__new__(cls)
        for name, value in zip(_CLAMP_FIELDS, values):
            object.__setattr__(clamp, name, value)
        return clamp

    def advanced(self, dt: float) -> "Clamp":
        """The clamps ``dt`` seconds later, at constant acceleration."""
        if self.still.all():
            return self
        return Clamp._trusted(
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
        return _frozen(~moving)

    def take(self, index: np.ndarray) -> "Clamp":
        """The clamps at ``index``."""
        return Clamp._trusted(*(getattr(self, name)[index] for name in _CLAMP_FIELDS))


_CLAMP_FIELDS = ("position", "angle", "velocity", "angular_velocity", "acceleration", "angular_acceleration")

ClampPath = Union[Clamp, Callable[[float], Clamp]]
"""A clamp for a step: a :class:`Clamp` (extrapolated at constant acceleration
over the step) or a function of the time since the start of the step."""


def clamp_at(clamp: ClampPath, dt: float) -> Clamp:
    """The clamp ``dt`` seconds into a step."""
    return clamp.advanced(dt) if isinstance(clamp, Clamp) else clamp(dt)


def _complex(pairs: np.ndarray) -> np.ndarray:
    return pairs[..., 0] + 1j * pairs[..., 1]


def _pairs(values: np.ndarray) -> np.ndarray:
    return np.stack((values.real, values.imag), axis=-1)


def _as_complex(pairs: np.ndarray) -> np.ndarray:
    """(..., 2) float as (...) complex, a view when contiguous."""
    return np.ascontiguousarray(pairs).view(complex)[..., 0]


def _as_pairs(values: np.ndarray) -> np.ndarray:
    """(...) complex as (..., 2) float, a view when contiguous."""
    values = np.ascontiguousarray(values)
    return values.view(float).reshape(*values.shape, 2)


def _diagonal(matrices: np.ndarray) -> np.ndarray:
    """Writable view (B, N) of the diagonals of contiguous (B, N, N) matrices."""
    n = matrices.shape[-1]
    return matrices.reshape(matrices.shape[0], n * n)[:, :: n + 1]


def _beyond(per_element: np.ndarray) -> np.ndarray:
    """``sum_{e > i}`` along the last axis (exactly 0 on the last element)."""
    running = per_element.cumsum(axis=-1)
    return running[..., -1:] - running


# columns of element_integrals (12 = conj of column 8) that S = k0 I0 + k1 I1 + k2 I2
# needs: per k, I_k(1), J_k, int conj(I0) I_k dx and int conj(I1) I_k dx
_SWEPT_COLUMNS = np.array([[0, 4, 7, 12], [1, 5, 8, 10], [2, 6, 9, 11]])


def _swept_table(f: np.ndarray) -> np.ndarray:
    """(..., N, 3, 4) complex: row k of an element maps ``k_k`` to the four moments of ``S``."""
    return np.concatenate((f, np.conj(f[..., 8:9])), axis=-1)[..., _SWEPT_COLUMNS]


def _swept_force(k: np.ndarray, geometry: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Generalized force (per unit rhoS) of the swept field ``sigma``, linear in ``k``.

    ``k`` (3, ..., N) are the coefficients of ``S = k0 I0 + k1 I1 + k2 I2`` per
    element (the last axis); extra leading axes (a derivative index) broadcast
    against the geometry ``(lengths, lengths + 0j, l3, eps, rho_mean, g_eps, d, own, table)``
    (``rho_mean = gate + eps l J0`` the mean of ``rho`` over the element,
    ``own = conj(i eps J1)``, ``table`` of :func:`_swept_table`). Returns the
    force ``int J^T sigma ds`` (..., N) and the per-element ``int sigma du``
    and ``int rho x sigma du``.
    """
    lengths, complex_lengths, l3, eps, rho_mean, g_eps, d, own, table = geometry
    # S(1), int S dx, int conj(I0) S dx, int conj(I1) S dx: one small matmul per element
    axes = tuple(range(1, k.ndim))
    moments = (k.transpose(*axes, 0)[..., None, :] @ table)[..., 0, :]
    end_s, mean_s, with_0, with_1 = moments.transpose(k.ndim - 1, *range(k.ndim - 1))
    increment = eps * end_s
    sigma_start = increment.cumsum(axis=-1) - increment
    sigma_e = complex_lengths * (sigma_start + eps * mean_s)
    rho_x_sigma_e = lengths * ((np.conj(rho_mean) * sigma_start + g_eps * mean_s).imag + lengths * with_0.imag)
    own_sigma_e = l3 * ((own * sigma_start).real + with_1.imag)
    beyond_sigma = _beyond(sigma_e)
    force = lengths * _beyond(rho_x_sigma_e) - (np.conj(d) * beyond_sigma).real + own_sigma_e
    return force, sigma_e, rho_x_sigma_e


# --------------------------------------------------------------- assembly
def _chain(model: RopeModel, curvatures: np.ndarray, angle: np.ndarray, ends_only: bool = False) -> tuple:
    """Element integrals and the chain of elements from the clamp, for B ropes.

    Returns ``f`` (B, N, 12) of :func:`element_integrals` (with ``ends_only``,
    only its first three columns ``I_k(1)``, the same values: the closed forms
    instead of the quadrature beyond the series' turns), the element start
    directions ``eps`` (B, N) and ``eps l``, ``eps l^2``, the gates ``r_e - r0``
    (B, N), the tip ``r(L) - r0`` (B,), ``d`` (B, N) (``J_i = i l_i rho - d_i``
    beyond element i) and the tip Jacobian ``J(L)`` (B, N), all complex.
    """
    lengths = model.lengths
    const = model.constants
    turn = curvatures * lengths
    start = angle[:, None] + turn.cumsum(axis=1) - turn
    if ends_only and float(np.abs(turn).max()) > SERIES_TURN_LIMIT:
        f = psi_moments(1j * turn)  # what _quadrature_integrals puts in these columns
    else:
        f = element_integrals(turn)
    eps = np.exp(1j * start)
    # complex copies of the lengths: a complex-by-real product costs a cast
    eps_l = eps * const.complex_lengths
    eps_l2 = eps * const.complex_l2
    chord = eps_l * f[:, :, 0]
    gate_next = chord.cumsum(axis=1)  # r_{e+1} - r0
    gate = gate_next - chord  # r_e - r0
    tip = gate_next[:, -1]
    d = 1j * (const.complex_lengths * gate_next - eps_l2 * f[:, :, 1])
    tip_jac = const.i_lengths * tip[:, None] - d
    return f, eps, eps_l, eps_l2, gate, tip, d, tip_jac


@dataclass(frozen=True, eq=False)
class Assembly:
    """Everything one step needs at one configuration of B ropes.

    Attributes
    ----------
    mass : (B, N, N) M, symmetric positive definite
    force : (B, N) f, all generalized forces at this state
    damping : (B, N, N) ``-df/dq'`` of the friction and drag (``gamma K + nu / rhoS M``)
    gyroscopic : (B, N, N) ``df/dq'`` of the centripetal force (quadratic in the
        rates, zero at rest; not symmetric), for implicit steps
    stiffness : (B, N, N) or None, ``H``: ``EI diag(l)`` plus the Hessian of the
        gravity (effective: ``g - r0''``) and tip-load potential; the velocity
        and clamp-rotation terms are left out (explicit)
    tip_jacobian : (B, 2, N) ``dr(L)/dq``
    tip_offset : (B, 2) ``r(L) - r0``
    """

    mass: np.ndarray
    force: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray
    stiffness: np.ndarray | None
    tip_jacobian: np.ndarray
    tip_offset: np.ndarray
    # per-rope totals kept for energy, momentum and the clamp reaction
    sum_rho: np.ndarray  # (B,) complex int rho ds
    sum_rho2: np.ndarray  # (B,) int |rho|^2 ds
    mean_jacobian: np.ndarray  # (B, N) complex, -int J ds  (Z)
    swing: np.ndarray  # (B, N) int rho x J ds  (P)
    sum_sigma: np.ndarray  # (B,) complex int sigma ds
    moment_sigma: np.ndarray  # (B,) int rho x sigma ds


def assemble(
    model: RopeModel,
    state: RopeState,
    clamp: Clamp,
    tip_force: np.ndarray | None = None,
    *,
    stiffness: bool = True,
    gyroscopic: bool = True,
) -> Assembly:
    """Mass matrix, forces and (optionally) the stiffness of B ropes at one state.

    Parameters
    ----------
    model : RopeModel of B ropes
    state : RopeState (B, N)
    clamp : Clamp (B,) at this instant
    tip_force : (B, 2), optional
        External force at the tip (force), added to ``model.tip_load`` but not
        to the potential energy (its work is the caller's).
    stiffness : bool
        Also build ``H`` (needed by implicit steps, not by explicit evaluations).
    gyroscopic : bool
        Also build ``df/dq'`` of the centripetal force (zeros when False, or at rest).
    """
    q, v = state.curvatures, state.rates
    lengths = model.lengths
    rho_s = model.rho_s
    const = model.constants
    l2, l3 = const.l2, const.l3
    gamma = const.beyond_lengths

    f, eps, eps_l, eps_l2, gate, tip, d, tip_jac = _chain(model, q, clamp.angle)
    _, _, _, _, f4, f5, _, f7, f8, _, f10, _ = f.transpose(2, 0, 1)
    lengths_c = const.complex_lengths

    # integrals over each element of rho = r - r0 = gate + eps l I0(x) and of
    # the own Jacobian column o = i eps l^2 I1(x) (du = l dx)
    g_eps = np.conj(gate) * eps
    sum_rho_e = lengths_c * gate + eps_l2 * f4
    sum_rho2_e = lengths * (gate.real**2 + gate.imag**2) + const.two_l2 * (g_eps * f4).real + l3 * f7.real
    sum_own_e = eps * const.i_l3 * f5
    cross_e = l3 * ((g_eps * f5).real + lengths * f8.real)
    alpha = _beyond(sum_rho2_e)
    beta = 1j * _beyond(sum_rho_e)
    red = beta.real * d.real + beta.imag * d.imag
    swing = lengths * alpha - red + cross_e
    mean_jac = const.complex_beyond_lengths * d - lengths_c * beta - sum_own_e
    # M_ij = rhoS (l_i P_j + Re(conj(d_i) Z_j)) above the diagonal, mirrored below
    left = np.concatenate((const.lengths_column, _as_pairs(d)), axis=2)
    right = np.concatenate((swing[:, :, None], _as_pairs(mean_jac)), axis=2)
    full = left @ np.swapaxes(right, 1, 2)
    mass = np.where(const.upper, full, np.swapaxes(full, 1, 2))
    _diagonal(mass)[...] = (
        lengths * (lengths * alpha - 2.0 * red) + gamma * (d.real**2 + d.imag**2) + const.l5 * f10.real
    )
    mass *= const.rho_s_matrix

    r0_vel = _as_complex(clamp.velocity)
    g_eff = const.gravity - _as_complex(clamp.acceleration)
    loads = model.tip_load if tip_force is None else model.tip_load + tip_force
    loads_conj = np.conj(_as_complex(loads))
    w0, a0 = clamp.angular_velocity, clamp.angular_acceleration

    ei_l = const.ei_l
    force = (
        (tip_jac * loads_conj[:, None]).real
        - rho_s[:, None] * ((mean_jac * np.conj(g_eff)[:, None]).real + a0[:, None] * swing)
        - ei_l * (q - model.natural_curvatures + const.damping_column * v)
    )

    # centripetal: theta' = c0 + c1 u inside element e, so that inside it
    # sigma = sigma_e + eps S(x), S = k0 I0 + k1 I1 + k2 I2 with
    # (k0, k1, k2) = (c0^2 l, 2 c0 c1 l^2, c1^2 l^3); c0 is w0 everywhere when v = 0
    moving = bool(v.any() or w0.any())
    matrix_g = const.zero_matrix
    if moving:
        lv = lengths * v
        c0 = w0[:, None] + lv.cumsum(axis=1) - lv
        own = np.conj(1j * eps * f5)
        geometry = (lengths, lengths_c, l3, eps, gate + eps_l * f4, g_eps, d, own, _swept_table(f))
        k = np.stack((c0 * c0 * lengths, 2.0 * c0 * v * l2, v * v * l3))
        centripetal, sigma_e, rho_x_sigma_e = _swept_force(k, geometry)
        force += rho_s[:, None] * centripetal
        sum_sigma = sigma_e.sum(axis=1)
        moment_sigma = rho_x_sigma_e.sum(axis=1)
    else:
        sum_sigma = np.zeros(q.shape[0], dtype=complex)
        moment_sigma = np.zeros(q.shape[0])
    if gyroscopic and moving:
        # the derivative in the rates (linear in k): dk/dv_j is (2 c0 l, 2 c1 l^2, 0) l_j
        # on the elements beyond j and (0, 2 c0 l^2, 2 c1 l^3) on element j
        index = const.index
        beyond_j = const.beyond_j  # (B, j, e)
        dk = np.zeros((3, *beyond_j.shape))
        dk[0] = beyond_j * (2.0 * c0 * lengths)[:, None, :]
        dk[1] = beyond_j * (2.0 * v * l2)[:, None, :]
        dk[1][:, index, index] += 2.0 * c0 * l2
        dk[2][:, index, index] = 2.0 * v * l3
        wide = tuple(part[:, None] for part in geometry)
        matrix_g = rho_s[:, None, None] * np.swapaxes(_swept_force(dk, wide)[0], 1, 2)

    damping = const.friction
    if const.drag:
        nu = model.drag
        drag_matrix = const.drag_ratio * mass
        damping = damping + drag_matrix
        clamp_drag = w0[:, None] * swing - (mean_jac * np.conj(r0_vel)[:, None]).real
        force -= nu[:, None] * clamp_drag + (drag_matrix @ v[:, :, None])[:, :, 0]

    hessian = None
    if stiffness:
        # tangent moments tau_k = int_e u^k t du = eps l^(k+1) I_k(1), k = 0..3
        tau = (eps_l[:, :, None] * f[:, :, :4] * const.length_powers).T
        weight = rho_s * np.conj(g_eff)
        moments = weight * (const.reach * tau[:3] - tau[1:]) + loads_conj * tau[:3]
        hessian = load_hessian(np.swapaxes(moments, 1, 2), lengths)
        _diagonal(hessian)[...] += ei_l

    return Assembly(
        mass=mass,
        force=force,
        damping=damping,
        gyroscopic=matrix_g,
        stiffness=hessian,
        tip_jacobian=np.swapaxes(_as_pairs(tip_jac), 1, 2),
        tip_offset=_as_pairs(tip),
        sum_rho=sum_rho_e.sum(axis=1),
        sum_rho2=sum_rho2_e.sum(axis=1),
        mean_jacobian=mean_jac,
        swing=swing,
        sum_sigma=sum_sigma,
        moment_sigma=moment_sigma,
    )


def accelerations(
    model: RopeModel, state: RopeState, clamp: Clamp, tip_force: np.ndarray | None = None
) -> np.ndarray:
    """``q'' = M^-1 f`` (B, N): the right-hand side of the equations of motion."""
    parts = assemble(model, state, clamp, tip_force, stiffness=False)
    return np.linalg.solve(parts.mass, parts.force[..., None])[..., 0]


# --------------------------------------------------------------- energies
def energy(model: RopeModel, state: RopeState, clamp: Clamp, parts: Assembly | None = None) -> np.ndarray:
    """Total mechanical energy (B,): kinetic plus elastic, gravity and tip-load potential.

    The kinetic part includes the clamp's motion; the potential uses the
    constant ``model.tip_load`` (an external tip force is not part of it).
    """
    if parts is None:
        parts = assemble(model, state, clamp, stiffness=False)
    return kinetic_energy(model, state, clamp, parts) + potential_energy(model, state, clamp, parts)


def potential_energy(model: RopeModel, state: RopeState, clamp: Clamp, parts: Assembly | None = None) -> np.ndarray:
    """Elastic, gravity and tip-load potential energy (B,) (force x unit)."""
    if parts is None:
        parts = assemble(model, state, clamp, stiffness=False)
    const = model.constants
    r0 = _as_complex(clamp.position)
    bend = state.curvatures - model.natural_curvatures
    elastic = 0.5 * model.ei * (model.lengths * bend * bend).sum(axis=1)
    gravity = -model.rho_s * (np.conj(const.gravity) * (const.total_length * r0 + parts.sum_rho)).real
    tip = -(const.tip_load_conj * (r0 + _as_complex(parts.tip_offset))).real
    return elastic + gravity + tip


def kinetic_energy(model: RopeModel, state: RopeState, clamp: Clamp, parts: Assembly | None = None) -> np.ndarray:
    """``rhoS / 2 int |r'|^2 ds`` (B,), the clamp's motion included."""
    if parts is None:
        parts = assemble(model, state, clamp, stiffness=False)
    v = state.rates
    relative = 0.5 * np.einsum("bi,bij,bj->b", v, parts.mass, v)
    if clamp.still.all():
        # the clamp's terms are products with its zero velocities
        return relative
    r0_vel = _complex(clamp.velocity)
    w0 = clamp.angular_velocity
    z = parts.mean_jacobian
    cross = np.sum((-(z.real * r0_vel.real[:, None] + z.imag * r0_vel.imag[:, None]) + w0[:, None] * parts.swing) * v, axis=1)
    frame = 0.5 * (
        model.lengths.sum(axis=1) * np.abs(r0_vel) ** 2
        + w0 * w0 * parts.sum_rho2
        + 2.0 * w0 * np.real(np.conj(r0_vel) * 1j * parts.sum_rho)
    )
    return relative + model.rho_s * (cross + frame)


# ----------------------------------------------------------- tip coupling
@dataclass(frozen=True, eq=False)
class TipCoupling:
    """What a point constraint at the rope tip needs, for B ropes.

    Attributes
    ----------
    position : (B, 2) world position of the tip (unit)
    velocity : (B, 2) its velocity (unit / s), clamp motion included
    inverse_mass : (B, 2, 2) ``W = J(L) M^-1 J(L)^T`` (1 / mass): an impulse
        ``P`` at the tip changes the tip velocity by ``W P``
    mobility : (B, N, 2) ``M^-1 J(L)^T``: the same impulse changes the rates by ``mobility P``
    """

    position: np.ndarray
    velocity: np.ndarray
    inverse_mass: np.ndarray
    mobility: np.ndarray


@dataclass(frozen=True, eq=False)
class TipMotion:
    """Where the tips of B ropes are and how they move: kinematics alone, no mass matrix.

    Attributes
    ----------
    position : (B, 2) world position of the tip (unit)
    velocity : (B, 2) its velocity (unit / s), clamp motion included
    jacobian : (B, 2, N) ``dr(L)/dq``
    """

    position: np.ndarray
    velocity: np.ndarray
    jacobian: np.ndarray


def _tip_motion(state: RopeState, clamp: Clamp, jacobian: np.ndarray, offset: np.ndarray) -> TipMotion:
    rel = np.einsum("bkn,bn->bk", jacobian, state.rates)
    velocity = _pairs(_complex(clamp.velocity) + clamp.angular_velocity * 1j * _complex(offset)) + rel
    return TipMotion(clamp.position + offset, velocity, jacobian)


def tip_motion(model: RopeModel, state: RopeState, clamp: Clamp) -> TipMotion:
    """Tip position, velocity and Jacobian of B ropes, without assembling the dynamics.

    A fraction of an assembly (only the chords and first moments of the
    elements, no quadrature for strongly bent ones): what a caller needs that
    already holds the tip's mobility (for instance that of the implicit step
    it just made), bit-identical to the same fields of :func:`tip_coupling`.
    """
    _, _, _, _, _, tip, _, tip_jac = _chain(model, state.curvatures, clamp.angle, ends_only=True)
    return _tip_motion(state, clamp, np.swapaxes(_as_pairs(tip_jac), 1, 2), _pairs(tip))


def tip_coupling(model: RopeModel, state: RopeState, clamp: Clamp, parts: Assembly | None = None) -> TipCoupling:
    """Tip position, velocity, inverse effective mass and mobility of B ropes.

    Parameters
    ----------
    parts : Assembly, optional
        The assembly at exactly this ``state`` and ``clamp`` (any ``tip_force``,
        with or without stiffness), when the caller has it: then nothing is
        assembled again and only the (B, N, N) solve for the mobility is made.
        ``StepResult.end_assembly`` of an integrator step is such an assembly
        for the step's returned state and end clamp.
    """
    if parts is None:
        parts = assemble(model, state, clamp, stiffness=False, gyroscopic=False)
    jac = parts.tip_jacobian
    mobility = np.linalg.solve(parts.mass, np.swapaxes(jac, 1, 2))
    motion = _tip_motion(state, clamp, jac, parts.tip_offset)
    return TipCoupling(
        position=motion.position,
        velocity=motion.velocity,
        inverse_mass=jac @ mobility,
        mobility=mobility,
    )


def apply_tip_impulse(state: RopeState, coupling: TipCoupling, impulse: np.ndarray) -> RopeState:
    """The state after an impulse (B, 2) (force x s) at the tips: ``q' += M^-1 J(L)^T P``."""
    impulse = np.asarray(impulse, dtype=float).reshape(-1, 2)
    return RopeState(state.curvatures, state.rates + np.einsum("bnk,bk->bn", coupling.mobility, impulse))


# --------------------------------------------------------- clamp reaction
def clamp_reaction(
    model: RopeModel,
    state: RopeState,
    clamp: Clamp,
    accelerations: np.ndarray,
    tip_force: np.ndarray | None = None,
    parts: Assembly | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Force (B, 2) and torque (B,) that the clamps exert on the ropes.

    From the balance of linear momentum and of angular momentum about the
    clamp point: ``F = rhoS int r'' ds - rhoS L g - F_tip + nu int r' ds`` and
    ``T = int rho x (rhoS r'' - rhoS g + nu r') ds - rho(L) x F_tip``. A body
    carrying the clamp receives ``-F`` at the clamp point and ``-T``.

    Parameters
    ----------
    accelerations : (B, N) ``q''`` at this instant (an integrator's step gives
        ``(q'_{n+1} - q'_n) / h``)
    """
    if parts is None:
        parts = assemble(model, state, clamp, tip_force, stiffness=False)
    rho_s, nu = model.rho_s, model.drag
    total_length = model.lengths.sum(axis=1)
    r0_vel, r0_acc = _complex(clamp.velocity), _complex(clamp.acceleration)
    w0, a0 = clamp.angular_velocity, clamp.angular_acceleration
    g = _complex(model.gravity)
    load = _complex(model.tip_load) if tip_force is None else _complex(model.tip_load + tip_force)
    z, p = parts.mean_jacobian, parts.swing
    v = state.rates
    accel_integral = (
        total_length * r0_acc + a0 * 1j * parts.sum_rho - np.sum(z * accelerations, axis=1) - parts.sum_sigma
    )
    velocity_integral = total_length * r0_vel + w0 * 1j * parts.sum_rho - np.sum(z * v, axis=1)
    force = rho_s * (accel_integral - total_length * g) - load + nu * velocity_integral
    tip = _complex(parts.tip_offset)
    torque = (
        rho_s
        * (
            np.imag(np.conj(parts.sum_rho) * (r0_acc - g))
            + a0 * parts.sum_rho2
            + np.sum(p * accelerations, axis=1)
            - parts.moment_sigma
        )
        - np.imag(np.conj(tip) * load)
        + nu * (np.imag(np.conj(parts.sum_rho) * r0_vel) + w0 * parts.sum_rho2 + np.sum(p * v, axis=1))
    )
    return _pairs(force), torque
