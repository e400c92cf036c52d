"""``python -m game.app.editor.make_level``: build ``levels/90_editor_made.json`` in the editor only.

Every step goes through the editor as a person would use it, with synthetic
mouse and key events (:class:`~.driver.Driver`): tools chosen by key, blocks
dragged out, polygon vertices clicked, the anchor, climber and goal placed,
settings typed into the property panel, saved with Ctrl+Shift+S. Then the
level is test-played with T: a rope is drawn from the anchor to the hand and
confirmed with Enter; a winning plan (walk left or right for a while to load
the rope, Space to let it pull, Space again to let go) is searched headless
from that very state (:func:`find_plan`), then played with key events in the
same test-play, and the editor records the replay of that play into
``tests/replays/`` beside the level.

``--levels DIR`` and ``--replays DIR`` write elsewhere (the tests rebuild the
level into a temporary folder and compare it with the committed one).
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import numpy as np  # noqa: E402
import pygame  # noqa: E402

from game.sim.input import NO_INPUT, TickInput  # noqa: E402
from game.sim.level import default_levels_dir  # noqa: E402
from game.sim.replay import default_replays_dir  # noqa: E402
from game.sim.strokes import looped_stroke  # noqa: E402
from game.sim.world import World  # noqa: E402

from ..application import App  # noqa: E402
from ..assets import Assets  # noqa: E402
from .driver import Driver, key_event  # noqa: E402
from .scene import EditorScene  # noqa: E402
from .testplay import TestPlayScene  # noqa: E402

LEVEL_FILE = "90_editor_made.json"
#: walks (direction, ticks) tried in order, and the let-go delays after the pull (ticks)
WALKS = tuple((d, w) for d in ("left", "right") for w in (40, 30, 50, 20, 60, 80))
LET_GO = range(4, 140, 2)
#: ticks a plan may run after letting go before it counts as a miss
FLIGHT_TICKS = 300
#: a plan must also win at this many substeps per tick, letting go as fast to within this fraction: a win
#: that needs the coarse step's error is none (tests/sim/test_substep_independence.py allows 10 %)
FINE_SUBSTEPS = 32
FINE_SPEED_TOLERANCE = 0.08


def build(d: Driver) -> None:
    """The level, gesture by gesture, from the editor's empty start."""
    d.press(pygame.K_b)
    d.drag((820, 380), (1200, 420))          # the climber's ledge
    d.drag((460, 100), (700, 140))           # the landing ledge
    d.press(pygame.K_p)
    for corner in ((720, 0), (860, 0), (840, 120), (780, 180)):
        d.click(corner)                      # a rock between the ledges
    d.press(pygame.K_RETURN)
    d.press(pygame.K_a)
    d.click((640, 640))
    d.press(pygame.K_c)
    d.click((850, 440))                      # near the ledge's end: a short walk swings the climber off it
    d.press(pygame.K_o)
    d.drag((440, 140), (720, 230))           # over the top of the landing ledge, below the swing
    d.press(pygame.K_v)
    # the rope and the climber keep a new level's settings, the shipped levels' (rho_s 0.0002, margin 60,
    # damping 0.2, air drag 1, mass 0.1): ropes that settle after letting go
    for key, text in (("name", "Editor's Leap"), ("par_time", "6"), ("arcs.1", "12"), ("arcs.0", "2"),
                      ("arcs.2", "10"), ("max_length", "600")):
        d.click_screen(field_position(d, key))
        d.type(text)


def field_position(d: Driver, key: str) -> tuple[int, int]:
    for rect, field, _ in d.scene.field_rows():
        if field is not None and field.key == key:
            return rect.right - 20, rect.centery
    raise KeyError(key)


def save_as(d: Driver, path: Path) -> None:
    d.ctrl(pygame.K_s, shift=True)
    d.type(str(path))
    if d.scene.path != path and path.exists():
        # Save-as onto an existing file asks first: a second Enter replaces it, as a person confirms
        d.press(pygame.K_RETURN)
    if d.scene.path != path or d.scene.history.dirty:
        raise RuntimeError(f"the editor did not save {path}: {d.scene.status[0]}")


def rope_points(level, hand) -> np.ndarray:
    """A rope with one loop from the anchor to the hand (world px): the loop stores length and spring."""
    stroke = looped_stroke(level.anchors[0].position, hand, 1, 40.0, samples=80)
    return np.asarray(stroke.points, dtype=float)


def draw_rope(d: Driver) -> TestPlayScene:
    """Start a test-play (T), draw the rope from the anchor to the hand and confirm it (Enter)."""
    d.press(pygame.K_t)
    play = d.app.scenes.top
    if not isinstance(play, TestPlayScene):
        raise RuntimeError(f"test-play did not start: {d.scene.status[0]}")
    d.stroke(rope_points(play.level, play.world.hand))
    d.press(pygame.K_RETURN)
    if not any(e.kind == "rope_made" for e in play.world.events):
        raise RuntimeError(f"the rope was not made: {[e.detail for e in play.world.events]}")
    return play


