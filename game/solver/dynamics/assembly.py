"""Super-circle dynamics: generalized forces, stiffness, energies, tip coupling, clamp reaction.

The generalized coordinates are the curvatures ``q = kappa`` of the N elements
(solver notes section 4). The clamp moves: its position ``r0``, angle
``theta0`` and their first and second time derivatives are inputs
(:class:`Clamp`). Virtual work gives ``M(q) q'' = f`` with

- ``M = rhoS int J^T J ds`` (:mod:`game.solver.dynamics.geometry`),
- ``f = rhoS int J^T (g - b) ds - EI l (q - kappa0) - gamma EI l q'
  - nu int J^T r' ds + J(L)^T F``,
- ``b = r0'' + theta0'' i (r - r0) - sigma``, ``sigma(s) = int_0^s theta'^2 t du``,
- ``r' = r0' + theta0' i (r - r0) + J q'``.

Positions are complex numbers. The shape alone (``q``, ``theta0``) gives the
mass matrix and every per-element integral (:func:`~game.solver.dynamics.geometry.geometry`,
built once per evaluation); this module adds what depends on the
rates, the clamp's motion and the loads. The centripetal field ``sigma`` is,
inside element e, ``sigma_e + eps_e S(x)`` with ``S = k0 I0 + k1 I1 + k2 I2``
linear in three coefficients per element: its generalized force is a linear
map of them (:func:`_swept_field`), and that force's derivative in the rates
(the gyroscopic matrix) is in closed form through prefix and suffix sums
(:func:`_centripetal`).
Everything is batched over B ropes of the same N.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import small_linalg
from .geometry import Geometry, geometry
from ..statics.rod import load_hessian
from .model import Clamp, ClampPath, ModelConstants, RopeModel, RopeState, clamp_at

__all__ = [
    "Assembly",
    "Clamp",
    "ClampPath",
    "ModelConstants",
    "RopeModel",
    "RopeState",
    "TipCoupling",
    "TipMotion",
    "accelerations",
    "apply_tip_impulse",
    "assemble",
    "clamp_at",
    "clamp_reaction",
    "energy",
    "energy_parts",
    "kinetic_energy",
    "potential_energy",
    "tip_coupling",
    "tip_motion",
]


def _pairs(values: np.ndarray) -> np.ndarray:
    """(...) complex as (..., 2) float (x, y), a view when contiguous."""
    values = np.ascontiguousarray(values)
    return values.view(float).reshape(*values.shape, 2)


def _as_complex(pairs: np.ndarray) -> np.ndarray:
    """(..., 2) float as (...) complex, a view when contiguous."""
    return np.ascontiguousarray(pairs).view(complex)[..., 0]


# --------------------------------------------------------------- assembly
@dataclass(frozen=True, eq=False)
class Assembly:
    """Everything one step needs at one configuration of B ropes.

    Built by :func:`assemble` from the closed forms, for every rope the
    engine steps (loops, moving clamps, drag, any N, batches).

    Attributes
    ----------
    model : RopeModel
    curvatures : (B, N) q of the configuration
    angle : (B,) theta0 of the clamp
    force : (B, N) f, all generalized forces at this state
    damping : (B, N, N) ``-df/dq'`` of the friction and drag (``gamma K + nu / rhoS M``)
    gyroscopic : (B, N, N) or None, ``df/dq'`` of the centripetal force
        (quadratic in the rates; not symmetric), for implicit steps; None
        when not asked for or at rest (where it is zero)
    stiffness : (B, N, N) or None, ``H``: ``EI diag(l)`` plus the Hessian of the
        gravity (effective: ``g - r0''``) and tip-load potential; the velocity
        and clamp-rotation terms are left out (explicit)
    mass : (B, N, N) M, symmetric positive definite, read-only
    rates : (B, N) q' of the state
    clamp_spin : (B,) theta0' of the clamp
    geometry : Geometry of the shape (chain, mass matrix, per-element integrals)
    """

    model: RopeModel
    curvatures: np.ndarray
    angle: np.ndarray
    force: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray | None
    stiffness: np.ndarray | None
    mass: np.ndarray
    rates: np.ndarray
    clamp_spin: np.ndarray
    geometry: Geometry

    @cached_property
    def swept_sums(self) -> tuple[np.ndarray, np.ndarray]:
        """``int sigma ds`` (B,) complex and ``int rho x sigma ds`` (B,) of the centripetal field ``sigma``."""
        if not (self.rates.any() or self.clamp_spin.any()):
            n_ropes = self.rates.shape[0]
            return np.zeros(n_ropes, dtype=complex), np.zeros(n_ropes)
        _, sigma_e, rho_x_sigma_e = _swept_field(self.geometry, self.model.constants, self.rates, self.clamp_spin)
        return sigma_e.sum(axis=1), rho_x_sigma_e.sum(axis=1)

    @property
    def tip_jacobian(self) -> np.ndarray:
        """(B, 2, N) ``dr(L)/dq``, read-only."""
        return self.geometry.tip_jacobian_pairs

    @property
    def tip_offset(self) -> np.ndarray:
        """(B, 2) ``r(L) - r0``."""
        return self.geometry.tip_pairs


def _start_rates(const: ModelConstants, v: np.ndarray, w0: np.ndarray) -> np.ndarray:
    """``theta'`` at the start of each element (B, N): ``theta0' + sum_{j<e} l_j v_j``."""
    c0 = (const.lengths * v) @ const.before
    c0 += w0[:, None]
    return c0


def _centripetal(geo: Geometry, const: ModelConstants, v: np.ndarray, w0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Generalized force (per unit rhoS) of the centripetal field and its derivative in the rates.

    ``theta' = c0 + v u`` inside element e (``c0 = theta0' + sum_{j<e} l_j v_j``),
    so ``sigma = sigma_e + eps S(x)``, ``S = k0 I0 + k1 I1 + k2 I2`` with
    ``(k0, k1, k2) = (c0^2 l, 2 c0 v l^2, v^2 l^3)``. The force
    ``int J^T sigma ds`` is a linear map of k (evaluated directly by
    :func:`_swept_field` when the derivative is not wanted), and k is
    homogeneous quadratic in ``(v, theta0')``: so the force is half the
    derivative applied to the rates, ``(G v + g theta0') / 2`` (Euler's theorem).

    The derivative ``G_ij = d f_i / d v_j`` is the map applied to
    ``dk/dv_j``: ``l_j (a0, a1, 0)`` with ``a = (2 c0 l, 2 v l^2)`` on the
    elements beyond j, and ``(0, l a0, l a1)`` on element j. Through the
    prefix sums of the map this is, with per-element moments ``A = T a``
    (beyond) and ``Bm = l T' a`` (own), ``alpha = eps A0`` and its exclusive
    and inclusive prefix sums ``P``, ``Q``, ``gamma_j = eps_j Bm0_j - l_j Q_j``:

    - ``i > j``: ``Re((h_i + o_i) gamma_j) + (z_i + w_i) l_j``,
    - ``i = j``: ``Re(h_j gamma_j) + l_j z_j + l_j^3 Im(Bm3_j)``,
    - ``i < j``: ``l_i u_j - Re(conj(d_i) V_j)``,

    where ``h = -i l S_rho - S_l conj(d)`` and ``o = own`` (shape only),
    ``z = l S_x - Re(conj(d) S_y)``, ``w = Re(own P) + l^3 Im(A3)``,
    ``u = l S_x + Im(gamma S_rho) + l Im(g_eps Bm1 + l Bm2)``,
    ``V = l S_y + S_l gamma + l eps Bm1``, with ``x = l Im(rho_mean_conj P +
    g_eps A1 + l A2)``, ``y = l (P + eps A1)`` and ``S_`` their sums over the
    elements beyond. ``g = z + w`` is the derivative in ``theta0'``.

    Returns
    -------
    force : (B, N)
    derivative : (B, N, N), ``d force_i / d v_j``
    """
    swept = geo.swept
    table, eps, g_eps, own, d_conj = swept.table, swept.eps, swept.g_eps, swept.own, swept.d_conj
    s_rho, h, h_o = geo.rate_derivative_terms
    lengths, lengths_c = const.lengths, const.complex_lengths
    c0 = _start_rates(const, v, w0)
    a0 = 2.0 * c0 * lengths
    a1 = 2.0 * v * const.l2
    beyond = table[0] * a0 + table[1] * a1
    own_k = (table[1] * a0 + table[2] * a1) * lengths_c
    alpha = eps * beyond[0]
    inclusive = alpha.cumsum(axis=1)
    prefix = inclusive - alpha
    gamma = eps * own_k[0] - lengths_c * inclusive
    x = lengths * (swept.rho_mean_conj * prefix + g_eps * beyond[1] + lengths_c * beyond[2]).imag
    y = lengths_c * (prefix + eps * beyond[1])
    w = (own * prefix).real + const.l3 * beyond[3].imag
    s_x = x @ const.beyond_real
    s_y = y @ const.beyond_complex
    z = lengths * s_x - (d_conj * s_y).real
    spin = z + w
    u = lengths * (s_x + (g_eps * own_k[1] + lengths_c * own_k[2]).imag) + (gamma * s_rho).imag
    big_v = lengths_c * (s_y + eps * own_k[1]) + const.complex_beyond_lengths * gamma

    n_ropes, n = v.shape
    left = np.empty((n_ropes, n, 2), dtype=complex)
    right = np.empty((n_ropes, 2, n), dtype=complex)
    left[:, :, 0] = h_o
    left[:, :, 1] = spin
    right[:, 0] = gamma
    right[:, 1] = lengths
    below = (left @ right).real
    left[:, :, 0] = lengths
    left[:, :, 1] = -d_conj
    right[:, 0] = u
    right[:, 1] = big_v
    above = (left @ right).real
    derivative = np.where(const.upper, above, below)
    derivative.reshape(n_ropes, n * n)[:, :: n + 1] = (
        (h * gamma).real + lengths * z + const.l3 * own_k[3].imag
    )
    force = 0.5 * ((derivative @ v[:, :, None])[:, :, 0] + spin * w0[:, None])
    return force, derivative


