"""What the dynamics needs from the shape of B ropes alone: the chain of elements and the mass matrix.

The shape is the curvatures ``q`` and the clamp angle ``theta0``; the clamp's
position only translates the rope, and the rates and clamp motion enter the
forces (:mod:`game.solver.dynamics`), not this. Positions are complex
numbers relative to the clamp point, ``rho = r - r0``.

Beyond its own element a Jacobian column is affine in the position,
``J_i(s) = i l_i rho(s) - d_i``, and inside it it is
``o(s) = i exp(i theta_i) int_0^u v exp(i kappa_i v) dv``. So the mass matrix
``M = rhoS int J^T J ds`` reduces to per-element integrals (of ``rho``,
``|rho|^2``, ``o``, ``|o|^2``, ``rho x o``: the columns of
:func:`~game.solver.dynamics.element_integrals.element_columns`) and suffix sums over
the elements beyond: ``M_ij = rhoS (l_i P_j + Re(conj(d_i) Z_j))`` for
``i < j`` with ``P_j = int rho x J_j ds`` and ``-Z_j = int J_j ds``, built in
O(N^2) without quadrature nodes.

:func:`geometry` is a pure function and remembers nothing: what a step can
reuse of a shape, the engine passes on by value (its ``Reuse``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .element_integrals import element_columns
from .model import RopeModel, frozen

# columns of the centripetal table: per k, I_k(1), J_k, int conj(I0) I_k dx and
# int conj(I1) I_k dx; column 12 is L_10 = int conj(I1) I0 dx
_SWEPT_COLUMNS = np.array([[0, 4, 7, 12], [1, 5, 8, 10], [2, 6, 9, 11]])


@dataclass(frozen=True, eq=False)
class Geometry:
    """The shape of B ropes of N elements and everything the dynamics derives from it alone.

    Arrays are read-only. Complex values are positions or directions in the
    plane (``x + i y``), relative to the clamp point. The chain of elements
    is built at once; the mass matrix and the integrals that go with it
    (:class:`Inertia`) on first use, so that a caller that only wants the
    tip's kinematics (:func:`game.solver.dynamics.tip_motion`) does not pay for them.

    Attributes
    ----------
    model : RopeModel
    curvatures : (B, N) q (1/unit)
    angle : (B,) theta0 (rad)
    columns : (13, B, N) complex element integrals (element_columns of ``q l``)
    eps : (B, N) complex direction at the start of each element
    scaled : (6, B, N) complex ``eps`` times the first six columns, each scaled by
        :attr:`~game.solver.dynamics.model.ModelConstants.column_scales`: the tangent
        moments ``tau_k = int_e u^k t du`` (k = 0..3, ``tau_0`` the chord), then
        ``int_e (rho - gate) du`` and the own Jacobian column's integral ``int_e o du``
    gate : (B, N) complex start of each element ``r_e - r0``
    tip : (B,) complex ``r(L) - r0``
    d : (B, N) complex, ``J_i = i l_i rho - d_i`` beyond element i
    tip_jacobian : (B, N) complex ``J(L) = dr(L)/dq``
    """

    model: RopeModel
    curvatures: np.ndarray
    angle: np.ndarray
    columns: np.ndarray
    eps: np.ndarray
    scaled: np.ndarray
    gate: np.ndarray
    tip: np.ndarray
    d: np.ndarray
    tip_jacobian: np.ndarray

    @property
    def tau(self) -> np.ndarray:
        """(4, B, N) complex tangent moments ``int_e u^k t du``, k = 0..3 (``scaled[:4]``)."""
        return self.scaled[:4]

    @cached_property
    def inertia(self) -> "Inertia":
        """The mass matrix and the per-element integrals of ``rho`` (:class:`Inertia`)."""
        return _inertia(self)

    @property
    def mass(self) -> np.ndarray:
        """(B, N, N) M, symmetric positive definite (mass x unit^4: J is unit^2 per 1/unit)."""
        return self.inertia.mass

    @property
    def swing(self) -> np.ndarray:
        """(B, N) ``P = int rho x J ds`` (``rho x J = Im(conj(rho) J)``)."""
        return self.inertia.swing

    @property
    def mean_jacobian(self) -> np.ndarray:
        """(B, N) complex ``Z = -int J ds``."""
        return self.inertia.mean_jacobian

    @cached_property
    def sum_rho(self) -> np.ndarray:
        """(B,) complex ``int rho ds``."""
        return self.inertia.sum_rho_elements.sum(axis=1)

    @cached_property
    def sum_rho2(self) -> np.ndarray:
        """(B,) ``int |rho|^2 ds``."""
        return self.inertia.sum_rho2_elements.sum(axis=1)

    @cached_property
    def tip_jacobian_pairs(self) -> np.ndarray:
        """(B, 2, N) ``J(L)`` as x and y rows."""
        return complex_rows(self.tip_jacobian)

    @cached_property
    def tip_pairs(self) -> np.ndarray:
        """(B, 2) ``r(L) - r0``."""
        return frozen(np.array((self.tip.real, self.tip.imag)).T)

    @cached_property
    def swept(self) -> "Swept":
        """What the centripetal terms need beyond the chain (:class:`Swept`), built on first use."""
        inertia = self.inertia
        return Swept(
            table=self.columns[_SWEPT_COLUMNS],
            eps=self.eps,
            rho_mean_conj=np.conj(inertia.sum_rho_elements * self.model.constants.inverse_lengths),
            g_eps=inertia.gate_conj * self.eps,
            own=np.conj(self.scaled[5]),
            d_conj=inertia.d_conj,
        )

    @cached_property
    def field_table(self) -> np.ndarray:
        """(3, 4, B, N) complex :attr:`Swept.table` with the factors the direct field evaluation applies folded in.

        Row k is scaled by ``(l, 2 l^2, l^3)[k]`` (the coefficients ``k_k``
        without their rates) and output c by ``(eps, eps, l, -i l^3)[c]``
        (see :func:`game.solver.dynamics._swept_field`).
        """
        const = self.model.constants
        outputs = np.array((self.eps, self.eps, const.complex_lengths, const.minus_i_l3))
        return frozen(self.swept.table * (const.coefficient_scales * outputs))

    @cached_property
    def rate_derivative_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(s_rho, h, h_o)`` (B, N) complex, the shape's part of the centripetal rate derivative.

        ``s_rho = sum_{e > i} l_e rho_mean_conj_e``, ``h = -i l s_rho - (sum_{e > i} l_e) conj(d)``,
        ``h_o = h + l^3 own`` (see :func:`game.solver.dynamics._centripetal`).
        """
        const = self.model.constants
        swept = self.swept
        s_rho = (const.complex_lengths * swept.rho_mean_conj) @ const.beyond_complex
        h = -1j * const.complex_lengths * s_rho - const.complex_beyond_lengths * swept.d_conj
        return s_rho, h, h + swept.own


