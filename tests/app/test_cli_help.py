"""`python -m game --help` is plain text with the play options; `python -m game.bench` names unknown benchmarks."""

import os
import subprocess
import sys
from pathlib import Path

from game.bench.__main__ import main as bench_main

ROOT = Path(__file__).resolve().parents[2]


def test_game_help_is_plain_text_with_the_play_options():
    env = dict(os.environ, PYTHONPATH=str(ROOT), SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    run = subprocess.run([sys.executable, "-m", "game", "--help"], capture_output=True, text=True, env=env,
                         timeout=120, cwd=ROOT)
    assert run.returncode == 0
    first = run.stdout.splitlines()[0]
    assert first.startswith("Springline") and "`" not in first and ":mod:" not in run.stdout
    for option in ("--level", "--title", "--fullscreen", "--size", "--mute"):
        assert option in run.stdout
    assert "edit" in run.stdout and "sandbox" in run.stdout


def test_an_unknown_benchmark_is_one_line_and_exit_2(capsys):
    assert bench_main(["nosuch"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "nosuch" in err and "editor" in err


def test_the_benchmark_list_still_prints(capsys):
    assert bench_main([]) == 0
    assert "editor" in capsys.readouterr().out


def test_the_editor_benchmark_runs_from_game_bench(display, tmp_path, capsys):
    from game.bench import editor

    assert editor.main(["--quick", "--out", str(tmp_path)]) == 0
    assert "autosave ms" in capsys.readouterr().out
