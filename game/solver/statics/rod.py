"""The super-circle rod: potential energy, its gradient and its Hessian.

A rod is a curve of N circular arcs (:class:`~game.solver.curve.ArcCurve`),
clamped at its origin, with constant bending stiffness ``EI`` (force unit^2),
lineic mass ``rhoS`` (mass / unit), natural curvatures ``kappa0`` (1/unit), a
constant gravity vector ``g`` (unit / s^2, any direction) and an optional
constant load ``F`` (force) at the free end. Its potential energy at the
curvatures ``kappa`` (the lengths, origin and clamp angle are the curve's) is

``E(kappa) = EI/2 sum_i l_i (kappa_i - kappa0_i)^2 - rhoS g . int_0^L r ds - F . r(L)``

with ``int_0^L r ds = L r0 + int_0^L (L - s) t ds`` (integration by parts).

Derivatives. ``d theta(s) / d kappa_i = a_i(s) = clip(s - s_i, 0, l_i)``,
``dt / d kappa_i = a_i n`` and ``dn / d kappa_i = -a_i t``. Gravity and the tip
load enter only through the resultant ``f(s) = rhoS (L - s) g + F`` of the loads
beyond ``s`` (``-F . r(L) = -F . r0 - int_0^L F . t ds``), so

- ``dE / d kappa_i = EI l_i (kappa_i - kappa0_i) - int_0^L a_i(s) f(s) . n(s) ds``,
- ``d2E / d kappa_i d kappa_j = EI l_i delta_ij + int_0^L a_i a_j f(s) . t(s) ds``.

The Hessian does not depend on ``kappa0``: ``H = EI D + rhoS S + T`` with
``D = diag(l)``, ``S`` the gravity part per unit ``rhoS`` and ``T`` the tip-load
part (zero without a load).

The integrals are Gauss-Legendre sums over the nodes of
:mod:`game.solver.statics.gauss` (exact to round-off for the node count
:func:`~game.solver.statics.gauss.nodes_needed` chooses, loops included), reduced
per element to three moments ``int (.) u^k t du``, ``k = 0, 1, 2``, because a
lever is ``l_i`` beyond its element, ``u`` inside it and 0 before it: the
gradient costs O(N Q) and the Hessian O(N Q + N^2). The energy itself is in
closed form. All core functions broadcast over leading batch axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from functools import cached_property, lru_cache
from typing import Any, Mapping

import numpy as np

from ..curve import CURVE_KEYS, ArcCurve
from ..errors import SolverInputError
from .gauss import gauss_unit, nodes_needed
from ..special import psi
from .stability import stiffness_thresholds

ROD_KEYS = (
    *CURVE_KEYS,
    "ei",
    "rho_s",
    "gravity",
    "natural_curvatures",
    "tip_force",
    "ei_min_exact",
    "ei_min_paper",
)
"""Keys of :meth:`Rod.to_dict`; :meth:`Rod.from_dict` needs all but :data:`_OPTIONAL_KEYS`."""

# absent: no tip load, thresholds recomputed from the loads
_OPTIONAL_KEYS = ("tip_force", "ei_min_exact", "ei_min_paper")


# ----------------------------------------------------------------- the core
_POWERS = np.arange(1, 4)


def _start_angles(theta0: Any, turn: np.ndarray) -> np.ndarray:
    """Tangent angle at the start of every element, shape of ``turn`` (..., N)."""
    start = np.cumsum(turn, axis=-1)
    start -= turn
    start += theta0 if np.ndim(theta0) == 0 else np.asarray(theta0, dtype=float)[..., None]
    return start


@lru_cache(maxsize=None)
def _moment_basis(nodes: int) -> np.ndarray:
    """``w_q x_q^j`` for j = 0, 1, 2 on ``[0, 1]``, shape (Q, 3), read-only."""
    x, w = gauss_unit(nodes)
    basis = w[:, None] * x[:, None] ** np.arange(3)
    basis.setflags(write=False)
    return basis


def load_moments(
    theta0: np.ndarray,
    curvatures: np.ndarray,
    lengths: np.ndarray,
    gravity: complex | np.ndarray,
    tip_force: complex | np.ndarray,
    nodes: int | None = None,
) -> np.ndarray:
    """Per-element moments ``m_k,e = int_e u^k conj(f(s)) t(s) du`` of the load.

    ``f(s) = (L - s) gravity + tip_force`` is the resultant of the loads beyond
    ``s``; ``u = l_e x`` is the local arclength in element ``e``. With
    ``A_e = L - s_e``, ``f = gravity (A_e - l_e x) + tip_force``, so
    ``m_k,e = l_e^(k+1) int_0^1 x^k conj(f) exp(i (theta_e + kappa_e l_e x)) dx``:
    the Gauss sums of all three are one matrix product.

    Parameters
    ----------
    theta0 : (...) clamp angle (rad)
    curvatures, lengths : (..., N)
    gravity : complex (...), the weight per unit length ``rhoS (gx + i gy)``
    tip_force : complex (...), ``Fx + i Fy``
    nodes : int, optional
        Gauss nodes per element; default :func:`nodes_needed`.

    Returns
    -------
    complex ndarray, shape (3, ..., N)
    """
    lengths = np.asarray(lengths, dtype=float)
    turn = np.asarray(curvatures, dtype=float) * lengths
    q = nodes_needed(turn, 1.0) if nodes is None else int(nodes)
    x, _ = gauss_unit(q)
    start_angle = _start_angles(theta0, turn)
    ends = np.cumsum(lengths, axis=-1)
    arm = ends[..., -1:] - ends
    arm += lengths
    weight = np.conj(gravity)
    tip = np.conj(tip_force)
    if np.ndim(weight) or np.ndim(tip):
        weight, tip = np.asarray(weight)[..., None], np.asarray(tip)[..., None]
    # conj(f) at the nodes, linear in x: conj(g) (A_e - l_e x) + conj(F)
    load = (weight * arm + tip)[..., None] - (weight * lengths)[..., None] * x
    load = load * np.exp(1j * (start_angle[..., None] + turn[..., None] * x))
    moments = (load @ _moment_basis(q)) * lengths[..., None] ** _POWERS  # (..., N, 3)
    return moments.transpose((moments.ndim - 1, *range(moments.ndim - 1)))


def _beyond(m0: np.ndarray) -> np.ndarray:
    """``sum_{e > i} m0_e`` for every i, shape of ``m0`` (complex)."""
    return m0 @ _beyond_matrix(m0.shape[-1])


@lru_cache(maxsize=64)
def _upper(n: int) -> np.ndarray:
    """(n, n) bool, read-only: the strict upper triangle."""
    upper = np.triu(np.ones((n, n), dtype=bool), k=1)
    upper.setflags(write=False)
    return upper


@lru_cache(maxsize=64)
def _beyond_matrix(n: int) -> np.ndarray:
    """(n, n) complex, read-only: ``x @ it`` is ``sum_{e > i} x_e`` (one matmul instead of two sums)."""
    beyond = _upper(n).T + 0j
    beyond.setflags(write=False)
    return beyond


def load_terms(
    moments: np.ndarray, lengths: np.ndarray, diagonal: np.ndarray | float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The load's gradient and Hessian from :func:`load_moments`.

    With ``a_i = l_i`` beyond element i, ``u`` inside it and 0 before, and
    ``b_i = sum_{e>i} m0_e``:

    - gradient ``-int a_i f . n ds = Im(l_i b_i + m1_i)`` (``f . n = -Im(conj(f) t)``),
    - Hessian ``int a_i a_j f . t ds``: for ``i < j`` only element ``j`` and those
      beyond see both levers, ``l_i Re(l_j b_j + m1_j)``; on the diagonal
      ``l_i^2 Re(b_i) + Re(m2_i)``.

    Parameters
    ----------
    moments : complex (3, ..., N)
    lengths : (..., N)
    diagonal : (..., N) or float, added to the Hessian's diagonal (the elastic ``EI l``, say)

    Returns
    -------
    gradient : (..., N), force x unit^2
    hessian : (..., N, N), symmetric, force x unit^3
    """
    m0, m1, m2 = moments
    lengths = np.asarray(lengths, dtype=float)
    beyond = _beyond(m0)
    reach = lengths * beyond + m1
    n = lengths.shape[-1]
    # l_min(i,j) Re(reach_max(i,j)): the outer product above the diagonal, its transpose below
    full = lengths[..., :, None] * reach.real[..., None, :]
    hessian = np.where(_upper(n), full, np.swapaxes(full, -1, -2))
    on_diagonal = lengths * lengths * beyond.real
    on_diagonal += m2.real
    on_diagonal += diagonal
    hessian.reshape(hessian.shape[:-2] + (n * n,))[..., :: n + 1] = on_diagonal
    return reach.imag, hessian


