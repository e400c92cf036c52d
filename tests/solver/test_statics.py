"""Inverse statics and stability: equilibrium at the drawn curvatures, the exact
threshold against Cholesky, the paper's bound, the dual form, analytic rods."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from game.solver import rest_rod
from game.solver.curve import ArcCurve
from game.solver.errors import SolverInputError
from game.solver.statics.rod import Rod
from game.solver.statics.stability import SELF_WEIGHT_BUCKLING, TIP_LOAD_BUCKLING, MassLimits, default_stiffness_floor
from game.solver.statics import rest_rods, rho_s_limits
from game.solver.statics.rest import SOFTEST
from tests.solver.test_rod import quad_load_gradient, random_rod

DIRECTIONS = [2 * math.pi * k / 12 for k in range(12)]
curvature_lists = st.lists(st.floats(-12.0, 12.0), min_size=1, max_size=12)


def positive_definite(matrix):
    try:
        np.linalg.cholesky(matrix)
    except np.linalg.LinAlgError:
        return False
    return True


def load_scale(rod):
    """``rhoS |g| L^2 + |F| L``: the size of the load gradient per unit element length."""
    total = rod.curve.total_length
    return rod.rho_s * np.hypot(*rod.gravity) * total**2 + np.hypot(*rod.tip_force) * total


def scaled_load_norm(rod):
    """Spectral norm of ``D^-1/2 W D^-1/2``: the scale of the threshold's round-off."""
    root = np.sqrt(rod.curve.lengths)
    load = rod.hessian(rod.curve.curvatures) - rod.ei * np.diag(rod.curve.lengths)
    return np.abs(np.linalg.eigvalsh(load / np.outer(root, root))).max()


def curves(count=12, seed=0, n_max=30):
    rng = np.random.default_rng(seed)
    return [random_rod(int(rng.integers(1, n_max + 1)), seed * 1000 + k).curve for k in range(count)]


# --------------------------------------------------------------- equilibrium
@pytest.mark.parametrize("tip", [False, True])
@pytest.mark.parametrize("n", [1, 7, 25])
def test_gradient_vanishes_at_the_drawn_curvatures_for_every_gravity_direction(n, tip):
    curve = random_rod(n, 40 + n).curve
    for angle in DIRECTIONS:
        gravity = 9.81 * np.array([math.cos(angle), math.sin(angle)])
        tip_force = [2.0 * math.sin(3 * angle), -1.5] if tip else None
        rod = rest_rod(curve, 0.7, gravity, tip_force=tip_force)
        gradient = rod.gradient(curve.curvatures)
        assert np.all(np.abs(gradient) <= 1e-12 * load_scale(rod) * curve.lengths)


@pytest.mark.parametrize("n", [1, 4])
def test_gradient_vanishes_by_independent_quadrature(n):
    curve = random_rod(n, 60 + n).curve
    for angle in DIRECTIONS[::4]:
        rod = rest_rod(curve, 1.3, [math.cos(angle), math.sin(angle)], tip_force=[0.5, 2.0])
        elastic = rod.ei * curve.lengths * (curve.curvatures - rod.natural_curvatures)
        residual = elastic + quad_load_gradient(rod, curve.curvatures)
        assert np.abs(residual).max() <= 1e-10 * load_scale(rod)


@given(
    curvatures=curvature_lists,
    theta0=st.floats(-math.pi, math.pi),
    angle=st.floats(0.0, 2 * math.pi),
    tip_force=st.one_of(st.none(), st.tuples(st.floats(-5, 5), st.floats(-5, 5))),
    ei=st.one_of(st.none(), st.floats(1e-3, 1e3)),
)
@example([0.0], 0.0, 1.5 * math.pi, None, None)  # straight horizontal: the floor stiffness
@example([12.0, -12.0, 0.0, 6.0], 0.3, 0.5, (3.0, -4.0), None)  # loops
@example([1e-9, 2.0], -1.0, 0.0, (0.0, 0.0), 1e-3)  # sideways gravity, soft
@settings(max_examples=40, deadline=None)
def test_rest_is_an_equilibrium_for_any_curve_and_load(curvatures, theta0, angle, tip_force, ei):
    lengths = np.linspace(0.4, 1.6, len(curvatures))
    curve = ArcCurve([0.5, -0.5], theta0, curvatures, lengths)
    rod = rest_rod(curve, 0.6, 9.81 * np.array([math.cos(angle), math.sin(angle)]), ei=ei, tip_force=tip_force)
    assert np.all(np.abs(rod.gradient(curve.curvatures)) <= 1e-12 * load_scale(rod) * lengths)


