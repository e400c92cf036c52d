"""An independent assembly of the equations of motion, for the tests only.

Built from the lead's kinematics (:func:`node_frame`, full (N Q, N) Jacobian
from its own closed forms, and :func:`swept_centripetal`) with a generous fixed
node count, straight from the virtual-work formulas of solver notes section 4:
nothing is shared with :mod:`game.solver.dynamics` but the formulas. The
tests here check the reference itself against first principles.
"""

from __future__ import annotations

import numpy as np

from game.solver.dynamics import Clamp
from .node_kinematics import node_frame, swept_centripetal

REFERENCE_NODES = 16


class Reference:
    """One rope: M, f, energy and reaction by brute-force quadrature.

    ``params``: dict with lengths (N,), ei, rho_s, gravity (2,), kappa0 (N,),
    tip_load (2,), damping, drag. ``clamp``: dict with r0, theta0, v0, w0, a0,
    alpha0 (complex positions and velocities, floats for angles).
    """

    def __init__(self, params: dict):
        self.p = params

    def _frame(self, q, clamp):
        frame = node_frame(np.array([clamp["r0"]]), [clamp["theta0"]], q[None], self.p["lengths"][None], nodes=REFERENCE_NODES)
        n = q.size
        return frame, frame.jacobian[0].reshape(-1, n), frame.weight[0].ravel(), frame.position[0].ravel()

    def mass(self, q, clamp):
        _, jac, w, _ = self._frame(q, clamp)
        return self.p["rho_s"] * np.real(jac.conj().T @ (w[:, None] * jac))

    def force(self, q, v, clamp, tip_force=0j):
        p = self.p
        frame, jac, w, pos = self._frame(q, clamp)
        rho = pos - clamp["r0"]
        swept = swept_centripetal(frame, [clamp["w0"]], v[None])[0].ravel()
        b = clamp["a0"] + clamp["alpha0"] * 1j * rho - swept
        g = complex(*p["gravity"])
        frame_velocity = clamp["v0"] + clamp["w0"] * 1j * rho
        velocity = frame_velocity + jac @ v
        ei_l = p["ei"] * p["lengths"]
        load = complex(*p["tip_load"]) + tip_force
        tip_jac = frame.tip_jacobian[0]
        return (
            p["rho_s"] * np.real(jac.conj().T @ (w * (g - b)))
            - ei_l * (q - p["kappa0"])
            - p["damping"] * ei_l * v
            - p["drag"] * np.real(jac.conj().T @ (w * velocity))
            + np.real(np.conj(tip_jac) * load)
        )

    def acceleration(self, q, v, clamp, tip_force=0j):
        return np.linalg.solve(self.mass(q, clamp), self.force(q, v, clamp, tip_force))

    def energy(self, q, v, clamp):
        p = self.p
        frame, jac, w, pos = self._frame(q, clamp)
        rho = pos - clamp["r0"]
        velocity = clamp["v0"] + clamp["w0"] * 1j * rho + jac @ v
        kinetic = 0.5 * p["rho_s"] * np.sum(w * np.abs(velocity) ** 2)
        elastic = 0.5 * p["ei"] * np.sum(p["lengths"] * (q - p["kappa0"]) ** 2)
        gravity = -p["rho_s"] * np.real(np.conj(complex(*p["gravity"])) * np.sum(w * pos))
        tip = -np.real(np.conj(complex(*p["tip_load"])) * frame.tip[0])
        return kinetic + elastic + gravity + tip

    def momenta(self, q, v, clamp):
        """Linear momentum (complex) and angular momentum about the world origin."""
        _, jac, w, pos = self._frame(q, clamp)
        velocity = clamp["v0"] + clamp["w0"] * 1j * (pos - clamp["r0"]) + jac @ v
        linear = self.p["rho_s"] * np.sum(w * velocity)
        angular = self.p["rho_s"] * np.sum(w * np.imag(np.conj(pos) * velocity))
        return linear, angular


def random_params(rng, n, *, damping=0.0, drag=0.0, tip_load=(0.0, 0.0)):
    return {
        "lengths": rng.uniform(0.3, 1.2, n),
        "ei": rng.uniform(5.0, 20.0),
        "rho_s": rng.uniform(0.5, 2.0),
        "gravity": np.array([rng.normal(), -9.81]),
        "kappa0": rng.normal(0.0, 0.5, n),
        "tip_load": np.array(tip_load, dtype=float),
        "damping": damping,
        "drag": drag,
    }


def random_clamp(rng, moving=True):
    scale = 1.0 if moving else 0.0
    return {
        "r0": complex(*rng.normal(size=2)),
        "theta0": float(rng.uniform(-3, 3)),
        "v0": scale * complex(*rng.normal(size=2)),
        "w0": scale * float(rng.normal()),
        "a0": scale * complex(*rng.normal(size=2)),
        "alpha0": scale * float(rng.normal()),
    }


def as_clamp(c) -> Clamp:
    """The solver's Clamp (one rope) of a clamp dict as :func:`random_clamp` makes them."""
    return Clamp(
        [[c["r0"].real, c["r0"].imag]],
        [c["theta0"]],
        [[c["v0"].real, c["v0"].imag]],
        [c["w0"]],
        [[c["a0"].real, c["a0"].imag]],
        [c["alpha0"]],
    )


def test_reference_force_is_minus_the_potential_gradient_at_rest():
    rng = np.random.default_rng(1)
    ref = Reference(random_params(rng, 4, tip_load=(0.4, -0.2)))
    clamp = random_clamp(rng, moving=False)
    q = rng.normal(0.0, 0.8, 4)
    zero = np.zeros(4)
    step = 1e-6
    grad = np.array(
        [(ref.energy(q + step * e, zero, clamp) - ref.energy(q - step * e, zero, clamp)) / (2 * step) for e in np.eye(4)]
    )
    assert np.allclose(ref.force(q, zero, clamp), -grad, rtol=1e-7, atol=1e-7)


def test_reference_conserves_energy_along_its_own_flow():
    """dE/dt = 0 without damping, clamp fixed: dE/dq v + dE/dv a = 0."""
    rng = np.random.default_rng(2)
    ref = Reference(random_params(rng, 3))
    clamp = random_clamp(rng, moving=False)
    q, v = rng.normal(0.0, 0.8, 3), rng.normal(0.0, 2.0, 3)
    a = ref.acceleration(q, v, clamp)
    step = 1e-6
    rate = (ref.energy(q + step * v, v + step * a, clamp) - ref.energy(q - step * v, v - step * a, clamp)) / (2 * step)
    assert abs(rate) < 1e-6 * (1.0 + abs(ref.energy(q, v, clamp)))
