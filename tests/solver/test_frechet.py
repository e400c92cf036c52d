"""Discrete Frechet distance: against the recursive definition, known values, no recursion limit."""

import functools
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.errors import SolverInputError
from game.bench.frechet import discrete_frechet


def _recursive(p, q):
    """Eiter and Mannila's recursive definition, memoized: the reference for small inputs."""
    d = lambda i, j: float(np.hypot(*(p[i] - q[j])))  # noqa: E731

    @functools.lru_cache(maxsize=None)
    def c(i, j):
        if i == 0 and j == 0:
            return d(0, 0)
        if i == 0:
            return max(c(0, j - 1), d(0, j))
        if j == 0:
            return max(c(i - 1, 0), d(i, 0))
        return max(min(c(i - 1, j), c(i - 1, j - 1), c(i, j - 1)), d(i, j))

    return c(len(p) - 1, len(q) - 1)


@given(st.integers(0, 100_000), st.integers(1, 12), st.integers(1, 12))
@example(0, 1, 1)
@example(3, 1, 9)
@example(4, 12, 1)
@settings(max_examples=80, deadline=None)
def test_matches_the_recursive_definition(seed, n, m):
    rng = np.random.default_rng(seed)
    p, q = rng.normal(size=(n, 2)), rng.normal(size=(m, 2))
    assert discrete_frechet(p, q) == pytest.approx(_recursive(p, q), rel=1e-12)
    assert discrete_frechet(q, p) == pytest.approx(discrete_frechet(p, q), rel=1e-12)


def test_known_values():
    line = np.stack((np.linspace(0, 10, 11), np.zeros(11)), axis=-1)
    assert discrete_frechet(line, line) == 0.0
    assert discrete_frechet(line, line + [0.0, 3.0]) == pytest.approx(3.0)
    # the same path walked backwards must cross over: the ends are 10 apart
    assert discrete_frechet(line, line[::-1]) == pytest.approx(10.0)
    # a detour: the coupling has to wait at the closest point of the bump
    bump = line.copy()
    bump[5, 1] = 4.0
    assert discrete_frechet(line, bump) == pytest.approx(4.0)


def test_bounded_below_by_the_end_distances_and_by_hausdorff():
    rng = np.random.default_rng(1)
    p, q = rng.normal(size=(40, 2)), rng.normal(size=(30, 2)) + 0.5
    value = discrete_frechet(p, q)
    d = np.hypot(*(p[:, None, :] - q[None, :, :]).transpose(2, 0, 1))
    hausdorff = max(d.min(axis=0).max(), d.min(axis=1).max())
    assert value >= max(d[0, 0], d[-1, -1], hausdorff) - 1e-12


def test_long_curves_need_no_recursion():
    t = np.linspace(0.0, 2 * math.pi, 1500)  # deeper than Python's recursion limit
    p = np.stack((np.cos(t), np.sin(t)), axis=-1)
    assert discrete_frechet(p, 1.5 * p) == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize("p, q", [([], [[0, 0]]), ([[0, 0]], [[0, 0, 0]]), ([[0, float("nan")]], [[0, 0]])])
def test_bad_input(p, q):
    with pytest.raises(SolverInputError):
        discrete_frechet(p, q)
