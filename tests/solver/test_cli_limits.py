"""The solver's command line at its limits: N at most 64, about a minute of work, extreme values in one line."""

import json
import math

import pytest

from game.solver import cli
from game.solver.cli_simulate import MAX_OUTPUT, MAX_WORK
from game.solver.limits import MAX_ARCS

CURVE = {"origin": [0.0, 0.0], "theta0": -0.3, "curvatures": [0.01, -0.02, 0.01], "lengths": [100.0, 100.0, 100.0]}
STROKE = {"points": [[x, 20.0 * math.sin(x / 30.0)] for x in range(0, 300, 3)]}
GRAVITY = ["--gravity", "0", "-900"]


def _main(capsys, *argv):
    status = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def _one_line_error(status, out, err, words):
    assert status == 2 and out == ""
    assert err.startswith("error: ") and err.count("\n") == 1 and "Warning" not in err, err
    assert words in err, err


def _write(tmp_path, name, document):
    path = tmp_path / name
    path.write_text(json.dumps(document))
    return path


def _rod(tmp_path, capsys, curve=CURVE):
    status, out, err = _main(capsys, "rod", _write(tmp_path, "curve.json", curve), "--rho-s", "0.01", *GRAVITY)
    assert status == 0, err
    return _write(tmp_path, "rod.json", json.loads(out))


def test_fit_takes_at_most_64_arcs(tmp_path, capsys):
    stroke = _write(tmp_path, "stroke.json", STROKE)
    _one_line_error(*_main(capsys, "fit", stroke, "--arcs", MAX_ARCS + 1), f"at most {MAX_ARCS}")
    _one_line_error(*_main(capsys, "fit", stroke, "--arcs", "9" * 400), f"at most {MAX_ARCS}")


def test_rod_and_simulate_take_at_most_64_arcs(tmp_path, capsys):
    n = MAX_ARCS + 1
    curve = {"origin": [0.0, 0.0], "theta0": -0.3, "curvatures": [0.0] * n, "lengths": [1.0] * n}
    _one_line_error(*_main(capsys, "rod", _write(tmp_path, "c.json", curve), "--rho-s", "1", *GRAVITY),
                    f"{n} arcs is more than the {MAX_ARCS}")
    rod = json.loads(_rod(tmp_path, capsys).read_text())
    rod.update(curvatures=[0.0] * n, lengths=[1.0] * n, natural_curvatures=[0.0] * n)
    _one_line_error(*_main(capsys, "simulate", _write(tmp_path, "r.json", rod), "--dt", "0.01", "--duration", "1"),
                    f"{n} arcs is more than the {MAX_ARCS}")


def test_simulate_refuses_more_than_about_a_minute_of_work(tmp_path, capsys):
    rod = _rod(tmp_path, capsys)
    steps = MAX_WORK * 1.01
    _one_line_error(*_main(capsys, "simulate", rod, "--dt", "1e-6", "--duration", steps * 1e-6, "--every", "1000"),
                    "about a minute of work")
    kept = MAX_OUTPUT / (3 + 4) * 1.01
    _one_line_error(*_main(capsys, "simulate", rod, "--dt", "1e-3", "--duration", kept * 1e-3), "larger --every")


def test_negative_numbers_in_any_notation_are_option_values(tmp_path, capsys):
    curve = _write(tmp_path, "curve.json", CURVE)
    for gravity in (["0", "-9e2"], ["-1E-3", "-900"], ["-.5", "-9.0e+02"]):
        status, out, err = _main(capsys, "rod", curve, "--rho-s", "0.01", "--gravity", *gravity)
        assert status == 0 and err == "", err
        assert json.loads(out)["gravity"] == [float(g) for g in gravity]


@pytest.mark.parametrize("value", ["-inf", "-nan", "-1e999"])
def test_non_finite_negative_values_are_named(tmp_path, capsys, value):
    curve = _write(tmp_path, "curve.json", CURVE)
    _one_line_error(*_main(capsys, "rod", curve, "--rho-s", "0.01", "--gravity", "0", value), "not a finite number")


@pytest.mark.parametrize(
    "options, curve",
    [
        (["--rho-s", "1e300", *GRAVITY], CURVE),
        (["--rho-s", "0.01", *GRAVITY, "--ei", "1e-300"], CURVE),
        (["--rho-s", "0.01", *GRAVITY, "--margin", "1e300"], CURVE),
        (["--rho-s", "0.01", *GRAVITY], {**CURVE, "lengths": [1e300, 100.0, 100.0]}),
    ],
)
def test_extreme_values_give_one_line_and_no_warnings(tmp_path, capsys, options, curve):
    status, out, err = _main(capsys, "rod", _write(tmp_path, "curve.json", curve), *options)
    _one_line_error(status, out, err, "too extreme")


def test_an_extreme_stroke_gives_one_line_and_no_warnings(tmp_path, capsys):
    stroke = _write(tmp_path, "stroke.json", {"points": [[0, 0], [1e300, 1], [2e300, 5]]})
    _one_line_error(*_main(capsys, "fit", stroke, "--arcs", "2"), "too extreme")
