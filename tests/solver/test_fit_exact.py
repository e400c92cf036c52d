"""Exact cases of the fit: known arcs are recovered, and each stage's mathematics is checked."""

import math

import numpy as np
import pytest
from scipy.optimize import nnls

from game.solver.curve import ArcCurve
from game.solver.fitting import refine as refine_module
from game.solver.fitting.fit import fit_stroke
from game.solver.fitting.paper import arcs_through, lemma_tangents
from game.solver.fitting.reconstruct import floating_tangents, nonnegative_least_squares

KNOWN = {
    "one arc": ArcCurve([100.0, 50.0], 0.4, [1 / 120.0], [300.0]),
    "s with a straight": ArcCurve([0.0, 0.0], 0.0, [0.012, 0.0, -0.015], [140.0, 90.0, 160.0]),
    "five arcs": ArcCurve([10.0, 20.0], 0.3, [0.01, -0.02, 0.005, 0.0, 0.03], [100.0, 80.0, 150.0, 60.0, 90.0]),
    # a drawn loop: 1.3 turns over two arcs (one arc stays under MAX_TURNING, short of a full circle)
    "loop": ArcCurve([300.0, 300.0], -0.2, [0.004, 0.03, 0.025, -0.01], [120.0, 160.0, 140.0, 150.0]),
    "eight arcs": ArcCurve([0.0, 0.0], 1.0, [0.02, -0.01, 0.015, -0.02, 0.01, 0.0, 0.025, -0.005],
                           [60.0, 90.0, 70.0, 80.0, 60.0, 50.0, 80.0, 100.0]),
}


@pytest.mark.parametrize("name", sorted(KNOWN))
def test_a_curve_of_n_known_arcs_is_recovered_to_a_tenth_of_a_pixel(name):
    true = KNOWN[name]
    points = true.sample(1200)
    fit = fit_stroke(points, true.n_arcs).curve
    s = np.linspace(0.0, 1.0, 2000)
    gap = np.hypot(*(fit.points_at(s * fit.total_length) - true.points_at(s * true.total_length)).T)
    assert gap.max() < 0.1
    assert np.allclose(fit.origin, true.origin)
    assert abs(fit.total_length - true.total_length) < 0.1


def test_floating_tangents_are_exact_on_gates_of_a_true_arc_curve():
    true = KNOWN["five arcs"]
    curve = floating_tangents(true.origin, true.gate_points, true.gate_angles, true.gate_arclengths,
                              min_length=1.0)
    assert np.allclose(curve.lengths, true.lengths, rtol=1e-9)
    assert np.allclose(curve.curvatures, true.curvatures, atol=1e-12)


def test_floating_tangents_keep_drawn_winding_and_straight_pieces():
    # a straight piece then a full loop: Delta = 2 pi comes from the unwrapped angles
    angles = np.array([0.0, 0.0, 2 * math.pi])
    points = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 0.0]])
    curve = floating_tangents(points[0], points, angles, np.array([0.0, 100.0, 100.0 + 2 * math.pi * 30]),
                              min_length=0.5)
    assert curve.curvatures[0] == 0.0
    assert curve.curvatures[1] * curve.lengths[1] == pytest.approx(2 * math.pi)
    assert np.all(curve.lengths >= 0.5)


def test_floating_tangent_lengths_respect_the_lower_bound():
    # gates that would need a negative length (swapped gates, the paper's Figure 5)
    angles = np.array([0.0, 0.3, 0.6, 0.9])
    points = np.array([[0.0, 0.0], [50.0, 5.0], [40.0, 8.0], [90.0, 20.0]])
    curve = floating_tangents(points[0], points, angles, np.array([0.0, 50.0, 60.0, 110.0]), min_length=2.0)
    assert np.all(curve.lengths >= 2.0 - 1e-12)
    t = np.exp(1j * angles)
    _, gates = lemma_tangents(points, angles)
    alpha = np.diff(gates) / (1j * (t[1:] - t[:-1]))
    assert np.any(alpha.real > 0)  # the paper's alpha changes sign here: a loop in its reconstruction