def test_stable_rest_springs_back_after_a_push():
    for curve in curves(6, seed=3, n_max=12):
        rod = rest_rod(curve, 1.0, [0.0, -9.81], tip_force=[0.3, -1.0])
        kappa = curve.curvatures + 1e-3 / curve.total_length * np.sin(np.arange(curve.n_arcs) + 1.0)
        for _ in range(8):
            kappa = kappa - np.linalg.solve(rod.hessian(kappa), rod.gradient(kappa))
        assert np.allclose(kappa, curve.curvatures, rtol=0, atol=1e-10 / curve.total_length)


# ----------------------------------------------------------------- stability
def test_exact_threshold_separates_stable_from_unstable():
    tested = 0
    for seed in range(4):
        for curve in curves(8, seed=10 + seed):
            for angle in DIRECTIONS[::3]:
                tip_force = [1.0, -2.0] if seed % 2 else None
                rod = rest_rod(curve, 0.8, 9.81 * np.array([math.cos(angle), math.sin(angle)]), tip_force=tip_force)
                threshold = rod.ei_min_exact
                if threshold <= 1e-7 * scaled_load_norm(rod):
                    assert positive_definite(rod.hessian(curve.curvatures))
                    continue
                tested += 1
                above = rest_rod(curve, 0.8, rod.gravity, ei=threshold * (1 + 1e-6), tip_force=tip_force)
                below = rest_rod(curve, 0.8, rod.gravity, ei=threshold * (1 - 1e-6), tip_force=tip_force)
                assert above.stable and positive_definite(above.hessian(curve.curvatures))
                assert not below.stable and not positive_definite(below.hessian(curve.curvatures))
                paper = rest_rod(curve, 0.8, rod.gravity, ei=rod.ei_min_paper * (1 + 1e-6), tip_force=tip_force)
                assert positive_definite(paper.hessian(curve.curvatures))
    assert tested >= 100



@given(
    curvature_lists,
    st.lists(st.floats(0.05, 3.0), min_size=12, max_size=12),
    st.floats(-math.pi, math.pi),
    st.floats(0.0, 2 * math.pi),
    st.one_of(st.none(), st.tuples(st.floats(-5, 5), st.floats(-5, 5))),
)
@example([0.0, 0.0, 0.0], [1.0] * 12, math.pi / 2, 1.5 * math.pi, None)  # upright: equal lengths, exact = paper
@example([0.0], [1.0] * 12, 0.0, 1.5 * math.pi, None)  # horizontal: both zero
@example([9.0, -9.0, 0.0, 4.0], [0.9, 1.2, 0.05, 2.5] + [1.0] * 8, 0.3, 0.5, (3.0, -4.0))  # loops
@settings(max_examples=60, deadline=None)
def test_exact_threshold_never_exceeds_the_paper_bound(curvatures, lengths, theta0, angle, tip_force):
    curve = ArcCurve([0.0, 0.0], theta0, curvatures, lengths[: len(curvatures)])
    rod = rest_rod(curve, 1.0, [math.cos(angle), math.sin(angle)], ei=1.0, tip_force=tip_force)
    assert 0.0 <= rod.ei_min_exact <= rod.ei_min_paper * (1 + 1e-12) + 1e-14 * scaled_load_norm(rod)


def test_default_stiffness_is_the_margin_times_the_chosen_threshold():
    curve = ArcCurve([0.0, 0.0], 1.2, [0.5, -1.0, 2.0, 0.0], [1.0, 0.4, 0.8, 1.5])
    rod = rest_rod(curve, 2.0, [0.0, -9.81])
    assert 0.0 < rod.ei_min_exact < rod.ei_min_paper
    assert rod.ei == 1.5 * rod.ei_min_exact and rod.stable
    assert rest_rod(curve, 2.0, [0.0, -9.81], margin=3.0).ei == 3.0 * rod.ei_min_exact
    paper = rest_rod(curve, 2.0, [0.0, -9.81], bound="paper")
    assert paper.ei == 1.5 * rod.ei_min_paper and paper.ei_min_exact == rod.ei_min_exact
    soft = rest_rod(curve, 2.0, [0.0, -9.81], ei=0.5 * rod.ei_min_exact)
    assert soft.ei == 0.5 * rod.ei_min_exact and not soft.stable and soft.hessian_min_eigenvalue < 0
    assert rod.hessian_min_eigenvalue > 0


