"""Find a winning input for every level by scripted search, headless, and record each as a replay.

``python tests/replays/find_solutions.py [LEVEL.json ...] [--straight] [--unsettled] [--wide] [--candidates N]``

With no level named, every level of ``levels/`` is searched in turn; the exit
status is 1 when any has no win. The search is deterministic and bounded by a
count of candidates, not by the clock: the same code finds the same solution,
and it always ends.

Candidates: a plan (walk left or right for a while, press action: the rope
pulls, press action again some ticks later: let go), and under it every
stroke from an anchor to the character's hand (the level's ghost stroke first
when it has one, then straight, then arches and prolate cycloids with 1 to 3
loops of a few radii, to either side). The search runs each stroke and walk once up to the
release and branches the let-go tick on copies of the world; after letting go
it drops the ropes from the copy (they no longer touch the character) so a
branch costs pymunk time only. A branch that wins is then replayed from
scratch through :class:`game.sim.replay.Recorder`, and only a replay that
really wins with the held tips on the hand, and whose rope then settles within 5 s (within
:data:`SETTLE_MARGIN` of the settle test's tolerances), is never reset and stays on screen
(:mod:`tests.sim.settle`), is written (``tests/replays/<level>.replay.json``).

A teaching level (one with a ``release_cue``) is searched with its ghost
stroke first and with the default number of arcs (what a player tracing the
ghost gets); the level file is rewritten with the winning stroke as its
ghost, where the walk ended as its ``walk_to`` and the winning delay as its
cue, so what the level teaches is always a win. A level without a par time or an arc budget gets them from its
solution (the solution's time plus a quarter and a second, rounded up to a
half second; the arcs of its rope). Those changes touch only what the level
shows, not its physics.

``--wide`` tries only the candidates the standard search does not (more walks,
arch heights and loop radii: :data:`WIDE_WALKS`, :data:`WIDE_ARCHES`,
:data:`WIDE_LOOPS`), for a level whose standard search (every candidate of a
one-anchor level: 9 plans x 23 strokes) found no win that settles.

``--unsettled`` keeps the first win even when its rope does not settle: for a
level under design whose searches found no win that settles (``tests/sim/test_settle.py``
then fails it until the level is changed: move its anchor or goal nearer the climber).

``--straight`` searches straight ropes only and reports whether any wins (the
loop levels must report none). ``--rerecord`` records every replay here again
from its own input (after a deliberate change of the simulation) and keeps
only those that still win.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import itertools
import math
import pathlib
import sys

from game.sim.input import Stroke, TickInput
from game.sim.level import TICK, list_levels, load_level, save_level
from game.sim.replay import Recorder, find_level, load_replay, rerecord, save_replay
from game.sim.strokes import arched_stroke, looped_stroke
from game.sim.world import World
from tests.sim.settle import loaded, settles, settling

HERE = pathlib.Path(__file__).resolve().parent
WALKS = (40, 0, 20, 60, 90)
LET_GO_AFTER = range(4, 120, 4)
HORIZON = 300
#: candidates (a stroke with a plan) tried per level before giving up
CANDIDATES = 400

#: a solution's rope settles within this fraction of the settle test's tolerances: one that passes by
#: a hair (1.9995 px against 2) could fail on a processor that rounds differently
SETTLE_MARGIN = 0.75


#: ``--wide``: the walks (ticks), arch heights and loop radii (px) the standard search does not try
WIDE_WALKS = (30, 50, 10, 75, 120)
WIDE_ARCHES = (210.0, 110.0, 330.0)
WIDE_LOOPS = (45.0, 22.0, 70.0)


def _shapes(straight: bool, wide: bool) -> list:
    if wide:
        return ([("arch", 0, height, side) for height, side in itertools.product(WIDE_ARCHES, (1.0, -1.0))]
                + [("loop", *c) for c in itertools.product((2, 1, 3), WIDE_LOOPS, (1.0, -1.0))])
    shapes = [("straight", 0, 0.0, 1.0)]
    if not straight:
        shapes += [("arch", 0, height, side) for height, side in itertools.product((160.0, 260.0), (1.0, -1.0))]
        shapes += [("loop", *c) for c in itertools.product((2, 1, 3), (40.0, 30.0, 55.0), (1.0, -1.0))]
    return shapes


def strokes(level, world, straight: bool, wide: bool = False):
    """(anchor index, stroke) candidates, simplest first; the ghost stroke leads when there is one.

    ``wide``: the other shapes only (:data:`WIDE_ARCHES`, :data:`WIDE_LOOPS`), no ghost.
    """
    hand = world.hand
    # a teaching level's strokes are fitted with the default arcs, as a player tracing its ghost gets them
    teaching = level.teaching.release_cue is not None
    if level.teaching.ghost and not straight and not wide:
        yield _nearest_anchor(level, level.teaching.ghost[0]), Stroke(level.teaching.ghost, level.default_arcs)
    n_default = level.default_arcs
    shapes = _shapes(straight, wide)
    for index, anchor in enumerate(level.anchors):
        start = tuple(world.anchor_point(index))  # a moving anchor starts on its motion law
        # a fixed clamp is left along its arrow
        lead = {} if anchor.angle is None else {"lead": 40.0, "lead_angle": anchor.angle}
        for kind, loops, size, side in shapes:
            if kind == "straight":
                n_arcs = max(level.min_arcs, min(4, level.max_arcs))
            elif kind == "arch":
                n_arcs = min(level.max_arcs, max(level.min_arcs, n_default))
            else:
                n_arcs = min(level.max_arcs, max(level.min_arcs, n_default, 5 * loops + 2))
            n_arcs = n_default if teaching else n_arcs
            if kind == "arch":
                yield index, arched_stroke(start, hand, size, n_arcs=n_arcs, side=side, **lead)
            else:
                yield index, looped_stroke(start, hand, loops, size, n_arcs=n_arcs, side=side, **lead)


def _nearest_anchor(level, point) -> int:
    return min(range(len(level.anchors)), key=lambda i: math.dist(level.anchors[i].position, point))


def plans(level, walks=WALKS):
    """(walk ticks, direction) plans."""
    for walk, direction in itertools.product(walks, ("left", "right")):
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


@dataclasses.dataclass(frozen=True)
class Found:
    """A winning replay, the candidate that made it and how many candidates were tried."""

    replay: object
    stroke: Stroke
    anchor: int
    walk: int
    direction: str
    release: int
    let_go: int
    arcs: int
    walked_to: float
    tried: int


def search(path: pathlib.Path, straight: bool, candidates: int = CANDIDATES, *, let_go_after=LET_GO_AFTER,
           level=None, settled: bool = True, wide: bool = False) -> Found | None:
    """The first winning candidate of the level at ``path``, or None when none of the first ``candidates`` wins.

    ``wide``: only the candidates the standard search does not try: the standard walks with the
    other shapes, then the other walks (:data:`WIDE_WALKS`) with every shape.
    """
    level = load_level(path) if level is None else level
    probe = World(level)
    # every stroke with the likeliest plan first: most levels are won walking 40 ticks left
    standard = list(strokes(level, probe, straight))
    pairs = itertools.product(list(plans(level)), standard)
    if wide:
        other = list(strokes(level, probe, straight, wide=True))
        pairs = itertools.chain(itertools.product(list(plans(level)), other),
                                itertools.product(list(plans(level, WIDE_WALKS)), standard + other))
    for tried, ((walk, direction), (anchor, stroke)) in enumerate(itertools.islice(pairs, candidates), 1):
        world = World(level)
        event = world.step(inputs_for(stroke, walk, direction, -1, -1)(0))[0]
        if event.kind != "rope_made":
            continue
        release = walk + 1
        for tick in range(1, release):
            world.step(inputs_for(stroke, walk, direction, release, -1)(tick))
        if world.outcome != "unfinished":
            continue
        walked_to = round(float(world.character.position.x), 2)
        world.step(TickInput(pressed=frozenset({"action"})))
        tick = release + 1
        # a teaching level's let-go must win a little early and late too: a player can hit it
        need = 3 if level.teaching.release_cue is not None else 1
        winning: list[int] = []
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
            winning = winning + [after] if branch.outcome == "won" else []
            if len(winning) >= need:
                after = winning[len(winning) // 2] if need > 1 else after
                plan = inputs_for(stroke, walk, direction, release, release + after)
                if settled:
                    result = settling(level, plan, release + after + 1)
                    if not (settles(result, SETTLE_MARGIN) and loaded(result)):
                        # a win whose rope flails on (or off screen) after letting go is no solution, nor
                        # one the settle test cannot use (its rope hardly moved)
                        winning = []
                        continue
                replay = _record(level, path, plan, release + after)
                if replay is not None:
                    arcs = sum(rope.rod.n_arcs for rope in world.ropes.values())
                    return Found(replay, stroke, anchor, walk, direction, release, release + after, arcs, walked_to,
                                 tried)
    return None


#: a held rope's tip may leave the hand by less than this (px) in a solution (tests/sim/test_solutions.py)
MAX_TIP_GAP = 1.0


#: substeps a solution must also win at, letting go as fast to within :data:`FINE_SPEED_TOLERANCE`
#: (tests/sim/test_substep_independence.py): a win that needs the coarse step's error is none
FINE_SUBSTEPS = 32
FINE_SPEED_TOLERANCE = 0.08


def _let_go_speed(world: World, plan, let_go: int) -> tuple[str, float]:
    """The outcome of ``plan`` in ``world`` and the character's speed (px/s) just before it lets go."""
    speed = math.nan
    for tick in range(let_go + HORIZON + 1):
        if tick == let_go:
            v = world.character.velocity
            speed = math.hypot(v.x, v.y)
        world.step(plan(tick))
        if world.outcome != "unfinished":
            break
    return world.outcome, speed


