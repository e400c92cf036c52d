"""The ``fit`` subcommand: its JSON contract and every bad input as one line with exit status 2."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from game.solver import cli
from game.solver.curve import ArcCurve


@pytest.fixture
def fit_only(monkeypatch):
    """The dispatcher with only the fit subcommand, so these tests do not depend on the others."""
    monkeypatch.setattr(cli, "SUBCOMMANDS", {"fit": cli.SUBCOMMANDS["fit"]})


def _run(argv, capsys, stdin_text=None, monkeypatch=None):
    if stdin_text is not None:
        import io

        monkeypatch.setattr(sys, "stdin", io.StringIO(stdin_text))
    status = cli.main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def _stroke():
    t = np.linspace(0.0, math.pi, 60)
    return np.round(np.stack((100 + 80 * np.cos(t), 100 + 80 * np.sin(t)), axis=-1)).tolist()


def test_a_stroke_file_gives_one_json_curve(tmp_path, capsys, fit_only):
    path = tmp_path / "stroke.json"
    path.write_text(json.dumps({"points": _stroke(), "colour": "ignored"}))
    status, out, err = _run(["fit", str(path), "--arcs", "5"], capsys)
    assert status == 0 and err == ""
    result = json.loads(out)
    curve = ArcCurve.from_dict(result)
    assert curve.n_arcs == 5 == result["n_arcs"]
    assert result["origin"] == _stroke()[0]
    assert result["total_length"] == pytest.approx(curve.total_length)
    assert result["rms"] < 1.0 and result["suggested_min_arcs"] >= 1


def test_standard_input_is_read_for_a_dash(capsys, monkeypatch, fit_only):
    status, out, _ = _run(["fit", "-", "--arcs", "3"], capsys, json.dumps({"points": _stroke()}), monkeypatch)
    assert status == 0
    assert len(json.loads(out)["lengths"]) == 3


@pytest.mark.parametrize(
    "text, arcs, words",
    [
        ("this is not json", "3", "not valid JSON"),
        ('{"stroke": [[0, 0], [1, 1]]}', "3", 'no "points"'),
        ('{"points": []}', "3", "non-empty"),
        ('{"points": "abc"}', "3", "non-empty list"),
        ("[[0, 0], [1, 1]]", "3", "JSON object"),
        ('{"points": [[2, 2], [2, 2], [2, 2]]}', "1", "two distinct"),
        ('{"points": [[0, 0], [NaN, 1]]}', "3", "not a finite number"),
        ('{"points": [[0, 0], [Infinity, 1]]}', "3", "not a finite number"),
        ('{"points": [[0, 0], [1e999, 1]]}', "3", "not finite"),
        ('{"points": [[0, 0], [1, "x"]]}', "3", "point 1"),
        ('{"points": [[0, 0], [1, 2, 3]]}', "3", "point 1"),
        ('{"points": [[0, 0], [100, 0]]}', "0", "at least 1"),
        ('{"points": [[0, 0], [100, 0]]}', "-4", "at least 1"),
        ('{"points": [[0, 0], [100, 0]]}', "51", "more than this stroke can carry"),
        ('{"points": [[0, 0], [100, 0]]}', "two", "invalid int"),
    ],
)
def test_bad_input_is_one_line_and_status_2(text, arcs, words, tmp_path, capsys, fit_only):
    path = tmp_path / "stroke.json"
    path.write_text(text)
    status, out, err = _run(["fit", str(path), "--arcs", arcs], capsys)
    assert status == 2 and out == ""
    assert err.startswith("error: ") and err.count("\n") == 1
    assert words in err
    assert "Traceback" not in err


def test_missing_file_is_one_line(tmp_path, capsys, fit_only):
    status, _, err = _run(["fit", str(tmp_path / "nope.json"), "--arcs", "2"], capsys)
    assert status == 2 and "cannot read" in err and err.count("\n") == 1


def test_missing_arcs_option_is_one_line(tmp_path, capsys, fit_only):
    path = tmp_path / "stroke.json"
    path.write_text(json.dumps({"points": _stroke()}))
    status, _, err = _run(["fit", str(path)], capsys)
    assert status == 2 and "--arcs" in err and err.count("\n") == 1


def test_module_entry_point(tmp_path):
    pytest.importorskip("game.solver.cli_simulate", reason="the dispatcher loads every subcommand")
    path = tmp_path / "stroke.json"
    path.write_text(json.dumps({"points": _stroke()}))
    done = subprocess.run([sys.executable, "-m", "game.solver", "fit", str(path), "--arcs", "4"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert len(json.loads(done.stdout)["curvatures"]) == 4
    bad = subprocess.run([sys.executable, "-m", "game.solver", "fit", "-", "--arcs", "4"], input="nope",
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
