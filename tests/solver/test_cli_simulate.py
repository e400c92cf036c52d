"""``python -m game.solver simulate``: output contract, bad input, and the
paper's Figure 6 (pull, let go, damped: back home only when stable)."""

import contextlib
import io
import json
import subprocess
import sys

import numpy as np
import pytest

from game.solver.cli import main
from game.solver.statics.rod import Rod

TAIL = {"origin": [0.0, 0.0], "theta0": 0.3, "curvatures": [0.02, 0.015], "lengths": [60.0, 60.0]}


def _cli(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main([str(a) for a in args])
    return status, out.getvalue(), err.getvalue()


def _json(*args):
    status, out, err = _cli(*args)
    assert status == 0, err
    return json.loads(out)


@pytest.fixture(scope="module")
def rods(tmp_path_factory):
    """The N = 2 tail of Figure 6, as ``rod`` prints it: stable (1.5 x threshold) and not (0.6 x)."""
    folder = tmp_path_factory.mktemp("rods")
    curve = folder / "tail.json"
    curve.write_text(json.dumps(TAIL))
    stable = _json("rod", curve, "--rho-s", 0.01, "--gravity", 0, -981)
    unstable = _json("rod", curve, "--rho-s", 0.01, "--gravity", 0, -981, "--ei", 0.6 * stable["ei_min_exact"])
    paths = {}
    for name, data in (("stable", stable), ("unstable", unstable)):
        paths[name] = folder / f"{name}.json"
        paths[name].write_text(json.dumps(data))
    return paths


PULL = ("--tip-force", 800, 0, "--force-duration", 0.5, "--damping", 0.01, "--drag", 0.02)


@pytest.mark.parametrize("integrator", ["implicit-euler", "midpoint"])
def test_a_stable_rod_pulled_and_let_go_comes_back_to_its_drawn_shape(rods, integrator):
    out = _json("simulate", rods["stable"], "--dt", 1 / 120, "--duration", 10, *PULL, "--integrator", integrator, "--every", 60)
    tip = np.array(out["tip"])
    length = sum(TAIL["lengths"])
    away = np.linalg.norm(tip - tip[0], axis=1) / length
    assert away[1:3].max() > 0.3  # the pull moved it a lot
    assert away[-1] < 1e-3
    assert np.allclose(out["curvatures"][-1], TAIL["curvatures"], rtol=1e-3)


def test_below_the_threshold_the_same_pull_leaves_it_in_another_shape(rods):
    """Figure 6: the drawn shape of the soft rod is a saddle of the energy; it settles in a minimum elsewhere."""
    out = _json("simulate", rods["unstable"], "--dt", 1 / 120, "--duration", 10, *PULL, "--every", 60)
    tip = np.array(out["tip"])
    length = sum(TAIL["lengths"])
    assert np.linalg.norm(tip[-1] - tip[0]) > 0.5 * length
    assert np.linalg.norm(tip[-1] - tip[-2]) < 1e-4 * length  # settled
    rod = Rod.from_dict(json.loads(rods["unstable"].read_text()))
    final = np.array(out["curvatures"][-1])
    assert np.linalg.eigvalsh(rod.hessian(np.array(TAIL["curvatures"])))[0] < 0  # a saddle
    assert np.linalg.eigvalsh(rod.hessian(final))[0] > 0  # a minimum
    assert rod.energy(final) < rod.energy(np.array(TAIL["curvatures"]))
    # left alone, without the pull, the saddle holds exactly
    still = _json("simulate", rods["unstable"], "--dt", 1 / 120, "--duration", 2, "--every", 240)
    assert np.allclose(still["curvatures"][-1], TAIL["curvatures"], rtol=1e-12)


def test_output_contract(rods):
    out = _json("simulate", rods["stable"], "--dt", 0.01, "--duration", 0.1, "--every", 3, "--integrator", "midpoint")
    assert out["t"] == pytest.approx([0.0, 0.03, 0.06, 0.09])
    assert len(out["curvatures"]) == len(out["tip"]) == len(out["energy"]) == 4
    assert all(len(k) == 2 for k in out["curvatures"]) and all(len(p) == 2 for p in out["tip"])
    assert out["integrator"] == "midpoint" and out["order"] == 2 and out["steps"] == 10 and out["converged"]
    # at rest, undamped: nothing moves, the energy is constant
    assert np.allclose(out["curvatures"], TAIL["curvatures"], rtol=1e-12)
    assert np.ptp(out["energy"]) <= 1e-12 * abs(out["energy"][0])


def test_start_curvatures_and_energy_of_a_free_swing(rods):
    out = _json(
        "simulate", rods["stable"], "--dt", 1 / 240, "--duration", 1, "--integrator", "midpoint",
        "--start-curvatures", 0.021, 0.014,
    )
    assert out["curvatures"][0] == [0.021, 0.014]
    energy = np.array(out["energy"])
    rest = _json("simulate", rods["stable"], "--dt", 1, "--duration", 0)["energy"][0]
    assert np.ptp(energy) < 1e-3 * (energy[0] - rest)
    assert np.ptp(np.array(out["curvatures"])[:, 0]) > 1e-4


def test_the_tip_force_acts_only_for_its_duration(rods):
    pulled = _json("simulate", rods["stable"], "--dt", 0.01, "--duration", 0.1, "--tip-force", 500, 0, "--force-duration", 0.03)
    held = _json("simulate", rods["stable"], "--dt", 0.01, "--duration", 0.1, "--tip-force", 500, 0)
    # the force acts over the steps starting at 0, 0.01, 0.02: the runs part after that
    assert np.allclose(pulled["curvatures"][:4], held["curvatures"][:4], rtol=0, atol=0)
    assert not np.allclose(pulled["curvatures"][5], held["curvatures"][5], rtol=1e-9)
    # energy is not conserved under an external force: the pull works on the rod
    assert pulled["energy"][3] > pulled["energy"][0]


@pytest.mark.parametrize(
    "extra, message",
    [
        (("--dt", 0, "--duration", 1), "--dt must be > 0"),
        (("--dt", -0.1, "--duration", 1), "--dt must be > 0"),
        (("--dt", 0.1, "--duration", -1), "--duration must be >= 0"),
        (("--dt", 0.1, "--duration", 1, "--every", 0), "--every must be >= 1"),
        (("--dt", 0.1, "--duration", 1, "--damping", -1), "--damping and --drag"),
        (("--dt", 0.1, "--duration", 1, "--force-duration", 0.5), "--force-duration needs --tip-force"),
        (("--dt", 0.1, "--duration", 1, "--start-curvatures", 1, 2, 3), "needs 2 numbers"),
        (("--dt", 1e-9, "--duration", 100), "more than"),
        (("--dt", 0.1, "--duration", "nan"), "not a finite number"),
        (("--dt", 0.1, "--duration", 1, "--integrator", "rk4"), "invalid choice"),
        (("--duration", 1), "required"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(rods, extra, message):
    status, out, err = _cli("simulate", rods["stable"], *extra)
    assert status == 2 and out == ""
    assert err.startswith("error: ") and err.count("\n") == 1 and message in err


def test_bad_rod_files(tmp_path):
    broken = tmp_path / "broken.json"
    broken.write_text('{"origin": [0, 0]}')
    for path in (broken, tmp_path / "missing.json"):
        status, _, err = _cli("simulate", path, "--dt", 0.1, "--duration", 1)
        assert status == 2 and err.count("\n") == 1


def test_runs_as_a_module_with_stdin(rods):
    text = rods["stable"].read_text()
    done = subprocess.run(
        [sys.executable, "-m", "game.solver", "simulate", "-", "--dt", "0.05", "--duration", "0.1"],
        input=text, capture_output=True, text=True, check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["t"] == pytest.approx([0.0, 0.05, 0.1])