def _record(level, path: pathlib.Path, plan, let_go: int):
    """The replay of ``plan`` when it wins with every held tip on the hand, and as well at fine substeps; else None."""
    recorder = Recorder(World(level), path.name, every=30)
    speed = math.nan
    for tick in range(let_go + HORIZON + 1):
        if tick == let_go:
            v = recorder.world.character.velocity
            speed = math.hypot(v.x, v.y)
        recorder.step(plan(tick))
        if any(link.error() >= MAX_TIP_GAP for link in recorder.world.links.values()):
            return None
        if recorder.world.outcome != "unfinished":
            break
    replay = recorder.finish()
    if replay.outcome != "won":
        return None
    outcome, fine_speed = _let_go_speed(World(level, substeps=FINE_SUBSTEPS), plan, let_go)
    if outcome != "won" or abs(speed - fine_speed) > FINE_SPEED_TOLERANCE * fine_speed:
        return None
    return replay


def _shown(level, found: Found):
    """The level with its teaching and stars set from the solution (nothing that changes the physics)."""
    teaching = level.teaching
    if teaching.release_cue is not None:
        cue = round((found.let_go - found.release) * TICK, 4)
        ghost = tuple((round(x, 2), round(y, 2)) for x, y in found.stroke.points)
        teaching = dataclasses.replace(teaching, ghost=ghost, walk_to=found.walked_to, release_cue=cue)
    if teaching.arc_budget is None:
        teaching = dataclasses.replace(teaching, arc_budget=found.arcs)
    par = level.par_time
    if par is None:
        par = math.ceil((found.replay.ticks * TICK * 1.25 + 1.0) * 2.0) / 2.0
    return dataclasses.replace(level, teaching=teaching, par_time=par)