@pytest.mark.parametrize("seed", range(6))
def test_nonnegative_least_squares_agrees_with_scipy(seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(20, 8))
    b = rng.normal(size=20) - a @ rng.normal(size=8)
    ours = nonnegative_least_squares(a, b)
    reference, _ = nnls(a, b)
    assert np.all(ours >= 0.0)
    assert np.linalg.norm(a @ ours - b) == pytest.approx(np.linalg.norm(a @ reference - b), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("seed", range(40))
def test_warm_started_nonnegative_least_squares_agrees_with_lawson_hanson(seed, monkeypatch):
    from game.solver.fitting import reconstruct

    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(2, 16))
    a = rng.normal(size=(n + int(rng.integers(0, 12)), n))
    b = a @ rng.normal(size=n)  # about half the bounds bind
    warm = nonnegative_least_squares(a, b)
    monkeypatch.setattr(reconstruct, "WARM_ROUNDS", 0)
    cold = nonnegative_least_squares(a, b)
    assert np.all(warm >= 0.0)
    assert np.linalg.norm(a @ warm - b) == pytest.approx(np.linalg.norm(a @ cold - b), rel=1e-9, abs=1e-12)


def test_refinement_holds_a_parameter_that_its_bound_stops():
    n, log_min = 3, math.log(2.0)
    limit = refine_module.MAX_TURNING / 2.0
    # theta0, three curvatures, three log lengths: the first arc at its minimum length and
    # at its positive turning limit, the others free
    x = np.array([0.1, limit, 0.01, -0.02, log_min, math.log(50.0), math.log(40.0)])
    outward = np.array([1.0, -1.0, 1.0, 1.0, 1.0, 1.0, 1.0])  # descent would shrink and turn it further
    inward = -outward
    held = refine_module._held(x, outward, n, log_min)
    assert held.tolist() == [False, True, False, False, True, False, False]
    assert not refine_module._held(x, inward, n, log_min).any()


def test_lemma_tangents_interpolate_cocircular_gates_exactly():
    true = ArcCurve([10.0, 20.0], 0.3, [0.01, -0.02, 0.005, 0.03], [100.0, 80.0, 150.0, 90.0])
    start, gates = lemma_tangents(true.gate_points, true.gate_angles)
    assert np.allclose(np.stack((gates.real, gates.imag), -1), true.gate_points, atol=1e-9)
    curve = arcs_through(gates, true.gate_angles, true.total_length)
    assert np.allclose(curve.lengths, true.lengths, rtol=1e-9)


def test_lemma_tangents_cannot_carry_a_straight_piece_but_the_length_form_can():
    true = KNOWN["five arcs"]  # its fourth element is straight: d_3 = 0 in Lemma 5.1
    _, gates = lemma_tangents(true.gate_points, true.gate_angles)
    assert abs(gates[4] - gates[3]) < 1e-9  # the straight piece collapsed to a point
    ours = floating_tangents(true.origin, true.gate_points, true.gate_angles, true.gate_arclengths,
                             min_length=1.0)
    assert ours.lengths[3] == pytest.approx(60.0)


def _residual_with_fixed_feet(shape_x, z0, n, element, fraction, direction, foot):
    """Both sides' residuals with every curve point at a fixed fraction of its element and a fixed foot."""
    shape = refine_module._Shape(z0, shape_x, n)
    point, _, _ = shape.at(element, fraction * shape.lengths_flat[element])
    distance = ((point - foot[:-1]) * np.conj(direction)).real
    end = refine_module.TIP_WEIGHT * (shape.gates[0, -1] - foot[-1])
    return np.concatenate((distance, [end.real, end.imag]))