@pytest.mark.parametrize("bound", ["exact", "paper"])
def test_a_shape_that_nearly_hangs_is_no_softer_than_its_floor_allows(bound):
    # a hanging rope whose short tip curls up: a tiny column under a tiny weight, so a threshold
    # under a millionth of the floor's; without the bound its EI would be a chain's
    curve = ArcCurve([0.0, 0.0], -math.pi / 2, [0.0, 0.0, 0.3], [300.0, 300.0, 10.0])
    rod = rest_rod(curve, 0.0002, [0.0, -900.0], margin=60.0, bound=bound)
    floor = default_stiffness_floor(curve.total_length, 0.0002 * 900.0, 0.0)
    threshold = rod.ei_min_exact if bound == "exact" else rod.ei_min_paper
    assert 0.0 < threshold < 0.1 * SOFTEST * floor
    assert rod.ei == 60.0 * (SOFTEST * floor) and rod.stable
    # above the bound the default is the margin times the threshold, exactly as before
    raised = rest_rod(curve, 0.0002, [0.0, -900.0], margin=60.0, bound=bound, tip_force=[0.0, -20.0])
    raised_threshold = raised.ei_min_exact if bound == "exact" else raised.ei_min_paper
    assert raised_threshold > SOFTEST * default_stiffness_floor(curve.total_length, 0.18, 20.0)
    assert raised.ei == 60.0 * raised_threshold


def test_stiffer_rods_need_less_natural_curvature():
    curve = random_rod(8, 5).curve
    soft = rest_rod(curve, 1.0, [0.0, -9.81])
    stiff = rest_rod(curve, 1.0, [0.0, -9.81], ei=10 * soft.ei)
    assert np.allclose(stiff.natural_curvatures - curve.curvatures, (soft.natural_curvatures - curve.curvatures) / 10)


def test_batched_rests_equal_single_ones():
    mixed = curves(9, seed=50, n_max=6) + [ArcCurve([0, 0], -math.pi / 2, [0.0, 0.0], [1.0, 1.0])]
    for options in ({}, {"bound": "paper", "margin": 2.0}, {"ei": 3.0, "tip_force": [0.5, -1.0]}):
        batch = rest_rods(mixed, 0.9, [0.2, -9.81], **options)
        for curve, rod in zip(mixed, batch):
            single = rest_rod(curve, 0.9, [0.2, -9.81], **options)
            assert rod.curve is curve or rod.curve == curve
            assert rod.ei == pytest.approx(single.ei, rel=1e-12)
            assert rod.ei_min_exact == pytest.approx(single.ei_min_exact, rel=1e-12, abs=1e-300)
            assert rod.ei_min_paper == pytest.approx(single.ei_min_paper, rel=1e-12, abs=1e-300)
            assert np.allclose(rod.natural_curvatures, single.natural_curvatures, rtol=1e-12, atol=1e-12)
            assert np.array_equal(rod.tip_force, single.tip_force)


# ----------------------------------------------------------- analytic rods
def test_straight_horizontal_rod():
    lengths = np.array([0.5, 1.0, 1.5, 1.0])
    curve = ArcCurve([0.0, 0.0], 0.0, np.zeros(4), lengths)
    rod = rest_rod(curve, 2.0, [0.0, -9.81])
    _, gravity_part, _ = rod.hessian_parts(curve.curvatures)
    assert not np.any(gravity_part)  # g . t = 0 along the rod
    assert rod.ei_min_exact == rod.ei_min_paper == 0.0
    total = lengths.sum()
    assert rod.ei == 1.5 * default_stiffness_floor(total, 2.0 * 9.81, 0.0)
    assert rod.ei == pytest.approx(1.5 * 2.0 * 9.81 * total**3 / 7.83734743894348, rel=1e-15)
    # kappa0 = element average of the bending moment rhoS g (L - s)^2 / 2 over EI
    arm = total - curve.gate_arclengths
    want = 2.0 * 9.81 * (arm[:-1] ** 3 - arm[1:] ** 3) / (6 * rod.ei * lengths)
    assert np.allclose(rod.natural_curvatures, want, rtol=1e-14, atol=0)


