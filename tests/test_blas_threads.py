"""The game runs OpenBLAS on one thread unless the user asks for more (see ``game/__init__.py``)."""

import os
import subprocess
import sys

import pytest

SHOW = "import game, os; print(os.environ.get('OPENBLAS_NUM_THREADS'))"


@pytest.mark.parametrize(("given", "expected"), [(None, "1"), ("3", "3")])
def test_importing_the_game_sets_one_blas_thread_and_keeps_the_users_choice(given, expected):
    env = {key: value for key, value in os.environ.items() if key != "OPENBLAS_NUM_THREADS"}
    if given is not None:
        env["OPENBLAS_NUM_THREADS"] = given
    shown = subprocess.run([sys.executable, "-c", SHOW], env=env, capture_output=True, text=True, check=True)
    assert shown.stdout.strip() == expected
