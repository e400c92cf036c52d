"""Dynamic-programming segmentation: optimal against brute force, exact breakpoints, exactly N."""

import itertools

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver.errors import SolverInputError
from game.solver.fitting.segment import curvature_misfits, ours_costs, paper_costs, segment


def _brute_force(costs, n_pieces):
    m = costs.shape[0]
    best, best_gates = np.inf, None
    for inner in itertools.combinations(range(1, m - 1), n_pieces - 1):
        gates = (0, *inner, m - 1)
        total = sum(costs[a, b] for a, b in zip(gates[:-1], gates[1:]))
        if total < best - 1e-12:
            best, best_gates = total, gates
    return best, best_gates


@given(st.integers(0, 10_000), st.integers(2, 11), st.integers(1, 5))
@example(0, 2, 1)
@example(7, 11, 5)
@settings(max_examples=60, deadline=None)
def test_dynamic_program_matches_brute_force(seed, m, n_pieces):
    n_pieces = min(n_pieces, m - 1)
    rng = np.random.default_rng(seed)
    curvature = rng.normal(0.0, 0.02, m)
    s = np.linspace(0.0, 300.0, m)
    for costs in (paper_costs(curvature, s), ours_costs(curvature, s, n_pieces)):
        gates = segment(costs, n_pieces)
        total = sum(costs[a, b] for a, b in zip(gates[:-1], gates[1:]))
        best, _ = _brute_force(costs, n_pieces)
        assert total == pytest.approx(best, rel=1e-12, abs=1e-15)


def test_piecewise_constant_profile_is_split_at_its_jumps():
    # curvature samples of three arcs, jumps after samples 39 and 89; neighbouring pieces
    # share their gate sample, so the gate lands on one side of the jump or the other
    s = np.linspace(0.0, 600.0, 121)
    curvature = np.where(s < 200.0, 0.01, np.where(s < 450.0, -0.02, 0.005))
    for costs in (paper_costs(curvature, s), ours_costs(curvature, s, 3, penalty=0.0)):
        gates = segment(costs, 3)
        assert gates[0] == 0 and gates[3] == 120
        assert gates[1] in (39, 40) and gates[2] in (89, 90)


@pytest.mark.parametrize("n_pieces", [1, 2, 7, 8, 49])
def test_exactly_n_pieces_in_order(n_pieces):
    s = np.linspace(0.0, 100.0, 50)
    gates = segment(ours_costs(np.sin(s / 7.0), s, n_pieces), n_pieces)
    assert len(gates) == n_pieces + 1
    assert gates[0] == 0 and gates[-1] == 49
    assert np.all(np.diff(gates) >= 1)


def test_short_piece_penalty_spreads_pieces_on_a_constant_profile():
    s = np.linspace(0.0, 500.0, 101)
    gates = segment(ours_costs(np.full(101, 0.01), s, 4), 4)
    assert np.all(np.diff(gates) >= 20)  # no free lunch from tiny pieces: near-even split
    gates = segment(paper_costs(np.full(101, 0.01), s), 4)
    assert np.all(np.diff(gates) >= 20)


def test_too_many_pieces_is_an_input_error():
    s = np.linspace(0.0, 10.0, 5)
    with pytest.raises(SolverInputError):
        segment(paper_costs(np.zeros(5), s), 5)


def _ramped_profile(values, counts, width):
    """A piecewise constant curvature blurred by a Gaussian of ``width`` samples, as the smoother does."""
    c = np.repeat(values, counts).astype(float)
    kernel = np.exp(-0.5 * (np.arange(-4 * width, 4 * width + 1) / width) ** 2)
    padded = np.concatenate((np.full(4 * width, c[0]), c, np.full(4 * width, c[-1])))
    return np.convolve(padded, kernel / kernel.sum(), mode="valid")


def test_the_misfit_without_the_ramps_finds_a_small_jump_beside_a_large_one():
    # an inflection (-0.0184 to 0.0134) and two small jumps (0.0026 and 0.0021), as in issue 18
    counts = [20, 32, 30, 38]
    c = _ramped_profile([-0.0184, 0.0134, 0.0108, 0.0129], counts, 2)
    s = np.linspace(0.0, 480.0, len(c))
    true = np.cumsum([0, *counts])
    true[-1] -= 1
    gates = segment(ours_costs(c, s, 4, margin=3), 4)
    assert np.abs(gates - true).max() <= 2


@given(st.integers(0, 10_000), st.integers(0, 4))
@settings(max_examples=30, deadline=None)
def test_a_margin_only_removes_misfit_from_the_ends(seed, margin):
    rng = np.random.default_rng(seed)
    c = rng.normal(size=40)
    s = np.linspace(0.0, 100.0, 40)
    pieces = np.triu(np.ones((40, 40), dtype=bool), k=1)  # k < i: the entries segment() reads
    plain, trimmed = ours_costs(c, s, 3)[pieces], ours_costs(c, s, 3, margin=margin)[pieces]
    # a sub-interval's least-squares misfit to its own mean is never larger
    assert np.all(trimmed <= plain + 1e-12)
    assert np.allclose(trimmed, plain) == (margin == 0)


def test_a_batch_of_programs_splits_each_as_it_alone_would():
    rng = np.random.default_rng(3)
    s = np.linspace(0.0, 500.0, 60)
    curvature = np.cumsum(rng.normal(0.0, 0.002, 60))
    misfit = curvature_misfits(curvature, s)
    stack = np.stack((ours_costs(curvature, s, 7, misfit=misfit), ours_costs(curvature, s, 7, margin=2),
                      paper_costs(curvature, s, misfit=misfit)))
    assert np.array_equal(stack[0], ours_costs(curvature, s, 7), equal_nan=True)
    assert np.array_equal(stack[2], paper_costs(curvature, s), equal_nan=True)
    batched = segment(stack, 7)
    assert batched.shape == (3, 8)
    for costs, gates in zip(stack, batched, strict=True):
        assert np.array_equal(gates, segment(costs, 7))
