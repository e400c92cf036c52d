"""Find a winning input for a level by scripted search, headless, and record it as a replay.

``python tests/replays/find_solutions.py levels/01_first_swing.json [--straight] [--budget N]``

Candidates: a stroke from an anchor to the character's hand (straight, or a
prolate cycloid with 1 to 3 loops of a few radii, to either side), then a
plan: walk left or right for a while, press action (the rope pulls), press
action again some ticks later (let go). The search runs each stroke and walk
once up to the release and branches the let-go tick on copies of the world;
after letting go it drops the ropes from the copy (they no longer touch the
character) so a branch costs pymunk time only. A branch that wins is then
replayed from scratch through :class:`game.sim.replay.Recorder`, and only a
replay that really wins is written (``tests/replays/<level>.replay.json``).

``--straight`` searches straight ropes only and reports whether any wins (the
loop levels must report none). ``--rerecord`` records every replay here again
from its own input (after a deliberate change of the simulation) and keeps
only those that still win.
"""

from __future__ import annotations

import argparse
import copy
import itertools
import pathlib
import sys

from game.sim.input import Stroke, TickInput
from game.sim.level import load_level
from game.sim.replay import Recorder, find_level, load_replay, rerecord, save_replay
from game.sim.strokes import looped_stroke
from game.sim.world import World

HERE = pathlib.Path(__file__).resolve().parent
WALKS = (40, 0, 20, 60, 90)
LET_GO_AFTER = range(4, 120, 3)
HORIZON = 420


def strokes(level, world, straight: bool):
    hand = world.hand
    n_default = level.default_arcs
    for index, anchor in enumerate(level.anchors):
        start = anchor.position
        # a fixed clamp is left along its arrow
        lead = {} if anchor.angle is None else {"lead": 40.0, "lead_angle": anchor.angle}
        yield index, looped_stroke(start, hand, 0, 0.0, n_arcs=max(level.min_arcs, min(4, level.max_arcs)), **lead)
        if straight:
            continue
        for loops, radius, side in itertools.product((2, 1, 3), (40.0, 30.0, 55.0), (1.0, -1.0)):
            n_arcs = min(level.max_arcs, max(level.min_arcs, n_default, 5 * loops + 2))
            yield index, looped_stroke(start, hand, loops, radius, n_arcs=n_arcs, side=side, **lead)


def plans():
    for walk, direction in itertools.product(WALKS, ("left", "right")):
        if walk == 0 and direction == "right":
            continue
        yield walk, direction


def inputs_for(stroke: Stroke, walk: int, direction: str, release: int, let_go: int):
    """Per-tick input of a plan, as a function of the tick."""

    def at(tick: int) -> TickInput:
        held = frozenset({direction}) if 1 <= tick <= walk else frozenset()
        pressed = frozenset({"action"}) if tick in (release, let_go) else frozenset()
        return TickInput(held, pressed, (stroke,) if tick == 0 else ())

    return at


def _copy(world: World) -> World:
    return copy.deepcopy(world, {id(world.level): world.level})


class BudgetExceeded(RuntimeError):
    """The search reached its budget of candidates before trying every candidate."""


def search(path: pathlib.Path, straight: bool, budget: int, *, let_go_after=LET_GO_AFTER):
    """The first winning replay and its candidate, or None when no candidate wins.

    ``budget`` is the most candidates (a stroke and a plan) tried: a count,
    not seconds, so that the search does the same work on any machine.

    Raises
    ------
    BudgetExceeded
        When there are more than ``budget`` candidates and none of the first ``budget`` won.
    """
    level = load_level(path)
    probe = World(level)
    candidates = itertools.product(list(strokes(level, probe, straight)), list(plans()))
    for tried, ((anchor, stroke), (walk, direction)) in enumerate(candidates):
        if tried == budget:
            raise BudgetExceeded(f"{path.name}: search budget of {budget} candidates spent")
        world = World(level)
        event = world.step(inputs_for(stroke, walk, direction, -1, -1)(0))[0]
        if event.kind != "rope_made":
            continue
        release = walk + 1
        for tick in range(1, release):
            world.step(inputs_for(stroke, walk, direction, release, -1)(tick))
        if world.outcome != "unfinished":
            continue
        world.step(TickInput(pressed=frozenset({"action"})))
        tick = release + 1
        for after in let_go_after:
            while tick < release + after:
                world.step()
                tick += 1
            if world.outcome != "unfinished":
                break
            branch = _copy(world)
            branch.step(TickInput(pressed=frozenset({"action"})))
            branch.ropes.clear()
            for _ in range(HORIZON):
                if branch.outcome != "unfinished":
                    break
                branch.step()
            if branch.outcome == "won":
                plan = inputs_for(stroke, walk, direction, release, release + after)
                found = _record(level, path, plan, release + after)
                if found is not None:
                    return found, (anchor, len(stroke.points), walk, direction, release, release + after)
    return None


def _record(level, path: pathlib.Path, plan, let_go: int):
    recorder = Recorder(World(level), path.name, every=30)
    for tick in range(let_go + HORIZON + 1):
        recorder.step(plan(tick))
        if recorder.world.outcome != "unfinished":
            break
    replay = recorder.finish()
    return replay if replay.outcome == "won" else None


def rerecord_all() -> int:
    failures = 0
    # only the world's own level solutions (other replays here belong to their makers)
    for path in sorted(HERE.glob("0*.replay.json")):
        old = load_replay(path)
        new = rerecord(old, find_level(old))
        if new.outcome == old.outcome:
            save_replay(new, path)
            print(f"{path.name}: {new.outcome} in {new.ticks} ticks, re-recorded")
        else:
            failures += 1
            print(f"{path.name}: now {new.outcome}, recorded {old.outcome}; left as it was")
    return 1 if failures else 0


def main(argv: list[str]) -> int:
    if argv == ["--rerecord"]:
        return rerecord_all()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("level", type=pathlib.Path)
    parser.add_argument("--straight", action="store_true", help="straight ropes only; report whether any wins")
    parser.add_argument("--budget", type=int, default=10_000, help="candidates tried at most")
    args = parser.parse_args(argv)
    try:
        found = search(args.level, args.straight, args.budget)
    except BudgetExceeded as error:
        print(error)
        return 1
    if found is None:
        print(f"{args.level.name}: no winning input found" + (" with a straight rope" if args.straight else ""))
        return 1
    replay, candidate = found
    print(f"{args.level.name}: won in {replay.ticks} ticks with {candidate}")
    if not args.straight:
        target = HERE / (args.level.stem + ".replay.json")
        save_replay(replay, target)
        print(f"wrote {target}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