def plan_inputs(direction: str, walk: int, let_go: int) -> list[TickInput]:
    """Per-tick input of a plan after the rope: walk, one still tick, the pull, ``let_go`` ticks, let go."""
    held = TickInput(held=frozenset({direction}))
    action = TickInput(pressed=frozenset({"action"}))
    return [held] * walk + [NO_INPUT, action] + [NO_INPUT] * let_go + [action]


def find_plan(level, prefix: list[TickInput]) -> tuple[str, int, int] | None:
    """A (direction, walk, let-go) plan that wins after ``prefix`` (the test-play so far), found headless.

    Each walk is stepped once up to the pull; every let-go tick is tried on a
    copy of that world, whose ropes are dropped after letting go (they no
    longer touch the climber), so a branch costs pymunk time only. A branch
    that wins is played again from the start at :data:`FINE_SUBSTEPS`
    (:func:`wins_finely`); the first plan that wins there too is played for
    real through the test-play, which records the replay.
    """
    start = World(level, seed=0)
    for tick_input in prefix:
        start.step(tick_input)
    for direction, walk in WALKS:
        world = copy.deepcopy(start, {id(level): level})
        for tick_input in plan_inputs(direction, walk, 0)[:-1]:
            world.step(tick_input)
        waited = 0
        for let_go in LET_GO:
            while waited < let_go:
                world.step()
                waited += 1
            if world.outcome != "unfinished":
                break
            speed = _speed(world)
            branch = copy.deepcopy(world, {id(level): level})
            branch.step(TickInput(pressed=frozenset({"action"})))
            branch.ropes.clear()
            for _ in range(FLIGHT_TICKS):
                if branch.outcome != "unfinished":
                    break
                branch.step()
            if branch.outcome == "won" and wins_finely(level, prefix + plan_inputs(direction, walk, let_go), speed):
                return direction, walk, let_go
    return None


def _speed(world: World) -> float:
    v = world.character.velocity
    return float(np.hypot(v.x, v.y))


def wins_finely(level, inputs: list[TickInput], speed: float) -> bool:
    """Whether ``inputs`` (ending with the let-go) win at :data:`FINE_SUBSTEPS` too, letting go at ``speed`` px/s
    to within :data:`FINE_SPEED_TOLERANCE`."""
    world = World(level, seed=0, substeps=FINE_SUBSTEPS)
    for tick_input in inputs[:-1]:
        world.step(tick_input)
    if world.outcome != "unfinished":
        return False
    fine = _speed(world)
    world.step(inputs[-1])
    for _ in range(FLIGHT_TICKS):
        if world.outcome != "unfinished":
            break
        world.step()
    return world.outcome == "won" and abs(speed - fine) <= FINE_SPEED_TOLERANCE * fine


def play_plan(d: Driver, play: TestPlayScene, direction: str, walk: int, let_go: int):
    """Play a plan with key events in the running test-play; the replay the editor kept when it won."""
    key = pygame.K_LEFT if direction == "left" else pygame.K_RIGHT
    d.frame([key_event(key)], walk)
    d.frame([key_event(key, False)])
    d.press(pygame.K_SPACE)
    d.frame(ticks=let_go)
    d.press(pygame.K_SPACE)
    for _ in range(FLIGHT_TICKS):
        if d.app.scenes.top is not play:
            break
        d.frame()
    if d.app.scenes.top is play:
        d.press(pygame.K_ESCAPE)
    return d.scene.replay if d.scene.replay_saved is not None else None


def make(levels: Path, replays: Path, data: Path) -> tuple[Path, Path | None]:
    """Build, save and solve the level; returns (level path, replay path or None)."""
    os.environ["SPRINGLINE_DATA_DIR"] = str(data)
    pygame.display.init()
    pygame.font.init()
    screen = pygame.display.set_mode((1280, 720))
    assets = Assets(audio=False).load_all()
    app = App(assets, [], (1280, 720), screen=screen, progress_path=data / "progress.json")
    levels.mkdir(parents=True, exist_ok=True)
    level_path = levels / LEVEL_FILE
    replay_path = replays / LEVEL_FILE.replace(".json", ".replay.json")
    d = Driver(app, app.reset(EditorScene(app, None, replay_path=replay_path)))
    build(d)
    save_as(d, level_path)
    play = draw_rope(d)
    plan = find_plan(play.level, list(play.inputs))
    if plan is None:
        d.press(pygame.K_ESCAPE)
        return level_path, None
    replay = play_plan(d, play, *plan)
    print(f"plan {plan}: {'won' if replay else 'missed'} ({d.scene.status[0]})", file=sys.stderr)
    return level_path, (replay_path if replay is not None else None)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.app.editor.make_level", description=__doc__.splitlines()[0])
    parser.add_argument("--levels", type=Path, default=default_levels_dir())
    parser.add_argument("--replays", type=Path, default=default_replays_dir())
    args = parser.parse_args(argv)
    import tempfile

    with tempfile.TemporaryDirectory() as data:
        level_path, replay_path = make(args.levels, args.replays, Path(data))
    print(level_path)
    if replay_path is None:
        print("error: no attempt won; the level has no solution replay", file=sys.stderr)
        return 1
    print(replay_path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