def _swept_field(geo: Geometry, const: ModelConstants, v: np.ndarray, w0: np.ndarray):
    """The centripetal field evaluated directly: its generalized force (per unit rhoS) and per-element integrals.

    ``S = k0 I0 + k1 I1 + k2 I2`` on each element (see :func:`_centripetal`);
    ``sigma_e = sum_{e' < e} eps S(1)`` at the element's start. The table
    (:attr:`~game.solver.dynamics.geometry.Geometry.field_table`) carries the
    coefficients' length factors and the outputs' factors, so the rates
    enter as the three products ``c0^2, c0 v, v^2``.

    Returns
    -------
    force : (B, N) ``int J^T sigma ds``
    sigma_e : (B, N) complex ``int_e sigma du``
    rho_x_sigma_e : (B, N) ``int_e rho x sigma du``
    """
    swept = geo.swept
    lengths = const.lengths
    c0 = _start_rates(const, v, w0)
    products = np.array((c0 * c0, c0 * v, v * v))
    # eps S(1), eps int S, l int conj(I0) S, -i l^3 int conj(I1) S
    increment, mean, with_0, with_1 = (geo.field_table * products[:, None]).sum(axis=0)
    sigma_start = increment @ const.before_complex
    sigma_e = const.complex_lengths * (sigma_start + mean)
    rho_x_sigma_e = lengths * (swept.rho_mean_conj * sigma_start + geo.inertia.gate_conj * mean + with_0).imag
    force = (
        lengths * (rho_x_sigma_e @ const.beyond_real)
        - (swept.d_conj * (sigma_e @ const.beyond_complex)).real
        + (swept.own * sigma_start + with_1).real
    )
    return force, sigma_e, rho_x_sigma_e


