"""A remembered fit is the fit: the rope maker asks the memory, and nothing it makes changes."""

import numpy as np
import pytest

import game.solver
from game.sim import fit_memory
from game.sim.input import Stroke
from game.sim.rope_maker import make_rope, rope_points
from game.sim.strokes import looped_stroke

from .helpers import make_level

ANCHOR = (800.0, 500.0)
HAND = np.array((1000.0, 201.0))


@pytest.fixture
def counted_fits(monkeypatch):
    """Counts the fits actually made (the memory starts and ends empty)."""
    fit_memory.forget()
    calls = []
    real = game.solver.fit_arcs

    def counting(points, n_arcs):
        calls.append(n_arcs)
        return real(points, n_arcs)

    monkeypatch.setattr(game.solver, "fit_arcs", counting)
    yield calls
    fit_memory.forget()


def _rope(stroke):
    return make_rope(stroke, make_level(), [(ANCHOR, None)], HAND)


def test_the_second_rope_from_the_same_stroke_is_not_fitted_again_and_is_the_same(counted_fits):
    stroke = looped_stroke(ANCHOR, HAND, 1, 40.0, n_arcs=10)
    first = _rope(stroke)
    second = _rope(stroke)
    assert counted_fits == [10]
    fit_memory.forget()
    fresh = _rope(stroke)
    assert counted_fits == [10, 10]
    for made in (second, fresh):
        assert np.array_equal(made.rod.curve.curvatures, first.rod.curve.curvatures)
        assert np.array_equal(made.rod.curve.lengths, first.rod.curve.lengths)
        assert made.rod.ei == first.rod.ei


def test_another_n_or_another_anchor_position_is_another_fit(counted_fits):
    stroke = looped_stroke(ANCHOR, HAND, 1, 40.0, n_arcs=10)
    _rope(stroke)
    _rope(Stroke(stroke.points, 11))
    make_rope(stroke, make_level(), [((801.0, 500.0), None)], HAND)
    assert counted_fits == [10, 11, 10]


def test_a_remembered_curve_is_what_the_rope_is_made_from(counted_fits):
    stroke = looped_stroke(ANCHOR, HAND, 0, 0.0, n_arcs=6)
    wanted = rope_points(stroke, make_level(), [(ANCHOR, None)])
    curve = game.solver.fit_arcs(wanted.points, wanted.n_arcs)
    counted_fits.clear()
    fit_memory.remember(wanted.points, wanted.n_arcs, curve)
    assert fit_memory.known(wanted.points, wanted.n_arcs)
    made = _rope(stroke)
    assert counted_fits == []
    assert np.array_equal(made.rod.curve.curvatures, curve.curvatures)


def test_the_memory_keeps_the_latest_fits_only(counted_fits):
    points = np.array([[0.0, 0.0], [30.0, 5.0], [60.0, 0.0], [90.0, -8.0]])
    for k in range(fit_memory.MEMORY + 3):
        fit_memory.fit(points + [0.0, float(k)], 2)
    assert len(counted_fits) == fit_memory.MEMORY + 3
    assert not fit_memory.known(points, 2)
    assert fit_memory.known(points + [0.0, float(fit_memory.MEMORY + 2)], 2)


def test_a_refused_fit_is_not_remembered(counted_fits):
    points = np.array([[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(game.solver.SolverInputError):
        fit_memory.fit(points, 50)
    assert not fit_memory.known(points, 50)
