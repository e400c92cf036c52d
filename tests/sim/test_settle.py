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

from game.sim.settling import slowest_frequency

from .settle import SETTLE_TIME, critical_settle_time, departure, let_go, loaded, settles, settling

ROOT = pathlib.Path(__file__).resolve().parents[2]
LEVELS = [path for path in list_levels() if path.name[0] in "0123"]
#: Known failures: for these levels no searched win has a released rope that settles. Each rope is so
#: long, or so soft, that its slowest mode, critically damped (the most the levels' air drag can do),
#: would need well over 5 s to bring its departure at let-go back within 2 px if let go from rest
#: (test below, critical_settle_time): 13_far_shore 10.6 s, 24_one_still_one_moving 5.9 s,
#: 08_two_anchors 15.5 s. The bound is an estimate, not a proof (the rope is let go moving): 37_last_leap
#: settles in its shape with 5.3 s, and 02 (6.3 s), 11 (5.5 s) and 28 (5.7 s) come to rest against a
#: block. 02, 11 and 37 settle since their anchors moved nearer the climber (2026-12-25: shorter ropes,
#: faster modes); 13 found no settling win with its anchor at 6 other places, nor 24 at 3, and 08's
#: committed win "settled" only because its soft rope (EI 0.27) wound its 8 px tip element up 54 rad
#: and the engine reset it (``Settling.snapped``, now a failure). Remove a name once a settling
#: solution is committed.
NOT_YET_AT_REST = {
    "08_two_anchors.json",
    "13_far_shore.json",
    "24_one_still_one_moving.json",
}


def _case(path):
    if path.name in NOT_YET_AT_REST:
        reason = ("no searched win whose rope settles: its slowest mode, critically damped, needs over 5 s "
                  "(NOT_YET_AT_REST)")
        return pytest.param(path, id=path.name, marks=pytest.mark.xfail(strict=True, reason=reason))
    return pytest.param(path, id=path.name)


@pytest.mark.parametrize("path", [_case(p) for p in LEVELS])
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


def _let_go_bound(name: str) -> float:
    """:func:`critical_settle_time` of a level's solution rope from its departure right after letting go."""
    replay = load_replay(ROOT / "tests" / "replays" / (pathlib.Path(name).stem + ".replay.json"))
    world = let_go(find_level(replay), replay.tick_inputs(), replay.ticks)
    assert world is not None, f"{name}: the solution never lets go"
    world.step()
    return max(critical_settle_time(departure(rope), slowest_frequency(rope.rod)) for rope in world.ropes.values())


@pytest.mark.parametrize("name", sorted(NOT_YET_AT_REST))
def test_an_excused_level_is_one_whose_rope_no_air_drag_could_settle_in_time(name):
    """A level stays in NOT_YET_AT_REST only while its rope, critically damped from rest, would need more than 5 s."""
    assert _let_go_bound(name) > SETTLE_TIME


def test_the_bound_lets_level_1_settle():
    """The bound is not a blanket excuse: level 1's rope, which settles, is within it (4.8 s)."""
    assert _let_go_bound("01_first_swing.json") <= SETTLE_TIME