@dataclass(frozen=True, eq=False)
class Inertia:
    """The mass matrix of a :class:`Geometry` and the per-element integrals it is made of (read-only).

    Attributes (B ropes, N elements)
    ----------
    mass : (B, N, N) M
    swing : (B, N) ``P = int rho x J ds``
    mean_jacobian : (B, N) complex ``Z = -int J ds``
    sum_rho_elements : (B, N) complex ``int_e rho du``
    sum_rho2_elements : (B, N) ``int_e |rho|^2 du``
    gate_conj : (B, N) complex ``conj(gate)``
    d_conj : (B, N) complex ``conj(d)``
    """

    mass: np.ndarray
    swing: np.ndarray
    mean_jacobian: np.ndarray
    sum_rho_elements: np.ndarray
    sum_rho2_elements: np.ndarray
    gate_conj: np.ndarray
    d_conj: np.ndarray


@dataclass(frozen=True, eq=False)
class Swept:
    """Per-element values of the shape that the centripetal field ``sigma`` and its rate derivative read.

    Attributes (B ropes, N elements, complex)
    ----------
    table : (3, 4, B, N) row k maps the coefficient ``k_k`` of ``S = k0 I0 + k1 I1 + k2 I2``
        to ``S(1)``, ``int S dx``, ``int conj(I0) S dx``, ``int conj(I1) S dx``
    eps : (B, N) direction at the start of each element
    rho_mean_conj : (B, N) conjugate mean of ``rho`` over each element
    g_eps : (B, N) ``conj(gate) eps``
    own : (B, N) ``conj(int_e o du) = conj(i eps l^3 J1)``
    d_conj : (B, N) ``conj(d)``
    """

    table: np.ndarray
    eps: np.ndarray
    rho_mean_conj: np.ndarray
    g_eps: np.ndarray
    own: np.ndarray
    d_conj: np.ndarray


