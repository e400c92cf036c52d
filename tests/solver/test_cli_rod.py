"""``python -m game.solver rod``: output keys and values, and the bad-input contract."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from game.solver import cli, rest_rod
from game.solver.curve import ArcCurve
from game.solver.statics.rod import Rod

CURVE = {"origin": [0.0, 0.0], "theta0": 0.4, "curvatures": [0.5, -1.0, 2.0], "lengths": [1.0, 1.0, 0.5]}
KEYS = {
    "origin", "theta0", "curvatures", "lengths", "ei", "rho_s", "gravity", "natural_curvatures",
    "ei_min_exact", "ei_min_paper", "hessian_min_eigenvalue", "tip_force", "stable", "bound", "margin",
    "rho_s_min", "rho_s_max", "rho_s_max_paper",
}


@pytest.fixture
def rod_only(monkeypatch):
    """The dispatcher with only the rod subcommand, whatever the siblings' state."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", {"rod": cli.SUBCOMMANDS["rod"]})


def run_rod(tmp_path, capsys, curve, *options):
    path = tmp_path / "curve.json"
    path.write_text(curve if isinstance(curve, str) else json.dumps(curve), encoding="utf-8")
    status = cli.main(["rod", str(path), *options])
    out, err = capsys.readouterr()
    return status, out, err


def test_prints_the_rod_with_its_thresholds(rod_only, tmp_path, capsys):
    fitted = {**CURVE, "frechet": 1.5, "n_arcs": 3}  # extra keys as fit may print them
    status, out, err = run_rod(tmp_path, capsys, fitted, "--rho-s", "1.2", "--gravity", "0", "-9.81")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert set(data) == KEYS
    want = rest_rod(ArcCurve.from_dict(CURVE), 1.2, [0.0, -9.81])
    assert data["ei"] == want.ei == 1.5 * data["ei_min_exact"]
    assert data["natural_curvatures"] == list(want.natural_curvatures)
    assert data["hessian_min_eigenvalue"] == want.hessian_min_eigenvalue > 0 and data["stable"] is True
    assert data["ei_min_exact"] <= data["ei_min_paper"]
    assert data["bound"] == "exact" and data["margin"] == 1.5
    assert data["rho_s_min"] == 0.0 and data["rho_s_max"] == pytest.approx(1.5 * 1.2, rel=1e-9)
    back = Rod.from_dict(data)
    assert back.ei == want.ei and np.array_equal(back.natural_curvatures, want.natural_curvatures)


def test_given_stiffness_bound_and_tip_force(rod_only, tmp_path, capsys):
    options = ["--rho-s", "1", "--gravity", "0", "-9", "--ei", "1", "--tip-force", "1", "-3"]
    status, out, _ = run_rod(tmp_path, capsys, CURVE, *options)
    data = json.loads(out)
    assert status == 0 and data["ei"] == 1.0 and data["margin"] is None and data["tip_force"] == [1.0, -3.0]
    assert data["stable"] is (data["ei_min_exact"] < 1.0)
    assert (data["hessian_min_eigenvalue"] > 0) is data["stable"]
    options = ["--rho-s", "1", "--gravity", "0", "-9", "--bound", "paper", "--margin", "2"]
    status, out, _ = run_rod(tmp_path, capsys, CURVE, *options)
    data = json.loads(out)
    assert data["ei"] == 2.0 * data["ei_min_paper"] and data["bound"] == "paper"


def test_unbounded_mass_is_null(rod_only, tmp_path, capsys):
    hanging = {"origin": [0, 0], "theta0": -math.pi / 2, "curvatures": [0.0, 0.0], "lengths": [1.0, 1.0]}
    status, out, _ = run_rod(tmp_path, capsys, hanging, "--rho-s", "1", "--gravity", "0", "-9.81")
    data = json.loads(out)
    assert status == 0 and data["rho_s_max"] is None and data["ei_min_exact"] == 0.0 and data["ei"] > 0


@pytest.mark.parametrize(
    "curve, options, message",
    [
        ({"origin": [0, 0], "theta0": 0.0, "curvatures": [1.0]}, [], "missing key(s): lengths"),
        ({**CURVE, "lengths": [1.0, 0.0, 1.0]}, [], "length must be > 0"),
        ({**CURVE, "curvatures": [], "lengths": []}, [], "at least one element"),
        ('{"origin": [0, 0], "theta0": NaN, "curvatures": [1], "lengths": [1]}', [], "NaN"),
        ("[1, 2]", [], "JSON object"),
        ("{", [], "not valid JSON"),
        (CURVE, ["--rho-s", "0"], "rho_s must be"),
        (CURVE, ["--rho-s", "-2"], "rho_s must be"),
        (CURVE, ["--rho-s", "nan"], "not a finite number"),
        (CURVE, ["--gravity", "0", "0"], "give ei"),
        (CURVE, ["--ei", "0"], "ei must be"),
        (CURVE, ["--ei", "1", "--margin", "2"], "not allowed"),
        (CURVE, ["--margin", "-1"], "margin must be"),
        (CURVE, ["--bound", "loose"], "invalid choice"),
        (CURVE, ["--tip-force", "1"], "expected 2"),
    ],
)
def test_bad_input_exits_2_with_one_line(rod_only, tmp_path, capsys, curve, options, message):
    defaults = {"--rho-s": ["1"], "--gravity": ["0", "-9.81"]}
    for flag, values in defaults.items():
        if flag not in options:
            options = [*options, flag, *values]
    status, out, err = run_rod(tmp_path, capsys, curve, *options)
    assert status == 2 and out == ""
    assert err.startswith("error: ") and err.count("\n") == 1 and message in err


def test_missing_file_is_one_line(rod_only, capsys):
    assert cli.main(["rod", "/nonexistent/curve.json", "--rho-s", "1", "--gravity", "0", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "cannot read" in err and err.count("\n") == 1


def test_module_entry_point_reads_stdin():
    result = subprocess.run(
        [sys.executable, "-m", "game.solver", "rod", "-", "--rho-s", "1", "--gravity", "0", "-9.81"],
        input=json.dumps(CURVE), capture_output=True, text=True, timeout=60,
    )
    assert result.returncode == 0, result.stderr
    assert set(json.loads(result.stdout)) == KEYS
