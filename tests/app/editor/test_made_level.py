"""The level made only in the editor: it is rebuilt identically by its script of editor gestures, it
passes the editor's checks, and its solution replay (recorded by the editor's test-play) verifies."""

import pygame

from game.sim.level import default_levels_dir, list_levels, load_level
from game.sim.replay import find_level, load_replay, play, state_departure
from game.app.application import load_entries
from game.app.editor import validation
from game.app.editor.driver import Driver
from game.app.editor.make_level import LEVEL_FILE, build, save_as
from game.app.editor.scene import EditorScene
from game.app.editor.testplay import TestPlayScene

LEVEL = default_levels_dir() / LEVEL_FILE
REPLAY = default_levels_dir().parent / "tests" / "replays" / LEVEL_FILE.replace(".json", ".replay.json")


def test_the_editor_made_level_is_among_the_levels_and_passes_the_checks():
    level = load_level(LEVEL)
    assert validation.problems(level) == []
    assert LEVEL in list_levels()
    entry = next(e for e in load_entries() if e.path == LEVEL)
    assert entry.level is not None and entry.level.to_dict() == level.to_dict()


def test_the_editor_gestures_rebuild_the_level_file_byte_for_byte(make_app, tmp_path):
    app = make_app(False, levels=[])
    d = Driver(app, app.reset(EditorScene(app, None)))
    build(d)
    save_as(d, tmp_path / LEVEL_FILE)
    assert (tmp_path / LEVEL_FILE).read_text() == LEVEL.read_text()


def test_the_solution_replay_verifies():
    replay = load_replay(REPLAY)
    assert replay.level_file == LEVEL_FILE and replay.outcome == "won"
    result = play(replay, find_level(replay))
    assert result.ok and result.outcome == "won", result.reason


def assert_records_the_same_play(again, recorded):
    """``again`` (recorded during the test) wins like ``recorded`` (committed), its states within tolerance.

    Bit for bit, the new replay is checked only against a run of this machine:
    played headless here, it reproduces every checkpoint hash the editor's
    test-play wrote.
    """
    assert again.ticks == recorded.ticks and again.outcome == "won"
    assert [c.tick for c in again.checkpoints] == [c.tick for c in recorded.checkpoints]
    for now, then in zip(again.checkpoints, recorded.checkpoints):
        assert state_departure(then.state, now.state) == "", f"tick {now.tick}"
    headless = play(again, find_level(again), exact=True)
    assert headless.ok and headless.exact and headless.outcome == "won", headless.reason


def test_test_play_records_the_same_replay_from_the_same_play(make_app, tmp_path):
    """The committed replay's input, played into the editor's test-play, wins and is recorded again."""
    recorded = load_replay(REPLAY)
    app = make_app(False, levels=[])
    out = tmp_path / "again.json"
    copy = tmp_path / LEVEL_FILE
    copy.write_text(LEVEL.read_text())
    d = Driver(app, app.reset(EditorScene(app, copy, load_level(copy), replay_path=out)))
    d.press(pygame.K_t)
    play_scene = app.scenes.top
    assert isinstance(play_scene, TestPlayScene)
    input_at = recorded.tick_inputs()
    assert play_scene.inputs == [input_at(0)], "the frame that pressed T ran the first tick"
    for tick in range(1, recorded.ticks):
        play_scene.step_with(input_at(tick))
        if app.scenes.top is not play_scene:
            break
    assert app.scenes.top is d.scene, "the win brings the editor back"
    assert_records_the_same_play(load_replay(out), recorded)
    assert d.scene.status[0].startswith("solved in")


def test_the_editor_shows_whether_the_solution_replay_still_matches(make_app, tmp_path):
    copy = tmp_path / LEVEL_FILE
    copy.write_text(LEVEL.read_text())
    app = make_app(False, levels=[])
    d = Driver(app, app.reset(EditorScene(app, copy, load_level(copy), replay_path=REPLAY)))
    assert d.scene.replay_state() == "matches"
    d.click((1010, 400))
    d.press(pygame.K_RIGHT)
    assert d.scene.replay_state() == "stale"
    d.ctrl(pygame.K_z)
    assert d.scene.replay_state() == "matches"


def plan_of(replay):
    """(direction, walk, let-go) of a make_level replay, read back from its input entries."""
    entries = [(tick, value) for tick, value in replay.inputs]
    walking = [(tick, value) for tick, value in entries if value.held]
    (start, first), = walking
    stop = next(tick for tick, value in entries if tick > start and not value.held)
    presses = [tick for tick, value in entries if "action" in value.pressed]
    return next(iter(first.held)), stop - start, presses[1] - presses[0] - 1


def test_test_play_by_key_and_mouse_events_wins_and_records_the_solution(make_app, tmp_path):
    from game.app.editor.make_level import draw_rope, play_plan

    recorded = load_replay(REPLAY)
    copy = tmp_path / LEVEL_FILE
    copy.write_text(LEVEL.read_text())
    out = tmp_path / "by_events.json"
    app = make_app(False, levels=[])
    d = Driver(app, app.reset(EditorScene(app, copy, load_level(copy), replay_path=out)))
    play_scene = draw_rope(d)
    assert play_plan(d, play_scene, *plan_of(recorded)) is not None
    assert_records_the_same_play(load_replay(out), recorded)
