"""Kinematics of super-circles at quadrature nodes, batched over ropes: the tests' reference.

Everything the statics and the dynamics integrate is evaluated here, in closed
form, at Gauss-Legendre nodes placed on every element: arclength, tangent
angle, position, the levers ``a_i(s) = d theta(s) / d kappa_i`` and the
Jacobian ``J(s) = d r(s) / d kappa``. An integral over the rod is then a
weighted sum over the nodes, exact to round-off once the node count suits the
curvatures (see :func:`nodes_needed`).

Positions and 2-vectors are complex numbers ``x + i y``. With ``r_i``,
``theta_i`` the point and angle at the start of element ``i``, a node at local
arclength ``u`` in element ``e`` has

- ``r = r_e + u psi0(i kappa_e u) exp(i theta_e)``,
- ``J_i = i [a_i (r - r_i) - int_{s_i}^{s_i + a_i} (r(v) - r_i) dv]``, that is
  ``J_i = i [a_i (r - r_i) - E_i]`` for ``i < e`` with the whole-element moment
  ``E_i = l_i^2 phi2(i kappa_i l_i) exp(i theta_i)``,
  ``J_e = i [u (r - r_e) - u^2 phi2(i kappa_e u) exp(i theta_e)]``, and
  ``J_i = 0`` for ``i > e``.

This is ``J_i(s) = int_0^s a_i(u) n(u) du`` integrated by parts
(``n = i t = i dr/du``), so no quadrature enters ``J``.

Shapes: ``B`` ropes, ``N`` elements each, ``Q`` nodes per element; node
arrays are ``(B, N, Q)``, lever and Jacobian arrays ``(B, N, Q, N)`` with the
derivative index last.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from game.solver.special import phi2, psi
from game.solver.statics.gauss import gauss_unit, nodes_needed


@dataclass(frozen=True, eq=False)
class NodeFrame:
    """Kinematics of ``B`` ropes at their quadrature nodes (see module docstring).

    Attributes
    ----------
    lengths : (B, N) element lengths
    curvatures : (B, N)
    gate_angle : (B, N+1) tangent angle at the start of each element, then the tip
    gate_point : (B, N+1) complex, start point of each element, then the tip
    moment : (B, N) complex, ``E_i`` of the module docstring
    u : (B, N, Q) local arclength of each node in its element
    s : (B, N, Q) arclength of each node from the clamp
    weight : (B, N, Q) quadrature weight (sums to L on each rope)
    theta : (B, N, Q) tangent angle
    tangent : (B, N, Q) complex unit tangent ``exp(i theta)``
    position : (B, N, Q) complex
    lever : (B, N, Q, N) ``a_j(s)``
    jacobian : (B, N, Q, N) complex ``J_j(s) = d r(s) / d kappa_j``
    tip_jacobian : (B, N) complex ``J_j(L)``
    """

    lengths: np.ndarray
    curvatures: np.ndarray
    gate_angle: np.ndarray
    gate_point: np.ndarray
    moment: np.ndarray
    u: np.ndarray
    s: np.ndarray
    weight: np.ndarray
    theta: np.ndarray
    tangent: np.ndarray
    position: np.ndarray
    lever: np.ndarray
    jacobian: np.ndarray
    tip_jacobian: np.ndarray

    @property
    def total_length(self) -> np.ndarray:
        """(B,) total length of each rope."""
        return self.lengths.sum(axis=-1)

    @property
    def tip(self) -> np.ndarray:
        """(B,) complex tip position."""
        return self.gate_point[:, -1]


def node_frame(
    origin: np.ndarray,
    theta0: np.ndarray,
    curvatures: np.ndarray,
    lengths: np.ndarray,
    nodes: int | None = None,
) -> NodeFrame:
    """Evaluate the kinematics of ``B`` ropes of ``N`` elements at Gauss nodes.

    Parameters
    ----------
    origin : (B,) complex or (B, 2) float, clamp positions
    theta0 : (B,) clamp angles (rad)
    curvatures, lengths : (B, N)
    nodes : int, optional
        Nodes per element; default :func:`nodes_needed` of the curvatures.

    Returns
    -------
    NodeFrame
    """
    curvatures = np.atleast_2d(np.asarray(curvatures, dtype=float))
    lengths = np.atleast_2d(np.asarray(lengths, dtype=float))
    theta0 = np.asarray(theta0, dtype=float).reshape(-1)
    origin = np.asarray(origin)
    if origin.dtype.kind != "c":
        origin = origin.reshape(-1, 2)
        origin = origin[:, 0] + 1j * origin[:, 1]
    origin = origin.reshape(-1)
    n_rods, n_elem = curvatures.shape
    q = nodes_needed(curvatures, lengths) if nodes is None else int(nodes)

    turn = curvatures * lengths
    gate_angle = theta0[:, None] + np.concatenate((np.zeros((n_rods, 1)), np.cumsum(turn, axis=1)), axis=1)
    start_dir = np.exp(1j * gate_angle[:, :-1])
    chords = lengths * psi(1j * turn, 0) * start_dir
    gate_point = origin[:, None] + np.concatenate(
        (np.zeros((n_rods, 1), dtype=complex), np.cumsum(chords, axis=1)), axis=1
    )
    moment = lengths**2 * phi2(1j * turn) * start_dir

    x, w = gauss_unit(q)
    u = lengths[:, :, None] * x  # (B, N, Q)
    weight = lengths[:, :, None] * w
    s = (np.cumsum(lengths, axis=1) - lengths)[:, :, None] + u
    kappa_u = curvatures[:, :, None] * u
    theta = gate_angle[:, :-1, None] + kappa_u
    tangent = np.exp(1j * theta)
    local = u * psi(1j * kappa_u, 0) * start_dir[:, :, None]  # r - r_e
    position = gate_point[:, :-1, None] + local

    eye = np.eye(n_elem, dtype=bool)
    before = np.tril(np.ones((n_elem, n_elem), dtype=bool), k=-1)  # [e, j]: j < e
    lever = np.where(before[None, :, None, :], lengths[:, None, None, :], 0.0) + np.where(
        eye[None, :, None, :], u[..., None], 0.0
    )
    # r(s) - r_j for every earlier element j, and the own element's moment
    rel = position[..., None] - gate_point[:, None, None, :-1]
    own_moment = u**2 * phi2(1j * kappa_u) * start_dir[:, :, None]
    jac = lever * rel
    jac = jac - np.where(before[None, :, None, :], moment[:, None, None, :], 0.0)
    jac = jac - np.where(eye[None, :, None, :], own_moment[..., None], 0.0)
    jacobian = 1j * jac
    tip_jacobian = 1j * (lengths * (gate_point[:, -1:] - gate_point[:, :-1]) - moment)

    return NodeFrame(
        lengths=lengths,
        curvatures=curvatures,
        gate_angle=gate_angle,
        gate_point=gate_point,
        moment=moment,
        u=u,
        s=s,
        weight=weight,
        theta=theta,
        tangent=tangent,
        position=position,
        lever=lever,
        jacobian=jacobian,
        tip_jacobian=tip_jacobian,
    )


def swept_centripetal(frame: NodeFrame, theta0_rate: np.ndarray, rates: np.ndarray) -> np.ndarray:
    """``int_0^s theta'(u)^2 t(u) du`` at every node, in closed form.

    This is the velocity-dependent part of the acceleration,
    ``r''(s) = J q'' + r0'' + theta0'' i (r - r0) - swept_centripetal``.
    Inside element ``j`` the angular rate is linear, ``theta' = c0 + c1 v`` with
    ``c0 = theta0' + sum_{k<j} l_k q'_k`` and ``c1 = q'_j``, so the integral is
    ``exp(i theta_j) (c0^2 u psi0 + 2 c0 c1 u^2 psi1 + c1^2 u^3 psi2)`` at
    ``z = i kappa_j u``.

    Parameters
    ----------
    frame : NodeFrame of B ropes
    theta0_rate : (B,) clamp angular velocity (rad/s)
    rates : (B, N) curvature rates (1/(unit s))

    Returns
    -------
    (B, N, Q) complex
    """
    theta0_rate = np.asarray(theta0_rate, dtype=float).reshape(-1)
    rates = np.atleast_2d(np.asarray(rates, dtype=float))
    lengths, kappa = frame.lengths, frame.curvatures
    start_dir = np.exp(1j * frame.gate_angle[:, :-1])
    c0 = theta0_rate[:, None] + np.cumsum(lengths * rates, axis=1) - lengths * rates
    c1 = rates

    def partial(u: np.ndarray, c0: np.ndarray, c1: np.ndarray, z: np.ndarray) -> np.ndarray:
        return c0**2 * u * psi(z, 0) + 2.0 * c0 * c1 * u**2 * psi(z, 1) + c1**2 * u**3 * psi(z, 2)

    whole = partial(lengths, c0, c1, 1j * kappa * lengths) * start_dir
    before = np.cumsum(whole, axis=1) - whole  # (B, N)
    u = frame.u
    inside = partial(u, c0[..., None], c1[..., None], 1j * kappa[..., None] * u) * start_dir[..., None]
    return before[..., None] + inside