def assemble(
    model: RopeModel,
    state: RopeState,
    clamp: Clamp,
    tip_force: np.ndarray | None = None,
    *,
    stiffness: bool = True,
    gyroscopic: bool = True,
) -> Assembly:
    """Forces and (optionally) the stiffness of B ropes at one state; the mass matrix is the geometry's.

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
        Also build ``df/dq'`` of the centripetal force (None when False, or at rest).
    """
    q, v = state.curvatures, state.rates
    const = model.constants
    geo = geometry(model, q, clamp.angle)
    if tip_force is None:
        loads_conj = const.tip_load_column
    else:
        loads_conj = np.conj(_as_complex(model.tip_load + tip_force))[:, None]
    still = clamp.all_still
    w0 = clamp.angular_velocity
    if still:
        weight = const.weight_column
    else:
        # rhoS conj(g - r0'')
        weight = (model.rho_s * np.conj(const.gravity - _as_complex(clamp.acceleration)))[:, None]

    force = (geo.tip_jacobian * loads_conj - geo.mean_jacobian * weight).real
    if not still and clamp.angular_acceleration.any():
        force -= (model.rho_s * clamp.angular_acceleration)[:, None] * geo.swing
    bend = q - model.natural_curvatures
    if const.damped:
        bend += const.damping_column * v
    force -= const.ei_l * bend

    matrix_g = None
    if v.any() or (not still and w0.any()):
        if gyroscopic:
            centripetal, derivative = _centripetal(geo, const, v, w0)
            matrix_g = const.rho_s_matrix * derivative
        else:
            centripetal = _swept_field(geo, const, v, w0)[0]
        force += const.rho_s_column * centripetal

    damping = const.friction
    if const.drag:
        nu = model.drag
        drag_matrix = const.drag_ratio * geo.mass
        damping = damping + drag_matrix
        r0_vel = _as_complex(clamp.velocity)
        clamp_drag = w0[:, None] * geo.swing - (geo.mean_jacobian * np.conj(r0_vel)[:, None]).real
        force -= nu[:, None] * clamp_drag + (drag_matrix @ v[:, :, None])[:, :, 0]

    hessian = None
    if stiffness:
        hessian = _stiffness(geo, const, weight, loads_conj)
    return Assembly(
        model=model,
        curvatures=q,
        angle=clamp.angle,
        force=force,
        damping=damping,
        gyroscopic=matrix_g,
        stiffness=hessian,
        mass=geo.mass,
        rates=v,
        clamp_spin=w0,
        geometry=geo,
    )


