"""The rod's energy, gradient and Hessian: central finite differences, adaptive
quadrature (scipy, tests only), the node-frame levers, batching, JSON."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from game.solver.curve import ArcCurve
from game.solver.errors import SolverInputError
from .node_kinematics import node_frame
from game.solver.statics.rod import Rod


def random_rod(n, seed, *, loops=True, tip=True):
    """A rod with N elements: some straight, some turning by more than 2 pi."""
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(0.1, 1.5, n)
    curvatures = rng.normal(0.0, 2.0, n)
    curvatures[rng.random(n) < 0.2] = 0.0
    if loops:
        looped = rng.random(n) < 0.15
        turns = rng.choice([-1, 1], looped.sum()) * rng.uniform(2.2, 4.0, looped.sum()) * math.pi
        curvatures[looped] = turns / lengths[looped]
        if n >= 3:
            curvatures[1] = 2.5 * math.pi / lengths[1]
    curve = ArcCurve(rng.normal(0, 1, 2), rng.uniform(-math.pi, math.pi), curvatures, lengths)
    direction = rng.uniform(0, 2 * math.pi)
    gravity = 9.81 * np.array([math.cos(direction), math.sin(direction)])
    tip_force = rng.normal(0, 3, 2) if tip else np.zeros(2)
    return Rod(curve, rng.uniform(0.5, 5), rng.uniform(0.2, 2), gravity, rng.normal(0, 1, n), tip_force)


def test_random_rods_have_loops_and_straight_elements():
    rods = [random_rod(n, n) for n in range(1, 51)]
    turns = np.concatenate([np.abs(r.curve.curvatures * r.curve.lengths) for r in rods])
    assert (turns > 2 * math.pi).sum() > 20
    assert (turns == 0.0).sum() > 20


def _central(function, x, step):
    columns = []
    for j in range(x.size):
        plus, minus = x.copy(), x.copy()
        plus[j] += step
        minus[j] -= step
        columns.append((function(plus) - function(minus)) / (2 * step))
    return np.stack(columns, axis=-1)


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 13, 21, 34, 50])
def test_gradient_matches_central_differences_of_the_energy(n):
    rod = random_rod(n, 100 + n)
    kappa = rod.curve.curvatures.copy()
    step = 1e-5 / rod.curve.total_length
    fd = _central(rod.energy, kappa, step)
    got = rod.gradient(kappa)
    assert np.abs(got - fd).max() <= 1e-6 * np.abs(got).max()


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 13, 21, 34, 50])
def test_hessian_matches_central_differences_of_the_gradient(n):
    rod = random_rod(n, 200 + n)
    kappa = rod.curve.curvatures + 0.1
    step = 1e-5 / rod.curve.total_length
    fd = _central(rod.gradient, kappa, step)
    got = rod.hessian(kappa)
    assert np.array_equal(got, got.T)
    assert np.abs(got - fd).max() <= 1e-6 * np.abs(got).max()


@pytest.mark.parametrize("n", [1, 4, 9])
def test_hessian_matches_second_differences_of_the_energy(n):
    rod = random_rod(n, 300 + n)
    kappa = rod.curve.curvatures.copy()
    step = 2e-3 / rod.curve.total_length  # round-off eps E / step^2 against truncation
    energy = rod.energy
    eye = np.eye(n) * step
    fd = np.array(
        [
            [
                (energy(kappa + a + b) - energy(kappa + a - b) - energy(kappa - a + b) + energy(kappa - a - b))
                / (4 * step * step)
                for b in eye
            ]
            for a in eye
        ]
    )
    got = rod.hessian(kappa)
    assert np.abs(got - fd).max() <= 1e-6 * np.abs(got).max()


def _quad(function, curve, upper=None):
    """Adaptive quadrature over [0, upper] breaking at the gates."""
    upper = curve.total_length if upper is None else upper
    gates = [g for g in curve.gate_arclengths[1:-1] if g < upper]
    return quad(function, 0.0, upper, points=gates or None, limit=400, epsabs=1e-12, epsrel=1e-11)[0]


def _levers(curve, s):
    return np.clip(s - curve.gate_arclengths[:-1], 0.0, curve.lengths)


def quad_energy(rod, kappa):
    curve = ArcCurve(rod.curve.origin, rod.curve.theta0, kappa, rod.curve.lengths)
    g = rod.rho_s * rod.gravity
    gravity = -_quad(lambda s: g @ curve.points_at([s])[0], curve)
    elastic = 0.5 * rod.ei * np.sum(curve.lengths * (kappa - rod.natural_curvatures) ** 2)
    return elastic + gravity - rod.tip_force @ curve.tip


def quad_load_gradient(rod, kappa):
    """``-int a_i (rhoS (L - s) g + F) . n ds`` by adaptive quadrature."""
    curve = ArcCurve(rod.curve.origin, rod.curve.theta0, kappa, rod.curve.lengths)
    total = curve.total_length

    def integrand(s, i):
        theta = curve.angles_at([s])[0]
        normal = np.array([-math.sin(theta), math.cos(theta)])
        load = rod.rho_s * (total - s) * rod.gravity + rod.tip_force
        return -_levers(curve, s)[i] * (load @ normal)

    return np.array([_quad(lambda s: integrand(s, i), curve) for i in range(curve.n_arcs)])


def quad_load_hessian(rod, kappa):
    curve = ArcCurve(rod.curve.origin, rod.curve.theta0, kappa, rod.curve.lengths)
    total = curve.total_length

    def integrand(s, i, j):
        theta = curve.angles_at([s])[0]
        tangent = np.array([math.cos(theta), math.sin(theta)])
        load = rod.rho_s * (total - s) * rod.gravity + rod.tip_force
        a = _levers(curve, s)
        return a[i] * a[j] * (load @ tangent)

    n = curve.n_arcs
    return np.array([[_quad(lambda s: integrand(s, i, j), curve) for j in range(n)] for i in range(n)])


@pytest.mark.parametrize("n", [1, 3, 6])
def test_energy_gradient_hessian_match_adaptive_quadrature(n):
    rod = random_rod(n, 400 + n)
    kappa = rod.curve.curvatures
    scale = rod.rho_s * 9.81 * rod.curve.total_length**2 + np.abs(rod.tip_force).sum() * rod.curve.total_length
    assert abs(rod.energy(kappa) - quad_energy(rod, kappa)) <= 1e-12 * scale * rod.curve.total_length + 1e-12 * abs(
        rod.energy(kappa)
    )
    elastic = rod.ei * rod.curve.lengths * (kappa - rod.natural_curvatures)
    assert np.abs(rod.gradient(kappa) - elastic - quad_load_gradient(rod, kappa)).max() <= 1e-11 * scale
    load_part = rod.hessian(kappa) - rod.ei * np.diag(rod.curve.lengths)
    assert np.abs(load_part - quad_load_hessian(rod, kappa)).max() <= 1e-11 * scale


@pytest.mark.parametrize("n", [1, 7, 30])
def test_gradient_and_hessian_match_the_node_frame_levers(n):
    rod = random_rod(n, 500 + n)
    kappa = rod.curve.curvatures
    curve = rod.curve
    frame = node_frame(curve.origin[None], [curve.theta0], kappa[None], curve.lengths[None])
    w = frame.weight[0].ravel()
    lever = frame.lever[0].reshape(-1, n)
    tangent = frame.tangent[0].ravel()
    load = rod.rho_s * (curve.total_length - frame.s[0].ravel()) * complex(*rod.gravity) + complex(*rod.tip_force)
    along = np.real(np.conj(load) * tangent)
    across = np.real(np.conj(load) * 1j * tangent)
    gradient = rod.ei * curve.lengths * (kappa - rod.natural_curvatures) - lever.T @ (w * across)
    hessian = rod.ei * np.diag(curve.lengths) + np.einsum("n,ni,nj->ij", w * along, lever, lever)
    scale = np.abs(hessian).max()
    assert np.abs(rod.gradient(kappa) - gradient).max() <= 1e-13 * max(scale, np.abs(gradient).max())
    assert np.abs(rod.hessian(kappa) - hessian).max() <= 1e-13 * scale
    # the tip Jacobian is J(L) = int a n ds, the tip load's gradient -F . J(L)
    tip_only = Rod(curve, 1.0, 1.0, [0.0, 0.0], kappa, rod.tip_force)
    want = -np.real(np.conj(complex(*rod.tip_force)) * frame.tip_jacobian[0])
    assert np.allclose(tip_only.gradient(kappa), want, rtol=0, atol=1e-13 * max(1.0, np.abs(want).max()))


def test_hessian_split_and_independence_from_natural_curvatures():
    rod = random_rod(9, 600)
    kappa = rod.curve.curvatures - 0.3
    d, s, t = rod.hessian_parts(kappa)
    assert np.array_equal(d, np.diag(rod.curve.lengths))
    assert np.allclose(rod.ei * d + rod.rho_s * s + t, rod.hessian(kappa), rtol=0, atol=1e-12 * np.abs(s).max())
    other = Rod(rod.curve, rod.ei, rod.rho_s, rod.gravity, rod.natural_curvatures + 5.0, rod.tip_force)
    assert np.array_equal(other.hessian(kappa), rod.hessian(kappa))
    unloaded = Rod(rod.curve, rod.ei, rod.rho_s, rod.gravity, rod.natural_curvatures)
    assert not np.any(unloaded.hessian_parts(kappa)[2])


def test_batched_curvatures_equal_single_evaluations():
    rod = random_rod(6, 700)
    rng = np.random.default_rng(1)
    batch = rod.curve.curvatures + rng.normal(0, 0.5, (4, 6))
    energies, gradients, hessians = rod.energy(batch), rod.gradient(batch), rod.hessian(batch)
    assert energies.shape == (4,) and gradients.shape == (4, 6) and hessians.shape == (4, 6, 6)
    for b in range(4):
        assert np.isclose(energies[b], rod.energy(batch[b]), rtol=1e-15, atol=0)
        assert np.allclose(gradients[b], rod.gradient(batch[b]), rtol=1e-14, atol=1e-14)
        assert np.allclose(hessians[b], rod.hessian(batch[b]), rtol=1e-14, atol=1e-14)


def test_energy_of_a_straight_horizontal_rod_is_its_weight_times_the_mid_height():
    curve = ArcCurve([0.0, 2.0], 0.0, [0.0, 0.0], [1.0, 3.0])
    rod = Rod(curve, 2.0, 0.5, [0.0, -10.0], [0.1, -0.2], [0.0, -4.0])
    elastic = 0.5 * 2.0 * (1.0 * 0.1**2 + 3.0 * 0.2**2)
    assert rod.energy(curve.curvatures) == pytest.approx(elastic + 0.5 * 10.0 * 4.0 * 2.0 + 4.0 * 2.0, rel=1e-15)


def test_json_round_trip_and_keys():
    rod = random_rod(5, 800)
    data = json.loads(json.dumps(rod.to_dict()))
    assert set(data) == {
        "origin", "theta0", "curvatures", "lengths", "ei", "rho_s", "gravity",
        "natural_curvatures", "tip_force", "ei_min_exact", "ei_min_paper",
    }
    back = Rod.from_dict(data)
    assert back.curve == rod.curve
    for name in ("ei", "rho_s", "ei_min_exact", "ei_min_paper"):
        assert getattr(back, name) == getattr(rod, name)
    for name in ("gravity", "natural_curvatures", "tip_force"):
        assert np.array_equal(getattr(back, name), getattr(rod, name))
    del data["tip_force"]
    assert not np.any(Rod.from_dict(data).tip_force)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"ei": 0.0}, "ei must be"),
        ({"rho_s": -1.0}, "rho_s must be"),
        ({"gravity": [1.0]}, "gravity must hold 2"),
        ({"natural_curvatures": [0.0]}, "natural_curvatures must hold"),
        ({"ei_min_exact": -1.0}, "ei_min_exact"),
        ({"lengths": [1.0, 0.0, 1.0, 1.0, 1.0]}, "length"),
        ({"ei": "stiff"}, "ei must be a number"),
    ],
)
def test_bad_rod_data_raises_one_line_errors(change, message):
    data = {**random_rod(5, 900).to_dict(), **change}
    with pytest.raises(SolverInputError, match=message) as error:
        Rod.from_dict(data)
    assert "\n" not in str(error.value)


def test_missing_keys_are_named():
    data = random_rod(2, 901).to_dict()
    del data["rho_s"], data["natural_curvatures"]
    with pytest.raises(SolverInputError, match="rho_s, natural_curvatures"):
        Rod.from_dict(data)
    with pytest.raises(SolverInputError, match="JSON object"):
        Rod.from_dict([1, 2])


def test_thresholds_not_given_are_computed_from_the_loads():
    from game.solver.statics import rest_rod

    rod = random_rod(7, 903)
    rested = rest_rod(rod.curve, rod.rho_s, rod.gravity, ei=rod.ei, tip_force=rod.tip_force)
    assert rested.ei_min_exact > 0.0
    assert rod.ei_min_exact == rested.ei_min_exact and rod.ei_min_paper == rested.ei_min_paper
    data = rested.to_dict()
    del data["ei_min_exact"], data["ei_min_paper"]
    back = Rod.from_dict(data)
    assert back.ei_min_exact == rested.ei_min_exact and back.stable is rested.stable


def test_wrong_curvature_count_is_rejected():
    rod = random_rod(3, 902)
    with pytest.raises(SolverInputError, match="3 curvatures"):
        rod.energy(np.zeros(4))
