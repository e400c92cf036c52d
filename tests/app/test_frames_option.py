"""``python -m game play --frames N``: runs N frames and exits 0 (the installed wheel's smoke test in CI)."""

import os
import subprocess
import sys


def _play(tmp_path, *args):
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", SPRINGLINE_DATA_DIR=str(tmp_path))
    return subprocess.run([sys.executable, "-m", "game", "play", *args], capture_output=True, text=True, env=env,
                          timeout=120)


def test_the_game_runs_n_frames_and_exits_0(tmp_path):
    done = _play(tmp_path, "--frames", "30", "--mute")
    assert done.returncode == 0 and done.stderr == "", done.stderr


def test_a_frame_count_below_one_is_one_line(tmp_path):
    done = _play(tmp_path, "--frames", "0")
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "--frames" in done.stderr, done.stderr