def load_gradient(moments: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The load's gradient ``-int a_i f . n ds``, shape (..., N); see :func:`load_terms`."""
    m0, m1, _ = moments
    return np.imag(np.asarray(lengths, dtype=float) * _beyond(m0) + m1)


def load_hessian(moments: np.ndarray, lengths: np.ndarray, diagonal: np.ndarray | float = 0.0) -> np.ndarray:
    """The load's Hessian ``int a_i a_j f . t ds`` (plus ``diagonal``), shape (..., N, N); see :func:`load_terms`."""
    return load_terms(moments, lengths, diagonal)[1]


def swept_integral(theta0: np.ndarray, curvatures: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """``int_0^L (L - s) t(s) ds`` in closed form, complex, shape (...).

    On element e, ``int_0^l (A - u) exp(i(theta_e + kappa u)) du =
    exp(i theta_e) (A l psi0(i kappa l) - l^2 psi1(i kappa l))`` with ``A = L - s_e``.
    """
    lengths = np.asarray(lengths, dtype=float)
    turn = np.asarray(curvatures, dtype=float) * lengths
    ends = np.cumsum(lengths, axis=-1)
    arm = ends[..., -1:] - ends + lengths
    z = 1j * turn
    per_element = np.exp(1j * _start_angles(theta0, turn)) * (arm * lengths * psi(z, 0) - lengths * lengths * psi(z, 1))
    return per_element.sum(axis=-1)


def tip_offset(theta0: np.ndarray, curvatures: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """``r(L) - r0``, complex, shape (...): the sum of the element chords."""
    lengths = np.asarray(lengths, dtype=float)
    turn = np.asarray(curvatures, dtype=float) * lengths
    return (lengths * psi(1j * turn, 0) * np.exp(1j * _start_angles(theta0, turn))).sum(axis=-1)


# ------------------------------------------------------------------ the rod
def _vector(values: Any, name: str, size: int | None = None) -> np.ndarray:
    try:
        array = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise SolverInputError(f"{name} must be numbers") from None
    if size is not None and array.size != size:
        raise SolverInputError(f"{name} must hold {size} numbers, not {array.size}")
    if not np.isfinite(array).all():
        raise SolverInputError(f"{name} must be finite numbers")
    array.setflags(write=False)
    return array


def _positive(value: Any, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise SolverInputError(f"{name} must be a number") from None
    if not number > 0.0 or not np.isfinite(number):
        raise SolverInputError(f"{name} must be a finite number > 0, not {value!r}")
    return number


def _threshold(value: Any, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise SolverInputError(f"{name} must be a number") from None
    if not number >= 0.0 or not np.isfinite(number):
        raise SolverInputError(f"{name} must be a finite number >= 0, not {value!r}")
    return number


@dataclass(frozen=True, eq=False)
class Rod:
    """A clamped super-circle with its physical parameters.

    Usually made by :func:`game.solver.statics.rest_rod`, which chooses
    ``natural_curvatures`` so that the rod rests in ``curve`` and ``ei`` so that
    the rest is stable.

    Attributes
    ----------
    curve : ArcCurve
        Rest shape; its lengths, origin and clamp angle are the rod's.
    ei : float
        Bending stiffness EI (force x unit^2), > 0.
    rho_s : float
        Lineic mass rhoS (mass / unit), > 0.
    gravity : ndarray, shape (2,)
        Gravity vector (unit / s^2), any direction.
    natural_curvatures : ndarray, shape (N,)
        kappa0 (1/unit).
    tip_force : ndarray, shape (2,)
        Constant load at the free end (force); zeros when none.
    ei_min_exact : float
        Exact stability threshold at the curve's curvatures: the Hessian there
        is positive definite iff ``ei > ei_min_exact`` (0 when every stiffness
        is). Computed from the loads when not given.
    ei_min_paper : float
        The paper's sufficient bound (its eq. 12), ``>= ei_min_exact``; computed
        when not given.

    The thresholds depend on the curve and the loads only, not on ``ei`` or
    ``natural_curvatures``; ``curve`` is a rest (the gradient vanishes there)
    when ``natural_curvatures`` come from paper eq. 9, as ``rest_rod``'s do.
    """

    curve: ArcCurve
    ei: float
    rho_s: float
    gravity: np.ndarray
    natural_curvatures: np.ndarray
    tip_force: np.ndarray = field(default_factory=lambda: np.zeros(2))
    ei_min_exact: float | None = None
    ei_min_paper: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.curve, ArcCurve):
            raise SolverInputError("a rod's curve must be an ArcCurve")
        set_ = object.__setattr__
        set_(self, "ei", _positive(self.ei, "ei"))
        set_(self, "rho_s", _positive(self.rho_s, "rho_s"))
        set_(self, "gravity", _vector(self.gravity, "gravity", 2))
        set_(self, "natural_curvatures", _vector(self.natural_curvatures, "natural_curvatures", self.curve.n_arcs))
        set_(self, "tip_force", _vector(self.tip_force, "tip_force", 2))
        if self.ei_min_exact is None or self.ei_min_paper is None:
            weight = self.rho_s * self._complex(self.gravity)
            moments = self._moments(self.curve.curvatures, weight, self._complex(self.tip_force))
            load = load_hessian(moments, self.curve.lengths)
            exact, paper = stiffness_thresholds(load, self.curve.lengths)
            set_(self, "ei_min_exact", exact if self.ei_min_exact is None else self.ei_min_exact)
            set_(self, "ei_min_paper", paper if self.ei_min_paper is None else self.ei_min_paper)
        set_(self, "ei_min_exact", _threshold(self.ei_min_exact, "ei_min_exact"))
        set_(self, "ei_min_paper", _threshold(self.ei_min_paper, "ei_min_paper"))

    @classmethod
    def _validated(
        cls,
        curve: ArcCurve,
        ei: float,
        rho_s: float,
        gravity: np.ndarray,
        natural_curvatures: np.ndarray,
        tip_force: np.ndarray,
        ei_min_exact: float,
        ei_min_paper: float,
    ) -> "Rod":
        """A rod from values the caller has already checked (the statics' fast path).

        ``__post_init__`` would re-validate every field, a fifth of the time of
        :func:`~game.solver.statics.rest_rod` at N = 10; the arrays are made
        read-only here as it would.
        """
        rod = object.__new__(cls)
        for array in (gravity, natural_curvatures, tip_force):
            array.setflags(write=False)
        values = (curve, ei, rho_s, gravity, natural_curvatures, tip_force, ei_min_exact, ei_min_paper)
        for name, value in zip(_FIELD_NAMES, values):
            object.__setattr__(rod, name, value)
        return rod

    # ------------------------------------------------------------ physics
    @property
    def n_arcs(self) -> int:
        """Number of elements N."""
        return self.curve.n_arcs

    @property
    def stable(self) -> bool:
        """Whether the Hessian at the curve's curvatures is positive definite.

        For a rod from ``rest_rod``: whether its rest in ``curve`` is a strict
        local minimum of the energy.
        """
        return self.ei > self.ei_min_exact

    def _kappa(self, kappa: Any) -> np.ndarray:
        kappa = np.asarray(kappa, dtype=float)
        if kappa.shape[-1:] != (self.n_arcs,):
            raise SolverInputError(f"kappa must end in {self.n_arcs} curvatures, not shape {kappa.shape}")
        return kappa

    def _complex(self, vector: np.ndarray) -> complex:
        return complex(vector[0], vector[1])

    def _moments(self, kappa: np.ndarray, gravity: complex, tip: complex) -> np.ndarray:
        return load_moments(self.curve.theta0, kappa, self.curve.lengths, gravity, tip)

    def energy(self, kappa: Any) -> np.ndarray:
        """Potential energy (force x unit) at curvatures ``kappa`` (..., N); shape (...)."""
        kappa = self._kappa(kappa)
        curve = self.curve
        lengths = curve.lengths
        elastic = 0.5 * self.ei * np.sum(lengths * (kappa - self.natural_curvatures) ** 2, axis=-1)
        r0 = self._complex(curve.origin)
        weight = self.rho_s * self._complex(self.gravity)
        tip = self._complex(self.tip_force)
        swept = swept_integral(curve.theta0, kappa, lengths)
        tip_position = r0 + tip_offset(curve.theta0, kappa, lengths)
        gravity = -np.real(np.conj(weight) * (curve.total_length * r0 + swept))
        load = -np.real(np.conj(tip) * tip_position)
        return elastic + gravity + load

    def gradient(self, kappa: Any) -> np.ndarray:
        """dE/dkappa (force x unit^2) at ``kappa`` (..., N); shape (..., N)."""
        kappa = self._kappa(kappa)
        lengths = self.curve.lengths
        moments = self._moments(kappa, self.rho_s * self._complex(self.gravity), self._complex(self.tip_force))
        return self.ei * lengths * (kappa - self.natural_curvatures) + load_gradient(moments, lengths)

    def hessian(self, kappa: Any) -> np.ndarray:
        """d2E/dkappa2 at ``kappa`` (..., N); shape (..., N, N), symmetric."""
        kappa = self._kappa(kappa)
        lengths = self.curve.lengths
        moments = self._moments(kappa, self.rho_s * self._complex(self.gravity), self._complex(self.tip_force))
        hessian = load_hessian(moments, lengths)
        n = self.n_arcs
        hessian.reshape(hessian.shape[:-2] + (n * n,))[..., :: n + 1] += self.ei * lengths
        return hessian

    def hessian_parts(self, kappa: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The split ``hessian(kappa) = ei * D + rho_s * S + T``.

        Returns
        -------
        D : (N, N) ``diag(lengths)``
        S : (..., N, N) gravity part per unit ``rho_s``
        T : (..., N, N) tip-load part (zeros without a load)
        """
        kappa = self._kappa(kappa)
        lengths = self.curve.lengths
        gravity = load_hessian(self._moments(kappa, self._complex(self.gravity), 0j), lengths)
        tip = load_hessian(self._moments(kappa, 0j, self._complex(self.tip_force)), lengths)
        return np.diag(lengths), gravity, tip

    @cached_property
    def hessian_min_eigenvalue(self) -> float:
        """Smallest eigenvalue of the Hessian at the rest curvatures (> 0 iff stable)."""
        return float(np.linalg.eigvalsh(self.hessian(self.curve.curvatures))[0])

    # --------------------------------------------------------------- JSON
    def to_dict(self) -> dict:
        """JSON-ready dict with the keys of :data:`ROD_KEYS`."""
        return {
            **self.curve.to_dict(),
            "ei": self.ei,
            "rho_s": self.rho_s,
            "gravity": [float(v) for v in self.gravity],
            "natural_curvatures": [float(v) for v in self.natural_curvatures],
            "tip_force": [float(v) for v in self.tip_force],
            "ei_min_exact": self.ei_min_exact,
            "ei_min_paper": self.ei_min_paper,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "Rod":
        """Inverse of :meth:`to_dict` (and of the ``rod`` command's output).

        ``tip_force`` may be absent (no load), and so may the thresholds (then
        computed from the loads); other extra keys are ignored.

        Raises
        ------
        SolverInputError
            When a key is missing or a value is not a finite number in range.
        """
        if not isinstance(data, Mapping):
            raise SolverInputError("a rod must be a JSON object")
        missing = [key for key in ROD_KEYS if key not in data and key not in _OPTIONAL_KEYS]
        if missing:
            raise SolverInputError(f"rod is missing key(s): {', '.join(missing)}")
        return cls(
            curve=ArcCurve.from_dict(data),
            ei=data["ei"],
            rho_s=data["rho_s"],
            gravity=data["gravity"],
            natural_curvatures=data["natural_curvatures"],
            tip_force=data.get("tip_force", (0.0, 0.0)),
            ei_min_exact=data.get("ei_min_exact"),
            ei_min_paper=data.get("ei_min_paper"),
        )


_FIELD_NAMES = tuple(f.name for f in fields(Rod))
