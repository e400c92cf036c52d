"""The play scene driven by synthetic events: monkey runs, headless = drawn, drawing changes nothing."""

import math
import os
import pathlib

import numpy as np
import pygame
import pytest

from game.app.application import load_entries
from game.app.scenes.pause import PauseScene
from game.app.scenes.help import HelpScene
from game.app.scenes.play import PlayScene
from game.app.scenes.result import ResultScene
from game.app.screenshots import loop_stroke, mouse_events

from .conftest import FRAME, click, key, wheel

ENTRIES = [e for e in load_entries() if e.level is not None]
REPLAYS = pathlib.Path(__file__).resolve().parents[1] / "replays"
#: frames per level of the monkey run: the issue's 5000 under CI (CI=true), 3000 in a developer's
#: quick loop (5000 frames at every level take a few minutes); SPRINGLINE_MONKEY_FRAMES overrides both
# (3000 in the quick loop: on a level whose anchor sways, 1000 and 2000 random frames
# did not land a stroke on the moving ring, 3000 do)
MONKEY_FRAMES = int(os.environ.get("SPRINGLINE_MONKEY_FRAMES", 5000 if os.environ.get("CI") == "true" else 3000))


def test_there_are_levels_to_play():
    assert len(ENTRIES) >= 1, "levels/ holds no playable level"


def play(app, entry=None):
    """The play scene of ``entry`` (default: the first level), found by id in the app's own level list."""
    index = 0 if entry is None else app.level_ids.index(entry.id)
    return app.reset(PlayScene(app, index))


def scripted_events(scene):
    """A player's session: a looped rope drawn from the anchor to the hand, N changed, confirmed,
    a walk, the pull, letting go, then a retry and a second try."""
    level = scene.level
    stroke = loop_stroke(level.anchors[0].position, scene.world.hand, loops=1, radius=50.0)
    drag = mouse_events(scene.camera.to_screen(stroke))
    frames = [drag[i : i + 5] for i in range(0, len(drag), 5)]
    frames += [[wheel(1)], [key(pygame.K_MINUS)], [key(pygame.K_RETURN)], []]
    frames += [[key(pygame.K_RIGHT)]] + [[]] * 20 + [[key(pygame.K_RIGHT, down=False)]] + [[]] * 10
    frames += [[key(pygame.K_SPACE)], [key(pygame.K_SPACE, down=False)]] + [[]] * 30
    frames += [[key(pygame.K_SPACE)], [key(pygame.K_SPACE, down=False)]] + [[]] * 60
    frames += [[key(pygame.K_r)]] + [[]] * 5
    frames += [drag[i : i + 5] for i in range(0, len(drag), 5)] + [[click((5, 5), button=3)]] + [[]] * 40
    return frames


def run_frames(app, scene, frames):
    hashes = []
    for events in frames:
        app.frame(events, FRAME)
        hashes.append(scene.world.state_hash())
    return hashes


#: level 1, and the first level with a moving anchor (its clamp motion is the likeliest to be
#: disturbed by anything the drawing might read)
SAME_STATE = ENTRIES[:1] + [e for e in ENTRIES[1:] if any(a.motion for a in e.level.anchors)][:1]


@pytest.mark.parametrize("entry", SAME_STATE, ids=lambda e: e.id)
def test_headless_and_drawn_runs_of_the_same_events_reach_the_same_state(make_app, entry):
    runs = []
    for drawn in (False, True):
        app = make_app(drawn)
        scene = play(app, entry)
        runs.append(run_frames(app, scene, scripted_events(scene)))
        assert scene.world.tick == len(runs[-1])
    for tick, (a, b) in enumerate(zip(*runs)):
        assert a == b, f"headless and drawn runs differ after frame {tick}"


