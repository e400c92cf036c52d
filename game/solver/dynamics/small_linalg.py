"""Cholesky factorizations and linear solves of batches of small matrices, at LAPACK's own cost.

``numpy.linalg.solve`` and ``numpy.linalg.cholesky`` wrap LAPACK generalized
ufuncs (``numpy.linalg._umath_linalg``) in Python that checks shapes, picks
types and installs an error state: for one 10 x 10 matrix that wrapper costs
3 to 5 times the factorization. A rope step makes two such calls, so this
module calls the generalized ufuncs directly when numpy has them (numpy 1.x
and 2.x do) and falls back to ``numpy.linalg`` otherwise, with the same
results: the same LAPACK routines run either way.

The generalized ufuncs report a failure (a matrix that is not positive
definite, or singular) by filling that matrix's result with NaN and raising
the floating-point ``invalid`` flag. Callers run them under
``numpy.errstate(invalid="ignore")`` and read the NaNs: one failing rope of a
batch does not stop the others.
"""

from __future__ import annotations

import numpy as np

try:
    from numpy.linalg import _umath_linalg as _gufuncs

    _CHOLESKY = _gufuncs.cholesky_lo
    _SOLVE_VECTOR = _gufuncs.solve1
    _SOLVE_MATRIX = _gufuncs.solve
except (ImportError, AttributeError):  # a numpy without them: the public functions
    _CHOLESKY = None
    _SOLVE_VECTOR = None
    _SOLVE_MATRIX = None


def _cholesky_public(matrices: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.cholesky(matrices)
    except np.linalg.LinAlgError:
        factors = np.full(matrices.shape, np.nan)
        for index, matrix in enumerate(matrices):
            try:
                factors[index] = np.linalg.cholesky(matrix)
            except np.linalg.LinAlgError:
                pass
        return factors


def _solve_public(matrices: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solutions (B, N, K) of (B, N, N) systems with (B, N, K) right-hand sides; NaN where singular."""
    try:
        return np.linalg.solve(matrices, rhs)
    except np.linalg.LinAlgError:
        solutions = np.full(rhs.shape, np.nan)
        for index, (matrix, columns) in enumerate(zip(matrices, rhs)):
            try:
                solutions[index] = np.linalg.solve(matrix, columns)
            except np.linalg.LinAlgError:
                pass
        return solutions


def cholesky(matrices: np.ndarray, *, public: bool = False) -> np.ndarray:
    """Lower Cholesky factors (B, N, N) of symmetric matrices (B, N, N); all NaN where one is not positive definite.

    ``public`` forces the ``numpy.linalg`` path (for tests).
    """
    if _CHOLESKY is None or public:
        return _cholesky_public(matrices)
    return _CHOLESKY(matrices)


def solve(matrices: np.ndarray, rhs: np.ndarray, *, public: bool = False) -> np.ndarray:
    """``x`` (B, N) with ``A x = b`` for matrices (B, N, N) and right-hand sides (B, N); NaN where A is singular.

    ``public`` forces the ``numpy.linalg`` path (for tests).
    """
    if _SOLVE_VECTOR is None or public:
        return _solve_public(matrices, rhs[..., None])[..., 0]
    return _SOLVE_VECTOR(matrices, rhs)


def solve_columns(matrices: np.ndarray, rhs: np.ndarray, *, public: bool = False) -> np.ndarray:
    """``X`` (B, N, K) with ``A X = R`` for matrices (B, N, N) and right-hand sides (B, N, K); NaN where A is singular.

    ``public`` forces the ``numpy.linalg`` path (for tests).
    """
    if _SOLVE_MATRIX is None or public:
        return _solve_public(matrices, rhs)
    return _SOLVE_MATRIX(matrices, rhs)
