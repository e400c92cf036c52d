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
    # the typical case's rope comes once the app's worker has fitted its stroke: in 5 frames or not
    assert ropes["20 ropes"] == 20 and ropes["100 ropes"] == MAX_ANCHORS