def test_fits_in_the_worker_process_change_nothing(make_app):
    """The scripted session with the game's background fits, drawn, ends where a headless one without them does."""
    from game.sim import fit_memory

    runs = []
    for drawn, background in ((False, False), (True, True)):
        fit_memory.forget()
        app = make_app(drawn, background_fits=background)
        assert app.fits.working == background
        scene = play(app)
        runs.append(run_frames(app, scene, scripted_events(scene)))
    fit_memory.forget()
    assert runs[0] == runs[1]
    assert len(scene.world.ropes) >= 1


def test_the_scripted_session_makes_a_rope_and_jumps(make_app):
    app = make_app(False)
    scene = play(app)
    kinds = []
    original = scene.on_event
    scene.on_event = lambda event: (kinds.append(event.kind), original(event))
    run_frames(app, scene, scripted_events(scene))
    assert "rope_made" in kinds, kinds
    assert "released" in kinds and "retry" in kinds


def test_drawing_never_changes_the_world(make_app, display):
    app = make_app(True)
    scene = play(app)
    for events in scripted_events(scene)[:60]:
        app.frame(events, FRAME)
        before = scene.world.state_hash()
        for alpha in (0.0, 0.3, 0.99):
            app.draw(display, alpha)
        assert scene.world.state_hash() == before


def test_a_stroke_away_from_the_anchor_is_refused_on_screen(make_app):
    app = make_app(False)
    scene = play(app)
    bounds = scene.level.bounds
    far = np.array([[bounds[0] + 5, bounds[1] + 5], [bounds[0] + 60, bounds[1] + 40], [bounds[0] + 120, bounds[1] + 5]])
    for events in [mouse_events(scene.camera.to_screen(np.linspace(far[0], far[2], 30)))]:
        app.frame(events, FRAME)
    preview = scene.draft.preview
    assert preview is not None and preview.curve is None and "anchor" in preview.problem


def test_overlays_freeze_the_world_and_come_back(make_app):
    app = make_app(False)
    scene = play(app)
    app.frame([], FRAME)
    tick = scene.world.tick
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert isinstance(app.scenes.top, PauseScene)
    for _ in range(10):
        app.frame([], FRAME)
    assert scene.world.tick == tick
    app.frame([key(pygame.K_h)], FRAME)
    assert isinstance(app.scenes.top, HelpScene)
    app.frame([key(pygame.K_SPACE)], FRAME)
    app.frame([key(pygame.K_ESCAPE)], FRAME)
    assert app.scenes.top is scene
    assert scene.world.tick == tick + 1, "the frame that resumes ticks the level once"


def test_window_resize_keeps_the_stroke_in_world_coordinates(make_app):
    app = make_app(False)
    scene = play(app)
    anchor = np.asarray(scene.level.anchors[0].position, dtype=float)
    app.frame([pygame.event.Event(pygame.VIDEORESIZE, w=1000, h=600, size=(1000, 600))], FRAME)
    assert scene.camera.screen_size == (1000, 600)
    screen = scene.camera.to_screen(anchor)
    app.frame([click(tuple(screen.round().astype(int)))], FRAME)
    assert np.allclose(scene.draft.points[0], anchor, atol=1.5)


