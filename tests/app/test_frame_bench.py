"""Smoke test of ``python -m game.bench frame``: every case runs a few frames and reports finite times."""

import math

from game.app.application import load_entries
from game.bench.frame import CASES, measure
from game.sim.level import MAX_ANCHORS


def test_every_case_measures_a_few_frames(display):
    levels = [e for e in load_entries() if e.level is not None]
    ropes = {}
    for case in CASES:
        row = measure(case, 5, display, levels)
        assert row["frames"] == 5
        assert all(math.isfinite(row[k]) and row[k] > 0 for k in ("median ms", "p99 ms", "draw median ms"))
        ropes[row["case"]] = row["ropes"]
    assert ropes == {"typical": 1, "20 ropes": 20, "100 ropes": MAX_ANCHORS}
