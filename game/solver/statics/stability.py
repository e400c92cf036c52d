"""Stability thresholds of a rest shape: how stiff, or how light, a rod must be.

At the rest curvatures the Hessian is ``H = EI D + W`` with ``D = diag(l)`` and
``W = rhoS S + T`` the load part (gravity per unit rhoS ``S``, tip load ``T``),
independent of ``EI`` and of the natural curvatures. The rest is stable iff H is
positive definite.

- Exact threshold: ``D^-1/2 H D^-1/2 = EI I + D^-1/2 W D^-1/2``, so H is positive
  definite iff ``EI > -lambda_min(D^-1/2 W D^-1/2)``.
- The paper's sufficient bound (its eq. 12, Weyl's inequality):
  ``lambda_min(H) >= EI min(l) + lambda_min(W)``, so ``EI > -lambda_min(W) / min(l)``
  suffices. It is never below the exact threshold: for any x with
  ``x.W x < 0``, ``x.W x / x.D x >= x.W x / (min(l) |x|^2) >= lambda_min(W) / min(l)``.
- The dual form: EI fixed, ``H(rhoS) = A + rhoS S`` with ``A = EI D + T``; without
  a tip load (``A = EI D``) H is positive definite iff
  ``rhoS < 1 / lambda_max(-C^-1 S C^-T)`` (``A = C C^T``); the paper's counterpart
  is ``rhoS < (EI min(l) + lambda_min(T)) / -lambda_min(S)``. A tip load can make
  the stable masses an interval away from 0 (see :func:`mass_limits`).

Thresholds are clipped at 0: a rest whose load part is positive semidefinite is
stable for every ``EI > 0`` (a negative eigenvalue within round-off of the
spectrum's norm counts as zero).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# (q L^3 / EI) at which a straight column standing against gravity buckles under
# its own weight q per length: (3/2 j)^2, j the first zero of J_{-1/3}
# (Greenhill 1881). tests/solver/test_statics.py checks it against the rod.
SELF_WEIGHT_BUCKLING = 7.83734743894348
# (P L^2 / EI) at which a clamped-free column buckles under a tip load P (Euler).
TIP_LOAD_BUCKLING = math.pi**2 / 4.0
# eigenvalues of a symmetric matrix are exact to a few N eps times its norm
_ROUND_OFF = 16.0 * np.finfo(float).eps


def stiffness_thresholds(load_hessian: np.ndarray, lengths: np.ndarray) -> tuple[float, float]:
    """Exact and sufficient (paper) lower bounds on EI for a stable rest.

    Parameters
    ----------
    load_hessian : (N, N) ``W = rhoS S + T`` at the rest curvatures
    lengths : (N,) element lengths

    Returns
    -------
    (exact, paper) : floats >= 0, force x unit^2; ``exact <= paper`` up to round-off.
    """
    lengths = np.asarray(lengths, dtype=float)
    n = lengths.size
    root = np.sqrt(lengths)
    # one eigvalsh call for both spectra: half the fixed cost at game sizes
    both = np.empty((2, n, n))
    np.divide(load_hessian, np.multiply.outer(root, root), out=both[0])
    both[1] = load_hessian
    spectra = np.linalg.eigvalsh(both)
    lowest, highest = spectra[:, 0], spectra[:, -1]
    # a negative eigenvalue at the round-off level of the spectrum is a zero one
    noise = _ROUND_OFF * n * np.maximum(-lowest, highest)
    exact = -lowest[0] if lowest[0] < -noise[0] else 0.0
    paper = -lowest[1] / lengths.min() if lowest[1] < -noise[1] else 0.0
    return float(exact), float(paper)


def batch_stiffness_thresholds(load_hessian: np.ndarray, lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`stiffness_thresholds` of B rests at once (one batched eigvalsh).

    Parameters
    ----------
    load_hessian : (B, N, N)
    lengths : (B, N)

    Returns
    -------
    (exact, paper) : arrays of shape (B,)
    """
    lengths = np.asarray(lengths, dtype=float)
    n = lengths.shape[-1]
    root = np.sqrt(lengths)
    both = np.concatenate((load_hessian / (root[:, :, None] * root[:, None, :]), load_hessian))
    spectra = np.linalg.eigvalsh(both).reshape(2, -1, n)
    lowest, highest = spectra[..., 0], spectra[..., -1]
    noise = _ROUND_OFF * n * np.maximum(-lowest, highest)
    softest = np.where(lowest < -noise, lowest, 0.0)
    return -softest[0] + 0.0, -softest[1] / lengths.min(axis=-1) + 0.0


@dataclass(frozen=True)
class MassLimits:
    """The stable lineic masses at a fixed stiffness (the paper's dual form).

    Attributes
    ----------
    low, high : float
        The rest is stable exactly for ``low < rhoS < high`` (mass / unit);
        ``high`` may be ``inf``. Without a tip load ``low = 0``; with one, a
        minimum weight may be needed to keep the load from buckling the rod.
        ``low = high = 0`` when no mass is stable.
    paper : float
        The paper's sufficient bound: every ``0 < rhoS < paper`` is stable
        (``<= high``; 0 when ``EI D + T`` itself is not safely positive).
    """

    low: float
    high: float
    paper: float


