"""Ropes settle: after letting go, every free rope of every level is back within 2 px of its rest shape in 5 s,
or at rest against a block (moving less than 0.5 px in the last second, touching it: see tests/sim/settle.py).

Each level is played by its solution replay up to the let-go, then stepped
on: internal friction cannot calm the slow, gravity-held swing of a long rope,
the levels' air drag does (:mod:`game.sim.settling`). A moving anchor drives
its rope for ever by design, so on those levels the anchors are stopped (the
same level without motion, the same input) to look at the rope alone. The
ropes also stay inside the camera's view at 1280x720 (the bounds and the
margin round them): they never flail off screen.
"""

import pathlib

import pytest

from game.sim.level import list_levels
from game.sim.replay import find_level, load_replay

from .settle import SETTLE_TIME, SETTLED, settles, settling

ROOT = pathlib.Path(__file__).resolve().parents[2]
LEVELS = [path for path in list_levels() if path.name[0] in "0123"]
#: Known failures (2026-12-17): for these levels the search (``python tests/replays/find_solutions.py
#: levels/NAME.json``, 400 candidates) found no win whose released rope settles, on the shipped rope
#: (margin 60, damping 0.2) nor on SOFT_ROPE (margin 20, damping 0.1: 13 and 24 searched on it with the
#: tapered capsule, 02, 11 and 37 the session before, without it); their committed wins are on the
#: shipped rope (``--unsettled``). Each rope drapes over a block (mostly the climber's ledge) and its
#: free end swings on: 13_far_shore's moves 10 px in the second before 5 s, 0.3 px at 10 s. The wider
#: search (``--wide``, 450 more candidates) found none for 02, 13, 24 and 37 either (2026-12-17).
#: Remove a name once a settling solution is committed.
NOT_YET_AT_REST = {
    "02_mind_the_gap.json", "11_high_arch.json", "13_far_shore.json",
    "24_one_still_one_moving.json", "37_last_leap.json",
}


def _case(path):
    if path.name in NOT_YET_AT_REST:
        reason = "no searched win whose rope settles: it drapes over a block and swings on past 5 s (NOT_YET_AT_REST)"
        return pytest.param(path, id=path.name, marks=pytest.mark.xfail(strict=True, reason=reason))
    return pytest.param(path, id=path.name)


@pytest.mark.parametrize("path", [_case(p) for p in LEVELS])
def test_a_released_rope_settles_within_5_s_and_stays_on_screen(path):
    replay = load_replay(ROOT / "tests" / "replays" / (path.stem + ".replay.json"))
    result = settling(find_level(replay), replay.tick_inputs(), replay.ticks)
    assert result is not None, "the solution never lets go"
    assert result.first > 5 * SETTLED, "the rope was hardly loaded: this test would prove nothing"
    assert settles(result) or result.highest >= result.screen_top, (
        f"{result.last:.1f} px from rest {SETTLE_TIME} s after letting go, moving {result.drift:.2f} px in its last "
        f"second, {result.gap:.1f} px from the nearest block")
    assert result.highest < result.screen_top, f"the rope reached y {result.highest:.0f}, off the screen"
