"""The rope-jump phase machine and the character's feet, without ropes."""

import math

from game.sim.input import TickInput
from game.sim.rules import REST_TICKS, Rules
from game.sim.world import World

from .helpers import make_level

LEFT = TickInput(held=frozenset({"left"}))
RIGHT = TickInput(held=frozenset({"right"}))
ACTION = TickInput(pressed=frozenset({"action"}))


def test_action_presses_walk_through_the_phases():
    rules = Rules(make_level())
    assert rules.may_draw and rules.grip and rules.holding
    assert [e.kind for e in rules.on_action(3)] == ["released"]
    assert rules.phase == "pulled" and not rules.grip and rules.holding and not rules.may_draw
    assert [e.kind for e in rules.on_action(4)] == ["let_go"]
    assert rules.phase == "flying" and not rules.holding
    assert rules.on_action(5) == []


def test_goal_wins_and_leaving_the_bounds_loses():
    level = make_level()
    rules = Rules(level)
    assert [e.kind for e in rules.check(1, (200.0, 200.0), 50.0)] == ["won"]
    assert rules.finished and rules.check(2, (-5.0, 0.0), 0.0) == []
    rules = Rules(level)
    events = rules.check(7, (640.0, -1.0), 300.0)
    assert [(e.kind, e.tick, e.detail) for e in events] == [("lost", 7, "fell off the bottom of the level")]


def test_coming_to_rest_short_of_the_goal_loses_only_after_letting_go():
    rules = Rules(make_level())
    for tick in range(2 * REST_TICKS):
        assert rules.check(tick, (640.0, 300.0), 0.0) == []
    rules.on_action(0)
    rules.on_action(0)
    kinds = [e.kind for tick in range(REST_TICKS) for e in rules.check(tick, (640.0, 300.0), 0.0)]
    assert kinds == ["lost"]


def test_the_feet_walk_at_the_walking_speed_and_stop():
    world = World(make_level())
    for _ in range(60):
        world.step(LEFT)
    speed = world.level.character.walk_speed
    assert abs(world.character.velocity.x + speed) < 0.05 * speed
    x = world.character.position.x
    for _ in range(30):
        world.step()
    assert abs(world.character.velocity.x) < 1e-6
    assert world.character.position.x < x + 1.0 and math.isclose(world.character.position.y, 191.0, abs_tol=0.5)


def test_without_grip_the_feet_do_nothing():
    world = World(make_level())
    world.step(ACTION)
    for _ in range(30):
        world.step(LEFT)
    assert abs(world.character.velocity.x) < 1e-9


def test_retry_rebuilds_the_level_and_keeps_counting_ticks():
    level = make_level()
    world = World(level)
    for _ in range(20):
        world.step(LEFT)
    world.step(ACTION)
    events = world.step(TickInput(pressed=frozenset({"retry"})))
    assert events[0].kind == "retry"
    assert world.tick == 22 and world.attempt == 1 and world.attempt_tick == 1 and world.phase == "standing"
    fresh = World(level)
    fresh.step()
    assert tuple(world.character.position) == tuple(fresh.character.position)


def test_walking_off_the_block_falls_out_and_loses():
    world = World(make_level())
    kinds = []
    for _ in range(600):
        kinds += [e.kind for e in world.step(RIGHT)]
        if world.outcome != "unfinished":
            break
    assert world.outcome == "lost" and kinds[-1] == "lost"


def _teaching_level(cue):
    import dataclasses

    from game.sim.level import Teaching

    return dataclasses.replace(make_level(), teaching=Teaching(release_cue=cue))


def test_a_loss_names_a_let_go_against_the_cue_and_by_how_much():
    from game.sim.rules import TICK

    for let_go, word in ((30, "early"), (90, "late")):
        rules = Rules(_teaching_level(1.0))
        rules.on_action(0)
        rules.on_action(let_go)
        events = rules.check(let_go + 1, (640.0, -5.0), 100.0)
        gap = abs(let_go * TICK - 1.0)
        assert events[0].detail == f"fell off the bottom of the level; let go {gap:.1f} s too {word} (watch the cue)"
    rules = Rules(_teaching_level(1.0))
    rules.on_action(0)
    rules.on_action(62)
    assert rules.check(63, (640.0, -5.0), 100.0)[0].detail == "fell off the bottom of the level"


def test_without_a_cue_the_swing_says_too_early_or_too_late():
    goal = make_level().goal
    aim_x = (goal.min[0] + goal.max[0]) / 2
    # moving towards the goal faster and faster: letting go then is early
    rules = Rules(make_level())
    rules.on_action(0)
    for tick, step in enumerate((1.0, 2.0, 3.0, 4.0), 1):
        rules.check(tick, (900.0 - 10 * tick * step, 300.0), 100.0)
    rules.on_action(5)
    assert "too early" in rules.timing()
    # fastest at tick 2, then slower for a second: letting go at tick 62 is a second late
    rules = Rules(make_level())
    rules.on_action(0)
    x = 900.0
    for tick in range(1, 63):
        x -= 20.0 if tick == 2 else 2.0
        rules.check(tick, (x, 300.0), 100.0)
    rules.on_action(62)
    assert rules.timing() == "let go 1.0 s too late: the swing was fastest towards the flag before that"
    assert aim_x < x


def test_a_loss_names_a_straight_or_short_rope_and_a_rest_short_of_the_goal():
    from game.sim.rules import RopeNote, explain_loss

    assert explain_loss("fell", "", [RopeNote(0.2, 500.0, 480.0)]).endswith("an arch or a loop stores more spring")
    assert explain_loss("fell", "", [RopeNote(3.0, 500.0, 480.0)]).endswith("give it slack to load")
    assert explain_loss("fell", "", [RopeNote(3.0, 900.0, 480.0)]) == "fell"
    rules = Rules(make_level())
    rules.on_action(0)
    rules.on_action(1)
    goal = make_level().goal
    spot = (goal.max[0] + 120.0, goal.min[1])
    details = [e.detail for tick in range(REST_TICKS) for e in rules.check(tick, spot, 0.0)]
    assert details[0].startswith("came to rest 120 px short of the goal")
