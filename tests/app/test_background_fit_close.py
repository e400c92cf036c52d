"""Quitting never waits on a stuck fit worker: close() stops it within seconds, and the interpreter exits."""

import os
import subprocess
import sys
import time
from pathlib import Path

from game.app.background_fit import JOIN_SECONDS, STOP_SECONDS, BackgroundFits

ROOT = Path(__file__).resolve().parents[2]

STUCK = """
import time
from game.app.background_fit import BackgroundFits

if __name__ == "__main__":
    fits = BackgroundFits()
    fits._pool.submit(time.sleep, 3600)
    deadline = time.monotonic() + 60
    while not fits._pool._processes and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)  # the worker is in its hour-long sleep
    fits.close()
    print("closed")
"""


def test_close_stops_a_worker_that_hangs():
    fits = BackgroundFits()
    assert fits.working
    fits._pool.submit(time.sleep, 3600)
    deadline = time.monotonic() + 60
    while not fits._pool._processes and time.monotonic() < deadline:
        time.sleep(0.05)
    (process,) = fits._pool._processes.values()
    time.sleep(1.0)
    assert process.is_alive()
    start = time.monotonic()
    fits.close()
    assert time.monotonic() - start < JOIN_SECONDS + 2 * STOP_SECONDS + 1.0
    assert not process.is_alive()
    assert not fits.working


def test_the_interpreter_exits_after_closing_a_stuck_worker(tmp_path):
    script = tmp_path / "stuck.py"
    script.write_text(STUCK)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=90)
    assert run.returncode == 0 and "closed" in run.stdout, run.stderr
