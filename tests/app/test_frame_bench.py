"""Smoke test of ``python -m game.bench frame``: both cases run a few frames and report finite times."""

import math

from game.app.application import load_entries
from game.bench.frame import CASES, measure


def test_both_cases_measure_a_few_frames(display):
    levels = [e for e in load_entries() if e.level is not None]
    for case in CASES:
        row = measure(case, 5, display, levels)
        assert row["frames"] == 5
        assert all(math.isfinite(row[k]) and row[k] > 0 for k in ("median ms", "p99 ms", "draw median ms"))
    assert row["case"] == "20 ropes" and row["ropes"] == 20