def _stiffness(geo: Geometry, const: ModelConstants, weight: np.ndarray, loads_conj: np.ndarray) -> np.ndarray:
    """``EI diag(l)`` plus the Hessian of the load potential (B, N, N) (:func:`game.solver.statics.rod.load_hessian`).

    With the tangent moments ``tau_k`` and the load per unit length
    ``weight = rhoS conj(g - r0'')`` (B, 1) plus the tip load (B, 1), the load
    moments are ``m_k = (weight reach + conj(F)) tau_k - weight tau_{k+1}``.
    """
    tau = geo.tau
    moments = (weight * const.reach + loads_conj) * tau[:3] - weight * tau[1:]
    return load_hessian(moments, const.lengths, const.ei_l)


def accelerations(
    model: RopeModel, state: RopeState, clamp: Clamp, tip_force: np.ndarray | None = None
) -> np.ndarray:
    """``q'' = M^-1 f`` (B, N): the right-hand side of the equations of motion."""
    parts = assemble(model, state, clamp, tip_force, stiffness=False, gyroscopic=False)
    return np.linalg.solve(parts.mass, parts.force[..., None])[..., 0]


# --------------------------------------------------------------- energies
def energy(model: RopeModel, state: RopeState, clamp: Clamp) -> np.ndarray:
    """Total mechanical energy (B,): kinetic plus elastic, gravity and tip-load potential.

    The kinetic part includes the clamp's motion; the potential uses the
    constant ``model.tip_load`` (an external tip force is not part of it).
    """
    geo = geometry(model, state.curvatures, clamp.angle)
    return _kinetic(model, state, clamp, geo) + _potential(model, state, clamp, geo)


def energy_parts(model: RopeModel, state: RopeState, clamp: Clamp) -> tuple[np.ndarray, np.ndarray]:
    """Potential and kinetic energy (B,) each, as :func:`potential_energy` and :func:`kinetic_energy`."""
    geo = geometry(model, state.curvatures, clamp.angle)
    return _potential(model, state, clamp, geo), _kinetic(model, state, clamp, geo)


def potential_energy(model: RopeModel, state: RopeState, clamp: Clamp) -> np.ndarray:
    """Elastic, gravity and tip-load potential energy (B,) (force x unit)."""
    return _potential(model, state, clamp, geometry(model, state.curvatures, clamp.angle))


def kinetic_energy(model: RopeModel, state: RopeState, clamp: Clamp) -> np.ndarray:
    """``rhoS / 2 int |r'|^2 ds`` (B,), the clamp's motion included."""
    return _kinetic(model, state, clamp, geometry(model, state.curvatures, clamp.angle))


def _potential(model: RopeModel, state: RopeState, clamp: Clamp, geo: Geometry) -> np.ndarray:
    const = model.constants
    r0 = clamp.complex_position
    bend = state.curvatures - model.natural_curvatures
    bend *= bend
    elastic = 0.5 * (const.ei_l * bend).sum(axis=1)
    gravity = (const.weight_column[:, 0] * (const.total_length * r0 + geo.sum_rho)).real
    if not const.loaded:
        return elastic - gravity
    return elastic - gravity - (const.tip_load_conj * (r0 + geo.tip)).real