@pytest.mark.parametrize("seed", range(4))
def test_refinement_jacobian_matches_finite_differences(seed):
    rng = np.random.default_rng(seed)
    n = 2 + seed
    x = np.concatenate(([rng.uniform(-3, 3)], rng.normal(0.0, 0.03, n), np.log(rng.uniform(10.0, 80.0, n))))
    if seed == 3:
        x[1] = 0.0  # a straight element
    z0 = complex(*rng.normal(size=2))
    shape = refine_module._Shape(z0, x, n)
    targets = rng.uniform(-100, 100, (30, 2))
    stroke = refine_module.StrokeTargets(targets, None)
    sigma = np.sort(rng.uniform(0.0, shape.total[0, 0], 30))
    sigma[-3:] = shape.total[0, 0]  # feet held at the tip use the full distance
    element, u = shape.locate(sigma[None])
    point, tangent, _ = shape.at(element, u)
    sample_element, fraction = refine_module._samples(shape, stroke)
    sample_u = fraction * shape.lengths_flat[sample_element]
    sample_point, sample_tangent, _ = shape.at(sample_element, sample_u)
    r, rows = refine_module._residuals(shape, stroke, (sigma[None], element, u, point, tangent),
                                       (sample_element, sample_u, sample_point, sample_tangent))
    r, rows = r[0], refine_module._rows(rows)
    jac = refine_module.jacobian(shape, z0, *rows)
    element, u, point, _, direction = rows
    fraction = u / shape.lengths_flat[element]
    # the curve side's foot is the nearest stroke point, held fixed (the envelope theorem)
    weight = stroke.curve_weight
    sample_foot = point[30:] - stroke.nearest(point[None, 30:])[0]
    foot = np.concatenate((stroke.q, sample_foot, [stroke.tip]))
    assert np.allclose(r[30:-2], weight * np.abs(point[30:] - sample_foot))
    numeric = np.empty_like(jac)
    h = 1e-6
    for k in range(x.size):
        step = np.zeros_like(x)
        step[k] = h
        plus = _residual_with_fixed_feet(x + step, z0, n, element, fraction, direction, foot)
        minus = _residual_with_fixed_feet(x - step, z0, n, element, fraction, direction, foot)
        numeric[:, k] = (plus - minus) / (2 * h)
    assert np.allclose(jac, numeric, rtol=1e-6, atol=1e-6 * np.abs(jac).max())


@pytest.mark.parametrize("seed", range(3))
def test_refinement_second_derivative_matches_central_differences(seed):
    # the geodesic acceleration's r_vv against (r(x + e v) - 2 r(x) + r(x - e v)) / e^2, feet held
    rng = np.random.default_rng(10 + seed)
    n = 3 + seed
    x = np.concatenate(([rng.uniform(-3, 3)], rng.normal(0.0, 0.02, n), np.log(rng.uniform(40.0, 120.0, n))))
    z0 = complex(*rng.normal(size=2))
    shape = refine_module._Shape(z0, x, n)
    stroke = refine_module.StrokeTargets(rng.uniform(-100, 100, (30, 2)), None)
    sigma = np.sort(rng.uniform(0.0, shape.total[0, 0], 30))
    element, u = shape.locate(sigma[None])
    point, tangent, _ = shape.at(element, u)
    sample_element, fraction = refine_module._samples(shape, stroke)
    sample_u = fraction * shape.lengths_flat[sample_element]
    sample_point, sample_tangent, _ = shape.at(sample_element, sample_u)
    _, rows = refine_module._residuals(shape, stroke, (sigma[None], element, u, point, tangent),
                                       (sample_element, sample_u, sample_point, sample_tangent))
    rows = refine_module._rows(rows)
    jac = refine_module.jacobian(shape, z0, *rows)
    v = rng.normal(0.0, 1.0, x.size) * np.concatenate(([1e-3], 1e-5 * np.ones(n), 1e-3 * np.ones(n)))
    estimate = refine_module.second_derivative(shape, z0, x, v, rows, jac)
    element, u, point, _, direction = rows
    fraction = u / shape.lengths_flat[element]
    foot = np.concatenate((stroke.q, point[30:] - stroke.nearest(point[None, 30:])[0], [stroke.tip]))
    e = 0.5
    central = (_residual_with_fixed_feet(x + e * v, z0, n, element, fraction, direction, foot)
               - 2.0 * _residual_with_fixed_feet(x, z0, n, element, fraction, direction, foot)
               + _residual_with_fixed_feet(x - e * v, z0, n, element, fraction, direction, foot)) / e**2
    assert np.abs(central).max() > 1e-4  # a curved direction: the test can tell a wrong r_vv
    assert np.allclose(estimate, central, rtol=1e-3, atol=1e-3 * np.abs(central).max())