def complex_rows(values: np.ndarray) -> np.ndarray:
    """(B, N) complex as (B, 2, N) x and y rows, read-only."""
    return frozen(np.array((values.real, values.imag)).transpose(1, 0, 2))


def geometry(model: RopeModel, curvatures: np.ndarray, angle: np.ndarray) -> Geometry:
    """The :class:`Geometry` of B ropes with curvatures ``q`` (B, N) and clamp angles (B,): a pure function."""
    return _build(model, frozen(np.array(curvatures, dtype=float)), frozen(np.array(angle, dtype=float)))


def _build(model: RopeModel, q: np.ndarray, angle: np.ndarray) -> Geometry:
    const = model.constants
    turn = q * const.lengths
    columns = frozen(element_columns(turn))
    start = turn @ const.before
    start += angle[:, None]
    eps = frozen(np.exp(start * 1j))
    scaled = frozen(eps * (const.column_scales * columns[:6]))
    chord = scaled[0]
    gate_next = frozen(chord @ const.up_to)  # r_{e+1} - r0
    gate = frozen(gate_next - chord)
    d = frozen(const.i_lengths * gate_next - 1j * scaled[1])
    tip = gate_next[:, -1]
    return Geometry(
        model=model,
        curvatures=q,
        angle=angle,
        columns=columns,
        eps=eps,
        scaled=scaled,
        gate=gate,
        tip=tip,
        d=d,
        tip_jacobian=frozen(const.i_lengths * tip[:, None] - d),
    )


def _inertia(geo: Geometry) -> Inertia:
    const = geo.model.constants
    lengths, lengths_c = const.lengths, const.complex_lengths
    columns, scaled, gate, d = geo.columns, geo.scaled, geo.gate, geo.d
    # rho = gate + eps l I0(x) on each element, the own Jacobian column
    # o = i eps l^2 I1(x) (du = l dx); scaled[4] = int (rho - gate) du, scaled[5] = int o du
    gate_conj = np.conj(gate)
    sum_rho_e = lengths_c * gate + scaled[4]
    sum_rho2_e = (gate_conj * (sum_rho_e + scaled[4])).real + const.l3 * columns[7].real
    own_e = scaled[5]
    cross_e = (gate_conj * own_e).imag + const.l4 * columns[8].real
    beta = sum_rho_e @ const.i_beyond  # i sum_{e > i} int_e rho du
    d_conj = np.conj(d)
    swing = lengths * (sum_rho2_e @ const.beyond_real) - (d_conj * beta).real + cross_e
    mean_jac = const.complex_beyond_lengths * d - lengths_c * beta - own_e

    # M_ij = rhoS (l_i P_j + Re(conj(d_i) Z_j)) above the diagonal, mirrored below;
    # on the diagonal the own element's terms differ from that product by
    # l^5 Re L_11 - l cross + Re(conj(d) o)
    n_ropes, n = lengths.shape
    full = const.lengths_column * swing[:, None, :]
    full += (d_conj[:, :, None] * mean_jac[:, None, :]).real
    mass = np.where(const.upper, full, full.transpose(0, 2, 1))
    mass.reshape(n_ropes, n * n)[:, :: n + 1] += const.l5 * columns[10].real - lengths * cross_e + (d_conj * own_e).real
    mass *= const.rho_s_matrix
    return Inertia(
        mass=frozen(mass),
        swing=frozen(swing),
        mean_jacobian=frozen(mean_jac),
        sum_rho_elements=frozen(sum_rho_e),
        sum_rho2_elements=frozen(sum_rho2_e),
        gate_conj=frozen(gate_conj),
        d_conj=frozen(d_conj),
    )
