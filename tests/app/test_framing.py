"""The play camera follows a rope that flies past the level's bounds, and comes back when it is inside again."""

import math

import numpy as np
import pytest

from game.app import framing
from game.app.framing import Framing
from game.app.scenes.play import PlayScene
from game.sim.level import TICK
from game.sim.replay import solution_replays

BOUNDS = (0.0, 0.0, 1280.0, 720.0)


def test_ropes_inside_the_bounds_frame_the_bounds_alone():
    # near a side is not past it: the view does not move (the 20-rope bench's ropes swing 15 px from the sides)
    inside = np.array([[5.0, 100.0], [1275.0, 715.0]])
    assert Framing().follow(BOUNDS, inside, TICK) == Framing()
    assert Framing().rect(BOUNDS) == BOUNDS


def test_a_rope_above_the_top_is_framed_at_once_and_the_view_eases_back_after_a_while():
    out = Framing().follow(BOUNDS, np.array([[640.0, 800.0], [100.0, 300.0]]), TICK)
    step = framing.STEP
    assert out.growth == (0.0, 0.0, 0.0, math.ceil((80.0 + framing.PAD) / step) * step)
    assert out.rect(BOUNDS)[3] >= 800.0 + framing.PAD
    # hovering past the side within the same step moves nothing
    assert out.follow(BOUNDS, np.array([[640.0, 790.0]]), TICK).growth == out.growth
    # back inside: held for HOLD, then eased at RELAX, never inside what the ropes need
    inside = np.array([[640.0, 300.0]])
    held = out.follow(BOUNDS, inside, 0.9 * framing.HOLD)
    assert held.growth == out.growth
    eased = held.follow(BOUNDS, inside, 0.2)
    assert eased.growth[3] == pytest.approx(out.growth[3] - 0.2 * framing.RELAX)
    assert eased.follow(BOUNDS, inside, 100.0).growth == (0.0, 0.0, 0.0, 0.0)
    # out again: at once, and the calm starts over
    again = eased.follow(BOUNDS, np.array([[640.0, 800.0]]), TICK)
    assert again.growth == out.growth and again.calm == (0.0, 0.0, 0.0, 0.0)


def test_every_side_follows_and_none_grows_past_its_limit():
    far = np.array([[-5000.0, -5000.0], [9000.0, 9000.0]])
    grown = Framing().follow(BOUNDS, far, TICK)
    assert grown.growth == (1280.0 * framing.MAX_GROWTH, 720.0 * framing.MAX_GROWTH,
                            1280.0 * framing.MAX_GROWTH, 720.0 * framing.MAX_GROWTH)


def test_a_point_at_infinity_or_nan_asks_for_the_limit_or_nothing():
    limit = 720.0 * framing.MAX_GROWTH
    assert Framing().follow(BOUNDS, np.array([[640.0, np.inf]]), TICK).growth == (0.0, 0.0, 0.0, limit)
    assert Framing().follow(BOUNDS, np.array([[np.nan, np.nan]]), TICK) == Framing()


def _on_screen(scene) -> bool:
    width, height = scene.camera.screen_size
    for rope in scene.current.ropes:
        points = scene.camera.to_screen(rope.points)
        if not (np.all(points >= 0.0) and np.all(points[:, 0] <= width) and np.all(points[:, 1] <= height)):
            return False
    return True


def test_a_rope_past_the_top_of_a_well_stays_on_screen_while_the_level_plays(make_app):
    # 03_down_the_well's solution rope arches up to 731 px, above the bounds' top (720)
    app = make_app()
    index = next(i for i, entry in enumerate(app.levels) if entry.path.name == "03_down_the_well.json")
    scene = app.reset(PlayScene(app, index))
    replay = solution_replays(scene.entry.path.name)[0][0]
    scene.draft.discard()
    scene.restart(seed=replay.seed)
    inputs = replay.tick_inputs()
    highest = -np.inf
    for tick in range(replay.ticks):
        scene.step_with(inputs(tick))
        assert _on_screen(scene), f"tick {tick}: a rope left the screen"
        highest = max([highest] + [float(rope.points[:, 1].max()) for rope in scene.current.ropes])
    assert highest > scene.level.bounds[3], "the rope never passed the top: this test would prove nothing"
    x0, y0, x1, y1 = scene.camera.world_rect
    assert (x0, y0, x1) == scene.level.bounds[:3] and y1 > scene.level.bounds[3]


def test_a_retry_frames_the_bounds_again(make_app):
    app = make_app()
    scene = app.reset(PlayScene(app, 0))
    scene.set_framing(Framing((0.0, 0.0, 0.0, 40.0)))
    assert scene.camera.world_rect != scene.level.bounds
    scene.restart()
    assert scene.camera.world_rect == scene.level.bounds
