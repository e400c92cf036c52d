"""Entire functions behind the closed forms of a circular arc, exact near zero.

A circular arc of curvature ``kappa`` starting at angle ``theta`` has, after an
arclength ``u``, the chord ``u * phi1(i kappa u) * exp(i theta)`` (positions are
complex numbers ``x + i y`` inside the solver). Straight elements
(``kappa = 0``) are the value at zero, never a division by ``kappa``.

The functions are ``psi_k(z) = int_0^1 x^k exp(z x) dx`` for ``k = 0, 1, 2``,
and ``phi2(z) = int_0^1 (1 - x) exp(z x) dx``: moments of an arc. Each is evaluated by its
Taylor series for ``|z| < 1`` (20 terms: truncation below 1e-19) and by the
closed form elsewhere, where its cancellation costs at most one digit.
"""

import numpy as np

_SERIES_RADIUS = 1.0
_SERIES_TERMS = 20


def _coefficient_table() -> np.ndarray:
    """(terms, 3) constant table ``1 / (n! (n + k + 1))`` of the series of ``psi_k``."""
    n = np.arange(_SERIES_TERMS)
    factorials = np.cumprod(np.maximum(n, 1)).astype(float)
    table = 1.0 / (factorials[:, None] * (n[:, None] + np.arange(3) + 1.0))
    table.setflags(write=False)
    return table


_COEFFICIENTS = _coefficient_table()


def _powers(z: np.ndarray) -> np.ndarray:
    """``z^0 .. z^(terms - 1)`` (..., terms), by one running product."""
    powers = np.empty((*z.shape, _SERIES_TERMS), dtype=complex)
    powers[..., 0] = 1.0
    powers[..., 1:] = z[..., None]
    return np.cumprod(powers, axis=-1, out=powers)


def _taylor(z: np.ndarray, k: int) -> np.ndarray:
    """``sum_n z^n / (n! (n + k + 1))``, the series of ``psi_k``."""
    return _powers(z) @ _COEFFICIENTS[:, k]


def _split(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the series applies, and ``z`` zeroed there or set to 1 elsewhere (no division by 0)."""
    small = np.abs(z) < _SERIES_RADIUS
    return small, np.where(small, z, 0.0), np.where(small, 1.0, z)


def psi(z: np.ndarray, k: int) -> np.ndarray:
    """Moment ``psi_k(z) = int_0^1 x^k exp(z x) dx`` for complex ``z``.

    Parameters
    ----------
    z : complex ndarray, any shape
    k : int, 0, 1 or 2

    Returns
    -------
    complex ndarray, the shape of ``z``. ``psi_0`` is the chord factor
    ``phi1``: ``int_0^u exp(i kappa v) dv = u psi_0(i kappa u)``.
    """
    z = np.asarray(z, dtype=complex)
    small, zs, zl = _split(z)
    ez = np.exp(zl)
    # psi_k = (e^z - k psi_{k-1}) / z, stable for |z| >= 1 and k <= 2
    big = (ez - 1.0) / zl
    for j in range(1, k + 1):
        big = (ez - j * big) / zl
    return np.where(small, _taylor(zs, k), big)


def phi1(z: np.ndarray) -> np.ndarray:
    """``(exp(z) - 1) / z``, with value 1 at ``z = 0``; the chord factor of an arc."""
    return psi(z, 0)


def phi2(z: np.ndarray) -> np.ndarray:
    """``(exp(z) - 1 - z) / z^2``, with value 1/2 at 0; ``int_0^u chord = u^2 phi2``."""
    return psi(z, 0) - psi(z, 1)


_EPS = np.finfo(float).eps


def sinc(x: np.ndarray) -> np.ndarray:
    """``sin(x) / x`` (1 at 0), the same bits as ``numpy.sinc(x / pi)`` without its wrapper's cost.

    The rope's hot paths (element chords, contact points) call it on small arrays, where
    ``numpy.sinc``'s argument conversions cost more than the arithmetic.
    """
    y = np.pi * (x / np.pi)
    y = np.where(y, y, _EPS)
    return np.sin(y) / y