def test_straight_vertical_hanging_rod_is_stable_for_any_stiffness():
    lengths = np.array([0.3, 1.0, 0.7])
    curve = ArcCurve([1.0, 5.0], -math.pi / 2, np.zeros(3), lengths)
    for ei in (1e-9, 1e-3, 1.0, 1e6):
        rod = rest_rod(curve, 1.5, [0.0, -9.81], ei=ei)
        assert rod.ei_min_exact == rod.ei_min_paper == 0.0 and rod.stable
        assert positive_definite(rod.hessian(curve.curvatures))
        assert np.abs(rod.natural_curvatures).max() <= 1e-14 * 1.5 * 9.81 * 2.0**2 / ei
    # S = |g| int (L - s) a_i a_j ds: for one element of length L, |g| L^4 / 12
    single = rest_rod(ArcCurve([0, 0], -math.pi / 2, [0.0], [2.0]), 1.0, [0.0, -9.81], ei=1.0)
    assert single.hessian_parts([0.0])[1][0, 0] == pytest.approx(9.81 * 2.0**4 / 12, rel=1e-14)
    assert rho_s_limits(curve, 1.0, [0.0, -9.81]).high == math.inf


@pytest.mark.parametrize("load", ["self weight", "tip load"])
def test_upright_column_buckles_at_the_classical_load(load):
    """Greenhill's column under its own weight, Euler's under a tip load: the
    Ritz threshold rises to the classical value from below at order 2 in 1/N."""
    total = 2.0
    errors = []
    for n in (8, 16, 32, 64):
        curve = ArcCurve([0.0, 0.0], math.pi / 2, np.zeros(n), np.full(n, total / n))
        if load == "self weight":
            rod = rest_rod(curve, 1.0, [0.0, -9.81])
            classical = 9.81 * total**3 / SELF_WEIGHT_BUCKLING
        else:
            rod = rest_rod(curve, 1.0, [0.0, 0.0], tip_force=[0.0, -3.0])
            classical = 3.0 * total**2 / TIP_LOAD_BUCKLING
        errors.append(1.0 - rod.ei_min_exact / classical)
        assert rod.ei_min_exact == pytest.approx(rod.ei_min_paper, rel=1e-12)  # equal lengths
    assert all(e > 0 for e in errors) and errors[-1] < 1e-4
    slopes = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(slopes - 2.0) < 0.02)


def test_small_deflection_cantilever_matches_beam_theory():
    """A straight rod with no natural curvature, clamped horizontally, sags by
    q L^4 / (8 EI) at the tip; the piecewise-constant curvature gives exactly
    that times 1 - 1/(3 N^2) in the linear limit."""
    total, ei, weight = 2.0, 1.0, 1e-4 / 8.0  # q L^3 / EI = 1e-4
    for n in (1, 2, 5, 40):
        curve = ArcCurve([0.0, 0.0], 0.0, np.zeros(n), np.full(n, total / n))
        rod = Rod(curve, ei, weight / 9.81, [0.0, -9.81], np.zeros(n))
        kappa = np.zeros(n)
        for _ in range(6):
            kappa = kappa - np.linalg.solve(rod.hessian(kappa), rod.gradient(kappa))
        sag = -ArcCurve([0.0, 0.0], 0.0, kappa, curve.lengths).tip[1]
        beam = weight * total**4 / (8 * ei)
        assert sag == pytest.approx(beam * (1 - 1 / (3 * n * n)), rel=1e-8)
    assert sag == pytest.approx(beam, rel=3e-4)