class Monkey:
    """Random strokes (half of them from an anchor), wheel, keys; keeps returning to the level."""

    KEYS = (pygame.K_LEFT, pygame.K_RIGHT, pygame.K_SPACE, pygame.K_r, pygame.K_RETURN, pygame.K_BACKSPACE,
            pygame.K_PLUS, pygame.K_MINUS, pygame.K_g, pygame.K_ESCAPE, pygame.K_h, pygame.K_a, pygame.K_d)

    def __init__(self, scene, seed):
        self.scene = scene
        self.rng = np.random.default_rng(seed)
        self.pending = []

    def stroke(self):
        scene, rng = self.scene, self.rng
        x0, y0, x1, y1 = scene.level.bounds
        lead = np.empty((0, 2))
        if rng.random() < 0.5 and scene.level.anchors:
            index = int(rng.integers(len(scene.level.anchors)))
            anchor = scene.level.anchors[index]
            start = scene.world.anchor_point(index)
            if anchor.angle is not None:
                # leave a fixed clamp along its arrow, as the help says
                lead = start + np.outer(np.linspace(0.0, 40.0, 6), [math.cos(anchor.angle), math.sin(anchor.angle)])
                start = lead[-1]
        else:
            start = rng.uniform((x0, y0), (x1, y1))
        end = scene.world.hand if rng.random() < 0.5 else rng.uniform((x0, y0), (x1, y1))
        points = loop_stroke(start, end, loops=int(rng.integers(0, 3)), radius=float(rng.uniform(5, 90)),
                             n=int(rng.integers(3, 90)))
        points = np.vstack((lead[:-1], points))
        points += rng.normal(0.0, rng.uniform(0.0, 3.0), points.shape)
        events = mouse_events(scene.camera.to_screen(points))
        return [events[i : i + 4] for i in range(0, len(events), 4)]

    def next_events(self, app):
        top = app.scenes.top
        if isinstance(top, (PauseScene, HelpScene)):
            return [key(pygame.K_ESCAPE)] if isinstance(top, PauseScene) else [key(pygame.K_SPACE)]
        if isinstance(top, ResultScene):
            return [key(pygame.K_r)]
        if self.pending:
            return self.pending.pop(0)
        if not self.scene.world.rules.may_draw and self.rng.random() < 0.01:
            return [key(pygame.K_r)]  # a player retries a jump gone wrong
        roll = self.rng.random()
        if roll < 0.04:
            self.pending = self.stroke()
            return self.pending.pop(0)
        if roll < 0.10:
            k = self.KEYS[self.rng.integers(len(self.KEYS))]
            return [key(k, down=bool(self.rng.random() < 0.6))]
        if roll < 0.12:
            return [wheel(int(self.rng.choice([-1, 1])))]
        if roll < 0.13:
            return [click(tuple(self.rng.integers(0, 1280, 2)), button=3)]
        return []


def finite_state(scene):
    view = scene.current
    arrays = [view.character, view.anchors] + [r.points for r in view.ropes]
    arrays += [np.asarray(rope.curvatures) for rope in scene.world.ropes.values()]
    return all(np.all(np.isfinite(a)) for a in arrays)


@pytest.mark.parametrize("entry", ENTRIES, ids=lambda e: e.id)
def test_monkey_never_raises_and_never_makes_nan(make_app, entry):
    app = make_app(False)
    scene = play(app, entry)
    monkey = Monkey(scene, seed=sum(map(ord, entry.id)))
    kinds = set()
    original = scene.on_event
    scene.on_event = lambda event: (kinds.add(event.kind), original(event))
    for frame in range(MONKEY_FRAMES):
        app.frame(monkey.next_events(app), FRAME)
        if app.scenes.top is not scene and not isinstance(app.scenes.top, (PauseScene, HelpScene, ResultScene)):
            pytest.fail(f"the monkey left the level at frame {frame}")
        assert finite_state(scene), f"non-finite state at frame {frame}"
    assert "rope_made" in kinds, f"the monkey made no rope: {kinds}"


def test_winning_level_one_saves_the_best_time_and_offers_the_next_level(make_app):
    from game.sim.replay import load_replay

    from game.app.scenes.result import ResultScene

    app = make_app(False)
    scene = play(app)
    replays = [load_replay(p) for p in sorted(REPLAYS.glob("*.json"))]
    replay = next(r for r in replays if r.level_file == scene.entry.path.name)
    input_at = replay.tick_inputs()
    for tick in range(replay.ticks):
        scene.step_with(input_at(tick))
    assert replay.outcome == "won" and scene.world.outcome == "won"
    assert isinstance(app.scenes.top, ResultScene) and app.scenes.top.won
    saved = __import__("game.app.progress", fromlist=["load"]).load(app.progress_path).progress
    assert saved.best_ticks == {scene.entry.id: app.scenes.top.ticks}
    assert 0 < app.scenes.top.ticks <= replay.ticks
    app.frame([key(pygame.K_n)], FRAME)
    assert isinstance(app.scenes.top, PlayScene) and app.scenes.top.index == 1