def mass_limits(
    ei: float, gravity_hessian: np.ndarray, tip_hessian: np.ndarray, lengths: np.ndarray
) -> MassLimits:
    """Exact and sufficient (paper) limits on rhoS for a stable rest at a given EI.

    ``H(rhoS) = A + rhoS S`` with ``A = EI D + T``. The set of rhoS where H is
    positive definite is an interval (H is linear in rhoS and the positive
    definite matrices are convex). If A is positive definite, ``A = C C^T`` and
    H is iff ``1 + rhoS mu > 0`` for every eigenvalue mu of ``C^-1 S C^-T``. If
    not, the interval's ends are among the real roots of ``det(A + rhoS S)``,
    ``rhoS = -1 / mu`` for the eigenvalues mu of ``A^-1 S``, and one Cholesky
    test inside each gap between roots finds it.

    Parameters
    ----------
    ei : float, stiffness (force x unit^2), > 0
    gravity_hessian : (N, N) ``S``, gravity part per unit rhoS
    tip_hessian : (N, N) ``T``, tip-load part
    lengths : (N,) element lengths
    """
    lengths = np.asarray(lengths, dtype=float)
    base = ei * np.diag(lengths) + tip_hessian
    gravity_min = float(np.linalg.eigvalsh(gravity_hessian)[0])
    headroom = ei * float(lengths.min()) + float(np.linalg.eigvalsh(tip_hessian)[0])
    if headroom <= 0.0:
        paper = 0.0
    elif gravity_min >= 0.0:
        paper = math.inf
    else:
        paper = headroom / -gravity_min
    try:
        factor = np.linalg.cholesky(base)
    except np.linalg.LinAlgError:
        low, high = _stable_interval(base, gravity_hessian)
        return MassLimits(low, high, paper)
    half = np.linalg.solve(factor, gravity_hessian)
    reduced = np.linalg.solve(factor, half.T)  # C^-1 S C^-T, symmetric up to round-off
    softest = float(np.linalg.eigvalsh(0.5 * (reduced + reduced.T))[0])
    high = math.inf if softest >= 0.0 else -1.0 / softest
    return MassLimits(0.0, high, paper)


def _positive_definite(matrix: np.ndarray) -> bool:
    try:
        np.linalg.cholesky(matrix)
    except np.linalg.LinAlgError:
        return False
    return True


def _stable_interval(base: np.ndarray, gravity_hessian: np.ndarray) -> tuple[float, float]:
    """The interval of rhoS > 0 where ``base + rhoS S`` is positive definite, base not.

    ``base + rhoS S = B* + (rhoS - r*) S`` with ``B* = base + r* S``: it is singular
    where ``rhoS = r* - 1 / mu`` for the real eigenvalues mu of ``B*^-1 S``. The
    shift ``r* = 0`` is tried first, then a mass of the problem's own scale.
    """
    scale = float(np.abs(gravity_hessian).max())
    if scale == 0.0:
        return 0.0, 0.0  # the mass changes nothing, and base is not positive definite
    for shift in (0.0, float(np.abs(base).max()) / scale):
        try:
            mu = np.linalg.eigvals(np.linalg.solve(base + shift * gravity_hessian, gravity_hessian))
            break
        except np.linalg.LinAlgError:
            continue
    else:
        return 0.0, 0.0
    real = mu[np.abs(mu.imag) <= 1e-9 * np.abs(mu).max()].real
    roots = shift - 1.0 / real[real != 0.0]
    edges = np.concatenate(([0.0], np.sort(roots[roots > 0.0]), [math.inf]))
    for left, right in zip(edges[:-1], edges[1:]):
        inside = 2.0 * left + 1.0 if math.isinf(right) else 0.5 * (left + right)
        if _positive_definite(base + inside * gravity_hessian):
            return float(left), float(right)
    return 0.0, 0.0


def default_stiffness_floor(total_length: float, weight_per_length: float, tip_load: float) -> float:
    """The default EI scale when every EI is stable: the upright column's buckling stiffness.

    ``rhoS |g| L^3 / 7.837 + 4 |F| L^2 / pi^2`` is the stiffness at which the same
    rope, drawn straight against gravity with its tip load pushing down on it,
    would just stand (Dunkerley's sum of the self-weight and tip-load columns,
    which is never below their combined threshold). It sets the scale of the
    default stiffness when the drawn rest is stable for every EI (hanging ropes,
    straight horizontal ones), where the loads give no threshold.

    Parameters
    ----------
    total_length : L (unit)
    weight_per_length : rhoS |g| (force / unit)
    tip_load : |F| (force)
    """
    return (
        weight_per_length * total_length**3 / SELF_WEIGHT_BUCKLING
        + tip_load * total_length**2 / TIP_LOAD_BUCKLING
    )
