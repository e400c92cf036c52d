"""The integrals over one circular element that the dynamics needs, as functions of its turn.

With ``I_k(x) = int_0^x xi^k exp(i Y xi) d xi`` (an arc of turn ``Y = kappa l``
traversed up to the fraction x of its length), :func:`element_columns` gives,
per element, the 13 complex numbers

- ``I_k(1)``, ``k = 0..3`` (chord, moments),
- ``J_k = int_0^1 I_k(x) dx``, ``k = 0..2``,
- ``L_ab = int_0^1 conj(I_a(x)) I_b(x) dx`` for ``(a, b)`` in
  (0,0), (0,1), (0,2), (1,1), (1,2),
- and ``L_10 = conj(L_01)``, which the centripetal table reads beside the others.

Up to :data:`SERIES_TURN_LIMIT` every column is a power series
``sum_p (i Y)^p r_p`` with real ``r_p`` bounded by ``2^p / p!``: one real
matmul of the powers of ``Y`` with a constant table, losing at most two digits
for ``|Y| <= pi``. A larger turn is halved until it is below the limit and
the table is then doubled back exactly (:func:`_doubled`): the two halves of
an arc are arcs of half the turn, and every column of the whole is a bilinear
combination of the columns of the halves with ``exp(i Y / 2)`` and binomial
coefficients. So a looped element costs a few array operations per halving,
never quadrature nodes.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

SERIES_TURN_LIMIT = math.pi
"""Largest element turn ``|kappa l|`` (rad) evaluated by the series itself; larger ones are halved."""

_TRUNCATION = 1e-18

# (a, b) of the L_ab columns, in order
PAIRS = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2))
COLUMNS = 4 + 3 + len(PAIRS) + 1
"""Columns of :func:`element_columns`: ``I_0..I_3(1)``, ``J_0..J_2``, the ``L_ab`` of :data:`PAIRS`, then ``L_10``."""
_L01, _L10 = 8, 12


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
        for a, b in PAIRS
    ]
    return ends + means + products


@lru_cache(maxsize=None)
def _terms_for(turn_64ths: int) -> int:
    return _series_terms(turn_64ths / 64.0)


@lru_cache(maxsize=None)
def _series_table(terms: int) -> np.ndarray:
    """Coefficients (columns, terms) of the powers ``Y^(2m)`` then ``Y^(2m+1)``, m < terms / 2.

    ``(i Y)^p`` is real for even p and imaginary for odd p: the even powers
    give the real parts, the odd ones the imaginary parts (see :func:`_series`).
    """
    half = terms // 2
    table = np.zeros((COLUMNS, terms))
    for m in range(half):
        sign = (-1.0) ** m
        table[:_L10, m] = sign * np.array(_series_coefficients(2 * m))
        table[:_L10, half + m] = sign * np.array(_series_coefficients(2 * m + 1))
    # the conjugate: the same real parts, the imaginary parts negated
    table[_L10, :half] = table[_L01, :half]
    table[_L10, half:] = -table[_L01, half:]
    table.setflags(write=False)
    return table


def _series(turn: np.ndarray, largest: float) -> np.ndarray:
    """(13, R) complex columns of R turns (R,), all at most ``largest`` in size."""
    # terms for the largest turn rounded up to 1/64 rad: a few cached counts
    terms = _terms_for(math.ceil(largest * 64.0))
    half = terms // 2
    # powers (terms, R, 2): even powers in the real slots, odd ones in the
    # imaginary slots, so that one real matmul lands on the interleaved
    # (real, imaginary) layout of a complex (13, R) array
    powers = np.zeros((terms, turn.shape[0], 2))
    even = powers[:half, :, 0]
    np.power(turn * turn, _EXPONENTS[:half, None], out=even)
    np.multiply(even, turn, out=powers[half:, :, 1])
    values = _series_table(terms) @ powers.reshape(terms, -1)
    return values.view(complex)


_EXPONENTS = np.arange(64)


def _binomials(size: int) -> np.ndarray:
    """(size, size) ``C(k, j)`` at row j, column k: ``x @ P`` is ``sum_j C(k, j) x_j`` in column k."""
    return np.array([[math.comb(k, j) for k in range(size)] for j in range(size)], dtype=float)


def _doubling_tables() -> tuple[np.ndarray, np.ndarray]:
    """The linear part of a doubling: (12, 13) complex ``same`` and ``turned`` (see :func:`_doubled`).

    They act on the 13 columns of the half (the last is ``L_10``) and give
    the first 12 of the whole: ``same`` the terms without ``exp(i Y)``,
    ``turned`` those multiplied by it.
    """
    same, turned = np.zeros((COLUMNS, _L10)), np.zeros((COLUMNS, _L10))
    same[:4, :4] = np.eye(4)
    turned[:4, :4] = _binomials(4)
    same[4:7, 4:7] = np.eye(3)
    same[:3, 4:7] += np.eye(3)
    turned[4:7, 4:7] = _binomials(3)
    same[7:12, 7:12] = np.eye(len(PAIRS))
    # L_ij sources by row: (0,0), (0,1), (0,2) = rows 7, 8, 9; (1,0) = row 12; (1,1), (1,2) = rows 10, 11
    row_of = {(0, 0): 7, (0, 1): 8, (0, 2): 9, (1, 0): 12, (1, 1): 10, (1, 2): 11}
    for column, (a, b) in enumerate(PAIRS):
        for i in range(a + 1):
            for j in range(b + 1):
                same[row_of[i, j], 7 + column] += math.comb(a, i) * math.comb(b, j)
    scale = np.array(
        [2.0 ** -(k + 1) for k in range(4)] + [2.0 ** -(k + 2) for k in range(3)] + [2.0 ** -(a + b + 3) for a, b in PAIRS]
    )
    same, turned = (same * scale).T + 0j, (turned * scale).T + 0j
    same.setflags(write=False)
    turned.setflags(write=False)
    return same, turned


_SAME, _TURNED = _doubling_tables()
_LEFT = np.array([a for a, _ in PAIRS])
_RIGHT = np.array([b for _, b in PAIRS])
_MEANS_LEFT, _MEANS_RIGHT = 4 + _LEFT, 4 + _RIGHT
_PRODUCT_SCALE = np.array([2.0 ** -(a + b + 3) for a, b in PAIRS])[:, None] + 0j


def _doubled(half: np.ndarray, half_turn: np.ndarray) -> np.ndarray:
    """The columns (13, R) of arcs of turn ``2 Y`` from those of turn ``Y`` (R,).

    On the first half of the arc (``x = y / 2``) ``I_k(x) = 2^-(k+1) I~_k(y)``;
    on the second (``x = (1 + y) / 2``) ``I_k(x) = 2^-(k+1) (A_k + E sum_j C(k, j) I~_j(y))``
    with ``A_k = I~_k(1)`` and ``E = exp(i Y)``. Integrating over y, every
    column of the whole is linear in the half's columns (with and without
    ``E``: :func:`_doubling_tables`) plus, for ``L_ab``, the products
    ``conj(A_a) (A_b + E B_b) + A_b conj(E B_a)``, ``B_k = sum_j C(k, j) J~_j``.
    """
    turned = (_TURNED @ half) * np.exp(1j * half_turn)
    whole = _SAME @ half
    whole += turned
    ends = half[:4]
    left, right = ends[_LEFT], ends[_RIGHT]
    # turned[4 + k] is 2^-(k+2) E B_k: rescaled to E B_k
    shifted_left = turned[_MEANS_LEFT] * _LEFT_RESCALE
    shifted_right = turned[_MEANS_RIGHT] * _RIGHT_RESCALE
    whole[7:] += _PRODUCT_SCALE * (np.conj(left) * (right + shifted_right) + right * np.conj(shifted_left))
    return np.concatenate((whole, np.conj(whole[_L01 : _L01 + 1])))


# turned[:, 4 + k] carries 2^-(k+2); the products want B_k itself. The scales are
# complex (numpy would cast them for every product: the same numbers, a slower loop)
_LEFT_RESCALE = 2.0 ** (_LEFT + 2.0)[:, None] + 0j
_RIGHT_RESCALE = 2.0 ** (_RIGHT + 2.0)[:, None] + 0j


def element_columns(turn: np.ndarray) -> np.ndarray:
    """The 13 integrals of the module docstring for every element, columns first.

    Parameters
    ----------
    turn : (...) element turns ``kappa l`` (rad)

    Returns
    -------
    complex ndarray, shape ``(13,) + turn.shape``, columns as in :data:`COLUMNS`
    (each column contiguous).

    Notes
    -----
    A row's values depend on its own turn and, through the series' term
    count (chosen for the largest reduced turn of the call), on nothing else
    beyond round-off below ``1e-18``.
    """
    turn = np.asarray(turn, dtype=float)
    rows = turn.ravel()
    size = np.abs(rows)
    largest = size.max(initial=0.0)
    if largest <= SERIES_TURN_LIMIT:
        return _series(rows, largest).reshape(COLUMNS, *turn.shape)
    # halvings per row: the smallest k with |Y| / 2^k <= the limit (exact scalings)
    mantissa, exponent = np.frexp(size / SERIES_TURN_LIMIT)
    halvings = np.where(size > SERIES_TURN_LIMIT, exponent - (mantissa == 0.5), 0)
    reduced = np.ldexp(rows, -halvings)
    values = _series(reduced, float(np.abs(reduced).max()))
    for level in range(int(halvings.max()), 0, -1):
        which = np.flatnonzero(halvings >= level)
        half_turn = reduced[which]
        values[:, which] = _doubled(values[:, which], half_turn)
        reduced[which] = 2.0 * half_turn
    return values.reshape(COLUMNS, *turn.shape)