def _kinetic(model: RopeModel, state: RopeState, clamp: Clamp, geo: Geometry, momentum: np.ndarray | None = None) -> np.ndarray:
    """``rhoS / 2 int |r'|^2 ds`` (B,); ``momentum`` (B, N) is ``M q'`` where the caller has it."""
    v = state.rates
    if momentum is None:
        momentum = (geo.mass @ v[:, :, None])[:, :, 0]
    relative = 0.5 * (momentum * v).sum(axis=1)
    if clamp.all_still:
        # the clamp's terms are products with its zero velocities
        return relative
    r0_vel = _as_complex(clamp.velocity)
    w0 = clamp.angular_velocity
    z = geo.mean_jacobian
    cross = np.sum((-(z.real * r0_vel.real[:, None] + z.imag * r0_vel.imag[:, None]) + w0[:, None] * geo.swing) * v, axis=1)
    frame = 0.5 * (
        model.lengths.sum(axis=1) * np.abs(r0_vel) ** 2
        + w0 * w0 * geo.sum_rho2
        + 2.0 * w0 * np.real(np.conj(r0_vel) * 1j * geo.sum_rho)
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


def _tip_motion(state: RopeState, clamp: Clamp, geo: Geometry) -> TipMotion:
    velocity = (geo.tip_jacobian * state.rates).sum(axis=1)
    if not clamp.all_still:
        velocity += _as_complex(clamp.velocity) + (clamp.angular_velocity * 1j) * geo.tip
    return TipMotion(clamp.position + geo.tip_pairs, _pairs(velocity), geo.tip_jacobian_pairs)


def tip_motion(model: RopeModel, state: RopeState, clamp: Clamp) -> TipMotion:
    """Tip position, velocity and Jacobian of B ropes: kinematics, no solve.

    The same fields as :func:`tip_coupling`, bit for bit, from the shape's
    :func:`~game.solver.dynamics.geometry.geometry` (the chain alone: no mass matrix).
    """
    return _tip_motion(state, clamp, geometry(model, state.curvatures, clamp.angle))


def tip_coupling(model: RopeModel, state: RopeState, clamp: Clamp) -> TipCoupling:
    """Tip position, velocity, inverse effective mass and mobility of B ropes."""
    geo = geometry(model, state.curvatures, clamp.angle)
    jac = geo.tip_jacobian_pairs
    with np.errstate(invalid="ignore"):
        mobility = small_linalg.solve_columns(geo.mass, np.swapaxes(jac, 1, 2))
    motion = _tip_motion(state, clamp, geo)
    return TipCoupling(
        position=motion.position,
        velocity=motion.velocity,
        inverse_mass=jac @ mobility,
        mobility=mobility,
    )


def apply_tip_impulse(state: RopeState, coupling: TipCoupling, impulse: np.ndarray) -> RopeState:
    """The state after an impulse (B, 2) (force x s) at the tips: ``q' += M^-1 J(L)^T P``."""
    impulse = np.asarray(impulse, dtype=float).reshape(-1, 2)
    return RopeState(state.curvatures, state.rates + (coupling.mobility @ impulse[:, :, None])[:, :, 0])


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
    r0_vel, r0_acc = _as_complex(clamp.velocity), _as_complex(clamp.acceleration)
    w0, a0 = clamp.angular_velocity, clamp.angular_acceleration
    g = _as_complex(model.gravity)
    load = _as_complex(model.tip_load) if tip_force is None else _as_complex(model.tip_load + tip_force)
    geo = parts.geometry
    z, p = geo.mean_jacobian, geo.swing
    sum_sigma, moment_sigma = parts.swept_sums
    v = state.rates
    accel_integral = (
        total_length * r0_acc + a0 * 1j * geo.sum_rho - np.sum(z * accelerations, axis=1) - sum_sigma
    )
    velocity_integral = total_length * r0_vel + w0 * 1j * geo.sum_rho - np.sum(z * v, axis=1)
    force = rho_s * (accel_integral - total_length * g) - load + nu * velocity_integral
    tip = geo.tip
    torque = (
        rho_s
        * (
            np.imag(np.conj(geo.sum_rho) * (r0_acc - g))
            + a0 * geo.sum_rho2
            + np.sum(p * accelerations, axis=1)
            - moment_sigma
        )
        - np.imag(np.conj(tip) * load)
        + nu * (np.imag(np.conj(geo.sum_rho) * r0_vel) + w0 * geo.sum_rho2 + np.sum(p * v, axis=1))
    )
    return _pairs(force), torque
