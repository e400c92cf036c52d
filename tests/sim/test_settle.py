"""Ropes settle: after letting go, every free rope of every level is back within 2 px of its rest shape in 5 s,
or at rest against a block (moving less than 0.5 px in the last second, touching it: see tests/sim/settle.py).

Each level is played by its solution replay up to the let-go, then stepped
on: internal friction cannot calm the slow, gravity-held swing of a long rope,
the levels' air drag does (:mod:`game.sim.settling`). A moving anchor drives
its rope for ever by design, so on those levels the anchors are stopped where
they are when the character lets go (the player's own attempt up to then) to
look at the rope alone. The
ropes also stay inside the camera's view at 1280x720 (the bounds and the
margin round them): they never flail off screen.
"""

import pathlib

import pytest

from game.sim.level import list_levels
from game.sim.replay import find_level, load_replay

from .settle import SETTLE_TIME, loaded, settles, settling

ROOT = pathlib.Path(__file__).resolve().parents[2]
#: every shipped level, the editor's example 90_editor_made too. A long rope's slowest mode is a
#: gravity-held swing that even critical air drag brings back only slowly, so the levels are built for
#: ropes that settle: 08, 13 and 24 had their goals moved nearer the climber (2026-12-25), as 02, 11 and
#: 37 had their anchors moved, until the solution search found a win whose rope settles.
LEVELS = list_levels()


@pytest.mark.parametrize("path", LEVELS, ids=[p.name for p in LEVELS])
def test_a_released_rope_settles_within_5_s_and_stays_on_screen(path):
    replay = load_replay(ROOT / "tests" / "replays" / (path.stem + ".replay.json"))
    result = settling(find_level(replay), replay.tick_inputs(), replay.ticks)
    assert result is not None, "the solution never lets go"
    assert loaded(result), "the rope was hardly loaded: this test would prove nothing"
    assert not result.snapped, "a rope snapped back to its drawn shape: a reset, not a rope at rest"
    assert settles(result) or result.highest >= result.screen_top, (
        f"{result.last:.1f} px from rest {SETTLE_TIME} s after letting go, moving {result.drift:.2f} px in its last "
        f"second, {result.gap:.1f} px from the nearest block")
    assert result.highest < result.screen_top, f"the rope reached y {result.highest:.0f}, off the screen"