def solve(path: pathlib.Path, candidates: int, settled: bool = True, wide: bool = False) -> bool:
    """Search one level, update what it shows from the solution, record and write its replay."""
    level = load_level(path)
    found = search(path, False, candidates, level=level, settled=settled, wide=wide)
    if found is None:
        print(f"{path.name}: no winning input among the first {candidates} candidates")
        return False
    shown = _shown(level, found)
    replay = found.replay
    if shown != level:
        save_level(shown, path)
        # the level's hash changed (not its physics): record the same input against it
        plan = inputs_for(found.stroke, found.walk, found.direction, found.release, found.let_go)
        replay = _record(load_level(path), path, plan, found.let_go)
        if replay is None:
            print(f"{path.name}: the solution no longer wins once the level shows it (a bug)")
            return False
    target = HERE / (path.stem + ".replay.json")
    save_replay(replay, target)
    print(f"{path.name}: won in {replay.ticks} ticks (candidate {found.tried}: anchor {found.anchor}, "
          f"walk {found.walk} {found.direction}, pull at {found.release}, let go at {found.let_go}); wrote {target.name}")
    return True


def rerecord_all() -> int:
    failures = 0
    # only the world's own level solutions (other replays here belong to their makers)
    for path in sorted(HERE.glob("[0-3]*.replay.json")):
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
    parser.add_argument("levels", type=pathlib.Path, nargs="*", help="level files (default: every level)")
    parser.add_argument("--straight", action="store_true", help="straight ropes only; report whether any wins")
    parser.add_argument("--candidates", type=int, default=CANDIDATES, help="candidates per level at most")
    parser.add_argument("--unsettled", action="store_true", help="keep a win whose rope does not settle (known failures)")
    parser.add_argument("--wide", action="store_true", help="only the walks and shapes the standard search does not try")
    args = parser.parse_args(argv)
    paths = args.levels or [p for p in list_levels() if p.name[0] in "0123"]
    if args.straight:
        wins = [p.name for p in paths if search(p, True, args.candidates) is not None]
        for path in paths:
            print(f"{path.name}: " + ("a straight rope wins" if path.name in wins else "no straight rope wins"))
        return 1 if wins else 0
    failed = [path.name for path in paths if not solve(path, args.candidates, not args.unsettled, args.wide)]
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