@pytest.mark.parametrize("curvature", [0.0, 1 / 80.0, -1 / 35.0])
def test_one_foot_point_step_lands_on_the_arc_exactly(curvature):
    # targets off one arc, on either side and inside its circle: one step from anywhere on the arc
    # (within the step limit, a 16th of the curve) reaches the nearest point of the circle, which
    # Newton's iteration only approaches
    rng = np.random.default_rng(3)
    length = 60.0
    x = np.array([0.3, curvature, math.log(length)])
    shape = refine_module._Shape(0j, x, 1)
    true = np.sort(rng.uniform(0.1, 0.9, 40) * length)
    element, u = shape.locate(true[None])
    point, tangent, _ = shape.at(element, u)
    q = (point + 1j * tangent * rng.uniform(-15.0, 15.0, 40))[0]
    start = np.clip(true + rng.uniform(-3.5, 3.5, 40), 0.0, length)[None]
    samples = (np.zeros((1, 1), dtype=np.intp), np.full((1, 1), 0.5))
    (sigma, *_), _ = refine_module._project(shape, q, start, 1, samples)
    assert np.allclose(sigma[0], true, rtol=0.0, atol=1e-9 * length)


def test_arc_moment_matches_the_series_module():
    from game.solver.special import psi

    turn = np.concatenate((np.linspace(-7, 7, 201), [1e-12, -1e-7, 0.4999, 0.5, 0.5001]))
    assert np.allclose(refine_module._moment(turn), psi(1j * turn, 1), rtol=1e-14, atol=1e-15)


def _crossings_by_loops(points):
    def side(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    count = 0
    for i in range(len(points) - 1):
        for j in range(i + 2, len(points) - 1):
            a, b, c, d = points[i], points[i + 1], points[j], points[j + 1]
            if side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0:
                count += 1
    return count


@pytest.mark.parametrize("seed", range(5))
def test_self_crossing_count_matches_the_pairwise_definition(seed):
    from game.solver.fitting.fit import count_self_crossings

    points = np.random.default_rng(seed).normal(size=(25, 2))
    assert count_self_crossings(points) == _crossings_by_loops(points)
    t = np.linspace(-0.1, 0.6, 200)  # through the centre twice, never at a sample
    figure_eight = np.stack((np.sin(2 * math.pi * t), np.sin(4 * math.pi * t)), axis=-1)
    assert count_self_crossings(figure_eight) == 1


def test_a_prepared_stroke_fits_exactly_like_its_raw_points():
    from game.solver.fitting.stroke import prepare_stroke

    points = np.round(KNOWN["five arcs"].sample(150))
    prepared = prepare_stroke(points)
    for n in (3, 9):
        assert fit_stroke(prepared, n).curve == fit_stroke(points, n).curve


def test_starts_ranked_in_one_batch_cost_what_each_costs_alone():
    rng = np.random.default_rng(5)
    true = KNOWN["eight arcs"]
    targets = true.sample(160) + rng.normal(0.0, 0.5, (160, 2))
    curves = [ArcCurve(true.origin, true.theta0 + rng.normal(0.0, 0.05),
                       true.curvatures * rng.uniform(0.8, 1.2, 8), true.lengths * rng.uniform(0.8, 1.2, 8))
              for _ in range(5)]
    batched = refine_module.objectives(curves, targets[::4], targets)
    alone = [refine_module.objectives([curve], targets[::4], targets)[0] for curve in curves]
    assert np.allclose(batched, alone, rtol=1e-12)


def test_the_fast_sampler_gives_the_curves_own_points():
    for curve in KNOWN.values():
        assert np.allclose(refine_module.sample_curve(curve, 101), curve.sample(101), rtol=0.0,
                           atol=1e-9 * curve.total_length)