# --------------------------------------------------------------- dual form
def test_mass_limit_separates_stable_from_unstable():
    tested = 0
    for curve in curves(10, seed=30):
        limits = rho_s_limits(curve, 2.0, [0.0, -9.81])
        assert limits.low == 0.0 and limits.paper <= limits.high * (1 + 1e-12)
        if math.isinf(limits.high):
            continue
        tested += 1
        for factor, stable in ((1 - 1e-6, True), (1 + 1e-6, False)):
            rod = rest_rod(curve, limits.high * factor, [0.0, -9.81], ei=2.0)
            assert positive_definite(rod.hessian(curve.curvatures)) is stable
        # the two forms agree: at the mass limit, the stiffness threshold is EI
        at_limit = rest_rod(curve, limits.high, [0.0, -9.81], ei=2.0)
        assert at_limit.ei_min_exact == pytest.approx(2.0, rel=1e-9)
    assert tested >= 5


def test_a_compressive_tip_load_needs_a_minimum_weight():
    """Hanging straight down with the tip pushed up: the load alone buckles
    the rod, the tension of its own weight stabilizes it."""
    curve = ArcCurve([0.0, 0.0], -math.pi / 2, np.zeros(6), np.full(6, 0.5))
    ei, push = 1.0, [0.0, 2.0]  # 2 L^2 / EI = 18 > pi^2 / 4
    limits = rho_s_limits(curve, ei, [0.0, -9.81], tip_force=push)
    assert limits.low > 0.0 and limits.high == math.inf and limits.paper == 0.0
    for factor, stable in ((1 + 1e-6, True), (1 - 1e-6, False)):
        rod = rest_rod(curve, limits.low * factor, [0.0, -9.81], ei=ei, tip_force=push)
        assert rod.stable is stable
        assert positive_definite(rod.hessian(curve.curvatures)) is stable


def test_minimum_weight_of_one_element_is_analytic():
    """One straight element hanging down, pushed up at the tip by P: the Hessian
    is the scalar ``EI L - P L^3 / 3 + rhoS g L^4 / 12``."""
    length, ei, push, g = 1.5, 0.4, 2.0, 9.81
    curve = ArcCurve([0.0, 0.0], -math.pi / 2, [0.0], [length])
    limits = rho_s_limits(curve, ei, [0.0, -g], tip_force=[0.0, push])
    want = (push * length**3 / 3 - ei * length) / (g * length**4 / 12)
    assert limits.low == pytest.approx(want, rel=1e-12) and limits.high == math.inf
    horizontal = ArcCurve([0.0, 0.0], 0.0, [0.0], [length])  # S = 0: the mass cannot help
    assert rho_s_limits(horizontal, ei, [0.0, -g], tip_force=[-push, 0.0]) == MassLimits(0.0, 0.0, 0.0)


# ------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"rho_s": 0.0}, "rho_s must be"),
        ({"rho_s": float("nan")}, "rho_s must be"),
        ({"gravity": [0.0, float("nan")]}, "gravity must be two finite"),
        ({"gravity": [1.0, 2.0, 3.0]}, "gravity must be two"),
        ({"ei": -1.0}, "ei must be"),
        ({"margin": 0.0}, "margin must be"),
        ({"bound": "loose"}, "bound must be"),
        ({"tip_force": [1.0]}, "tip_force must be"),
        ({"gravity": [0.0, 0.0]}, "give ei"),
    ],
)
def test_bad_input_raises_one_line_errors(kwargs, message):
    arguments = {"rho_s": 1.0, "gravity": [0.0, -9.81], **kwargs}
    curve = ArcCurve([0.0, 0.0], 0.0, [1.0], [1.0])
    with pytest.raises(SolverInputError, match=message) as error:
        rest_rod(curve, arguments.pop("rho_s"), arguments.pop("gravity"), **arguments)
    assert "\n" not in str(error.value)


def test_any_curve_like_object_is_accepted():
    like = SimpleNamespace(origin=[0.0, 1.0], theta0=0.2, curvatures=[0.5, 1.0], lengths=[1.0, 2.0])
    rod = rest_rod(like, 1.0, [0.0, -9.81])
    assert rod.curve == ArcCurve([0.0, 1.0], 0.2, [0.5, 1.0], [1.0, 2.0])
    with pytest.raises(SolverInputError, match="not a curve"):
        rest_rod(object(), 1.0, [0.0, -9.81])
    with pytest.raises(SolverInputError, match="at least one element"):
        rest_rod(SimpleNamespace(origin=[0, 0], theta0=0.0, curvatures=[], lengths=[]), 1.0, [0.0, -9.81])
