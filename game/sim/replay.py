"""Replays: a versioned file of per-tick input with checkpoints, a recorder and a player.

File format (``"format": "springline-replay"``, ``"version": "1.0"``), JSON:

- ``level``: {``file`` (name of the level file, looked up in ``levels/``),
  ``name``, ``content_hash`` (:attr:`Level.content_hash`)}; a replay whose
  level has changed is refused;
- ``pymunk``, ``game``, ``numpy``: versions it was recorded with;
- ``fixed_step`` (s, 1/60), ``substeps`` (the world's, 1 to
  :data:`MAX_SUBSTEPS`; played back at that count), ``seed`` (the world's);
- ``ticks``: how many ticks were recorded; ``outcome``: ``won`` | ``lost`` |
  ``unfinished`` at the end;
- ``inputs``: a list of entries ``{tick, held, pressed, strokes}`` written only
  for ticks where something changed. ``held`` (keys down) lasts until the next
  entry; ``pressed`` (keys that went down) and ``strokes`` (each
  ``{points: [[x, y], ...], n_arcs, fit}``, finished during that tick) hold for
  that tick only. The entry for tick ``t`` drives the step from ``t`` to
  ``t + 1``. A stroke that made a rope carries its ``fit`` ({``origin``,
  ``theta0``, ``curvatures``, ``lengths``}, :class:`~game.sim.input.ArcFit`):
  playing back makes the rope from those arcs, not from a fresh fit, because
  a fit's near ties can fall the other way on another processor (version
  1.1; a 1.0 replay's strokes are fitted again);
- ``checkpoint_every`` K and ``checkpoints``: after every K-th tick and after
  the last, ``{tick, hash, state}``: the world's exact :meth:`World.state_hash`
  and its toleranced :meth:`World.snapshot` (phase, each body's x, y, angle,
  vx, vy, angular velocity, each rope's curvatures).

What a replay may hold (anything else is refused with one line, before a
tick is played): ``level.file`` is a plain file name ending in ``.json``
(no folder, not hidden: :func:`is_level_file_name`): a replay names a level
of the levels folder and nothing else; ``seed`` from 0 to 2**63 - 1; ``checkpoint_every`` at least 1;
``ticks`` at most :data:`MAX_IDLE_TICKS` after the tick of its last input
(a replay cannot make the player wait for days); stroke points within the
level format's ``coordinate`` range, at most :data:`MAX_STROKE_POINTS` of
them, and ``n_arcs`` from 1 to :data:`~game.sim.level.MAX_ARCS`; a fit of
that many arcs, starting within the ``coordinate`` range, its lengths
positive and at most the range's width, its curvatures at most
:data:`MAX_FIT_CURVATURE`.

What is exact and what is toleranced: on one machine with the same pymunk and
numpy a replay reproduces every hash bit for bit (``--exact`` demands it).
Elsewhere rounding in numpy's kernels may differ, so by default a checkpoint
passes when its hash matches *or* its state is within :data:`TOLERANCE` of the
recorded one with the same phase, and the replay passes when every checkpoint
passes and the outcome is the recorded one.
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import sys
from dataclasses import dataclass, field, replace
from importlib import metadata
from typing import Any, Callable

import numpy as np
import pymunk

from .atomic_io import write_text_atomic
from ..json_file import load_json
from .input import KEYS, ArcFit, InputError, Stroke, TickInput
from .level import DEFAULT_SUBSTEPS, MAX_ARCS, RANGES, TICK, Level, default_levels_dir, load_level
from .world import World

FORMAT_NAME = "springline-replay"
FORMAT_VERSION = (1, 1)
DEFAULT_EVERY = 60
#: most ticks a replay may run after its last input: one minute of play
MAX_IDLE_TICKS = 3600
#: largest curvature a recorded fit may hold (1/px): a fit of points at least
#: half a pixel apart bends far less
MAX_FIT_CURVATURE = 100.0
#: most points of one stroke (a mouse stroke of a few seconds has a few hundred)
MAX_STROKE_POINTS = 10_000
#: most substeps a replay may ask for (a bound on the work a file can demand)
MAX_SUBSTEPS = 64

#: largest departure a checkpoint may show from the recorded state:
#: body positions (px), angles (rad), velocities (px/s, rad/s), rope curvatures (1/px)
TOLERANCE = {"position": 1.0, "angle": 0.01, "velocity": 10.0, "angular_velocity": 0.1, "curvature": 2e-4}


class ReplayError(ValueError):
    """A replay that cannot be played; the message is one line."""


def _version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "unknown"


@dataclass(frozen=True)
class Checkpoint:
    tick: int
    hash: str
    state: dict = field(compare=False)


@dataclass(frozen=True)
class Replay:
    """A recorded run (see the module docstring for every field)."""

    level_file: str
    level_name: str
    level_hash: str
    inputs: tuple[tuple[int, TickInput], ...]
    ticks: int
    outcome: str
    checkpoints: tuple[Checkpoint, ...]
    checkpoint_every: int = DEFAULT_EVERY
    seed: int = 0
    fixed_step: float = TICK
    substeps: int = DEFAULT_SUBSTEPS
    pymunk_version: str = pymunk.version
    game_version: str = field(default_factory=lambda: _version("springline"))
    numpy_version: str = np.__version__

    def to_dict(self) -> dict:
        return {
            "format": FORMAT_NAME,
            "version": f"{FORMAT_VERSION[0]}.{FORMAT_VERSION[1]}",
            "level": {"file": self.level_file, "name": self.level_name, "content_hash": self.level_hash},
            "pymunk": self.pymunk_version,
            "game": self.game_version,
            "numpy": self.numpy_version,
            "fixed_step": self.fixed_step,
            "substeps": self.substeps,
            "seed": self.seed,
            "ticks": self.ticks,
            "outcome": self.outcome,
            "inputs": [_input_dict(tick, value) for tick, value in self.inputs],
            "checkpoint_every": self.checkpoint_every,
            "checkpoints": [{"tick": c.tick, "hash": c.hash, "state": c.state} for c in self.checkpoints],
        }

    def tick_inputs(self) -> Callable[[int], TickInput]:
        """A function from tick to that tick's input (``held`` carried between entries)."""
        by_tick = dict(self.inputs)
        held: list[frozenset] = [frozenset()]

        def at(tick: int) -> TickInput:
            entry = by_tick.get(tick)
            if entry is None:
                return TickInput(held=held[0])
            held[0] = entry.held
            return entry

        return at


def _input_dict(tick: int, value: TickInput) -> dict:
    return {
        "tick": tick,
        "held": sorted(value.held),
        "pressed": sorted(value.pressed),
        "strokes": [_stroke_dict(s) for s in value.strokes],
    }


def _stroke_dict(stroke: Stroke) -> dict:
    entry: dict = {"points": [[x, y] for x, y in stroke.points], "n_arcs": stroke.n_arcs}
    if stroke.fit is not None:
        fit = stroke.fit
        entry["fit"] = {
            "origin": list(fit.origin), "theta0": fit.theta0,
            "curvatures": list(fit.curvatures), "lengths": list(fit.lengths),
        }
    return entry


# ------------------------------------------------------------------ read
def _finite(value: Any) -> bool:
    """A JSON number that is a finite float (an integer too large for a float is not)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    return abs(value) <= sys.float_info.max if isinstance(value, int) else math.isfinite(value)


def _need(data: dict, key: str, kind, where: str = "") -> Any:
    if key not in data:
        raise ReplayError(f"replay is missing {where}{key}")
    value = data[key]
    if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
        raise ReplayError(f"replay {where}{key} must be a whole number")
    if kind is float and not _finite(value):
        raise ReplayError(f"replay {where}{key} must be a number")
    if kind in (str, list, dict) and not isinstance(value, kind):
        raise ReplayError(f"replay {where}{key} must be a {kind.__name__}")
    return value


def _numbers(values: Any, size: int | None = None) -> bool:
    return (
        isinstance(values, list)
        and (size is None or len(values) == size)
        and all(_finite(v) for v in values)
    )


def _check_state(state: dict, where: str) -> None:
    bodies, ropes = state.get("bodies"), state.get("ropes")
    if not isinstance(state.get("phase"), str):
        raise ReplayError(f"replay {where}.phase must be text")
    if not isinstance(bodies, list) or not all(_numbers(body, 6) for body in bodies):
        raise ReplayError(f"replay {where}.bodies must list [x, y, angle, vx, vy, w] per body")
    if not isinstance(ropes, dict) or not all(_numbers(k) for k in ropes.values()):
        raise ReplayError(f"replay {where}.ropes must map anchors to lists of curvatures")


def is_level_file_name(name: str) -> bool:
    """Whether ``name`` names a file of the levels folder: a plain ``*.json`` name, no folder, not hidden."""
    return (
        0 < len(name) <= 255 and name.endswith(".json") and not name.startswith(".")
        and not any(c in name for c in "/\\\0")
    )


def _stroke(raw: dict) -> Stroke:
    """The stroke of a replay entry; InputError (one line) for anything the game would not have recorded."""
    if len(raw["points"]) > MAX_STROKE_POINTS:
        raise InputError(f"a stroke has at most {MAX_STROKE_POINTS} points")
    low, high = RANGES["coordinate"]
    points = tuple((p[0], p[1]) for p in raw["points"])
    for p in points:
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in p):
            raise InputError("stroke points must be numbers")
        if not all(low <= v <= high for v in p):
            raise InputError(f"stroke points must lie from {low:g} to {high:g} px")
    n_arcs = raw.get("n_arcs")
    if n_arcs is not None and (isinstance(n_arcs, bool) or not isinstance(n_arcs, int) or not 1 <= n_arcs <= MAX_ARCS):
        raise InputError(f"a stroke's n_arcs must be a whole number from 1 to {MAX_ARCS}")
    return Stroke(points, n_arcs, _fit(raw["fit"]) if "fit" in raw else None)


def _fit(raw: Any) -> ArcFit:
    """A stroke's recorded fit; InputError (one line) for anything the game would not have recorded."""
    if not isinstance(raw, dict):
        raise InputError("a stroke's fit must be an object")
    origin, curvatures, lengths = raw.get("origin"), raw.get("curvatures"), raw.get("lengths")
    if not isinstance(origin, list) or not isinstance(curvatures, list) or not isinstance(lengths, list):
        raise InputError("a stroke's fit needs origin, curvatures and lengths as lists")
    if not 1 <= len(lengths) <= MAX_ARCS:
        raise InputError(f"a stroke's fit has 1 to {MAX_ARCS} arcs")
    numbers = [*origin, raw.get("theta0"), *curvatures, *lengths]
    if not all(_finite(v) for v in numbers):
        raise InputError("a stroke's fit must hold finite numbers")
    low, high = RANGES["coordinate"]
    if not all(low <= v <= high for v in origin):
        raise InputError(f"a stroke's fit must start from {low:g} to {high:g} px")
    if not all(0.0 < v <= high - low for v in lengths):
        raise InputError(f"a stroke's fit has arc lengths above 0 and at most {high - low:g} px")
    if not all(abs(v) <= MAX_FIT_CURVATURE for v in curvatures):
        raise InputError(f"a stroke's fit has curvatures of at most {MAX_FIT_CURVATURE:g} 1/px")
    return ArcFit(tuple(origin), raw["theta0"], tuple(curvatures), tuple(lengths))


def replay_from_dict(data: Any) -> Replay:
    """Validate a parsed replay; raises :class:`ReplayError` naming the first problem."""
    if not isinstance(data, dict) or data.get("format") != FORMAT_NAME:
        raise ReplayError(f'not a replay file (expected "format": "{FORMAT_NAME}")')
    version = str(data.get("version", ""))
    if version.split(".")[0] != str(FORMAT_VERSION[0]):
        raise ReplayError(f"replay format {version or '?'} is not supported (this game reads {FORMAT_VERSION[0]}.x)")
    level = _need(data, "level", dict)
    inputs = []
    previous = -1
    for i, entry in enumerate(_need(data, "inputs", list)):
        where = f"inputs[{i}]."
        if not isinstance(entry, dict):
            raise ReplayError(f"replay inputs[{i}] must be an object")
        tick = _need(entry, "tick", int, where)
        if tick <= previous:
            raise ReplayError(f"replay {where}tick must increase")
        previous = tick
        strokes = []
        raw_strokes = entry.get("strokes", [])
        if not isinstance(raw_strokes, list):
            raise ReplayError(f"replay {where}strokes must be a list")
        for j, raw in enumerate(raw_strokes):
            if not isinstance(raw, dict) or not isinstance(raw.get("points"), list):
                raise ReplayError(f"replay {where}strokes[{j}] must hold a list of points")
            try:
                strokes.append(_stroke(raw))
            except (InputError, TypeError, IndexError, KeyError) as error:
                raise ReplayError(f"replay {where}strokes[{j}]: {error}") from None
        try:
            held, pressed = entry.get("held", []), entry.get("pressed", [])
            if not isinstance(held, list) or not isinstance(pressed, list):
                raise InputError(f"held and pressed must list keys ({', '.join(KEYS)})")
            inputs.append((tick, TickInput(frozenset(held), frozenset(pressed), tuple(strokes))))
        except (InputError, TypeError) as error:
            raise ReplayError(f"replay {where[:-1]}: {error}") from None
    checkpoints = []
    for i, raw in enumerate(_need(data, "checkpoints", list)):
        where = f"checkpoints[{i}]."
        if not isinstance(raw, dict):
            raise ReplayError(f"replay checkpoints[{i}] must be an object")
        state = _need(raw, "state", dict, where)
        _check_state(state, f"{where}state")
        checkpoints.append(Checkpoint(_need(raw, "tick", int, where), _need(raw, "hash", str, where), state))
    outcome = _need(data, "outcome", str)
    if outcome not in ("won", "lost", "unfinished"):
        raise ReplayError("replay outcome must be won, lost or unfinished")
    replay = Replay(
        level_file=_need(level, "file", str, "level."),
        level_name=str(level.get("name", "")),
        level_hash=_need(level, "content_hash", str, "level."),
        inputs=tuple(inputs),
        ticks=_need(data, "ticks", int),
        outcome=outcome,
        checkpoints=tuple(checkpoints),
        checkpoint_every=_need(data, "checkpoint_every", int),
        seed=_need(data, "seed", int),
        fixed_step=_need(data, "fixed_step", float),
        substeps=_need(data, "substeps", int),
        pymunk_version=str(data.get("pymunk", "unknown")),
        game_version=str(data.get("game", "unknown")),
        numpy_version=str(data.get("numpy", "unknown")),
    )
    if not is_level_file_name(replay.level_file):
        raise ReplayError("replay level.file must be the file name of a level (like 01_first_swing.json), no folder")
    if not 0 <= replay.seed < 2**63:
        raise ReplayError("replay seed must be from 0 to 2**63 - 1")
    if replay.checkpoint_every < 1:
        raise ReplayError("replay checkpoint_every must be at least 1")
    last_input = replay.inputs[-1][0] if replay.inputs else 0
    if replay.ticks > last_input + 1 + MAX_IDLE_TICKS:
        raise ReplayError(
            f"replay ticks must be at most {MAX_IDLE_TICKS} past its last input (tick {last_input})"
        )
    ticks = [c.tick for c in replay.checkpoints]
    if replay.ticks < 0 or any(t > replay.ticks for t in ticks):
        raise ReplayError("replay checkpoints lie beyond its last tick")
    if ticks != sorted(set(ticks)) or (ticks and ticks[-1] != replay.ticks):
        raise ReplayError("replay checkpoints must increase and end at its last tick")
    return replay


def load_replay(path: str | os.PathLike) -> Replay:
    """Read a replay file; one-line :class:`ReplayError` on any problem."""
    return load_json(path, ReplayError, "replay", replay_from_dict)


def default_replays_dir() -> pathlib.Path:
    """``tests/replays/`` of the checkout, where the levels' solution replays are kept."""
    return default_levels_dir().parent / "tests" / "replays"


def solution_replays(level_file: str, folder: str | os.PathLike | None = None) -> tuple[list[Replay], list[str]]:
    """The replays of the level file named ``level_file`` in ``folder`` (default :func:`default_replays_dir`).

    Returns the replays, in file-name order, and the one-line errors of the
    replay files that could not be read (they are skipped).
    """
    root = pathlib.Path(folder) if folder is not None else default_replays_dir()
    found, problems = [], []
    for path in sorted(root.glob("*.json")):
        try:
            replay = load_replay(path)
        except ReplayError as error:
            problems.append(str(error))
            continue
        if replay.level_file == level_file:
            found.append(replay)
    return found, problems


def save_replay(replay: Replay, path: str | os.PathLike) -> None:
    """Write ``replay`` atomically."""
    write_text_atomic(path, json.dumps(replay.to_dict(), separators=(",", ":"), allow_nan=False) + "\n")


# -------------------------------------------------------------- recording
class Recorder:
    """Steps a world and records its input and checkpoints.

    Parameters
    ----------
    world : World
        A fresh world (tick 0).
    level_file : str
        The level's file name in ``levels/``.
    every : int
        Checkpoint interval K (ticks).
    """

    def __init__(self, world: World, level_file: str, *, every: int = DEFAULT_EVERY):
        if world.tick != 0:
            raise ReplayError("record from a fresh world")
        self.world = world
        self.level_file = level_file
        self.every = int(every)
        self.inputs: list[tuple[int, TickInput]] = []
        self.checkpoints: list[Checkpoint] = []
        self._held: frozenset = frozenset()

    def step(self, tick_input: TickInput) -> list:
        """Step the world under ``tick_input`` and record it (each stroke that made a rope with its fit)."""
        tick = self.world.tick
        events = self.world.step(tick_input)
        if tick_input.held != self._held or tick_input.pressed or tick_input.strokes:
            taken = tuple(e.stroke for e in events if e.stroke is not None)
            self.inputs.append((tick, replace(tick_input, strokes=taken)))
            self._held = tick_input.held
        if self.world.tick % self.every == 0:
            self._checkpoint()
        return events

    def _checkpoint(self) -> None:
        world = self.world
        if not self.checkpoints or self.checkpoints[-1].tick != world.tick:
            self.checkpoints.append(Checkpoint(world.tick, world.state_hash(), world.snapshot()))

    def finish(self) -> Replay:
        """The replay of everything stepped so far."""
        self._checkpoint()
        world = self.world
        return Replay(
            level_file=self.level_file,
            level_name=world.level.name,
            level_hash=world.level.content_hash,
            inputs=tuple(self.inputs),
            ticks=world.tick,
            outcome=world.outcome,
            checkpoints=tuple(self.checkpoints),
            checkpoint_every=self.every,
            seed=world.seed,
            substeps=world.substeps,
        )


def rerecord(replay: Replay, level: Level) -> Replay:
    """The same input recorded again on this machine and code (fresh hashes and states).

    For when the simulation changed on purpose (its default substep count
    included: the new replay is recorded at :data:`DEFAULT_SUBSTEPS`, whatever
    the old one's): the new replay may end differently, which the caller must check.
    """
    check_level(replay, level)
    recorder = Recorder(World(level, seed=replay.seed), replay.level_file, every=replay.checkpoint_every)
    input_at = replay.tick_inputs()
    for tick in range(replay.ticks):
        recorder.step(input_at(tick))
    return recorder.finish()


# ---------------------------------------------------------------- playing
@dataclass(frozen=True)
class Verification:
    """What playing a replay showed.

    Attributes
    ----------
    outcome, ticks, state_hash : the run's result
    ok : bool
        Outcome as recorded and every checkpoint exact or within tolerance.
    exact : bool
        Every checkpoint hash matched bit for bit.
    first_hash_mismatch : int or None
        First tick whose hash differed.
    first_failure : int or None
        First tick beyond tolerance (or the last tick when only the outcome differs).
    reason : str
        Why it failed, one line ("" when ok).
    """

    outcome: str
    ticks: int
    state_hash: str
    ok: bool
    exact: bool
    first_hash_mismatch: int | None
    first_failure: int | None
    reason: str


def _gap(now, then) -> float:
    # a hostile recorded state may hold 1e308: its gap is inf (a failure), not an overflow warning
    with np.errstate(over="ignore"):
        return float(np.max(np.abs(np.subtract(now, then))))


def state_departure(recorded: dict, state: dict) -> str:
    """``""`` when ``state`` is within :data:`TOLERANCE` of ``recorded``, else which quantity departs and by how much."""
    if recorded.get("phase") != state["phase"]:
        return f"phase is {state['phase']}, recorded {recorded.get('phase')}"
    bodies, was = state["bodies"], recorded["bodies"]
    if len(bodies) != len(was):
        return f"{len(bodies)} bodies, recorded {len(was)}"
    limits = [("position", 0, 2), ("angle", 2, 3), ("velocity", 3, 5), ("angular_velocity", 5, 6)]
    for index, (now, then) in enumerate(zip(bodies, was)):
        for name, lo, hi in limits:
            gap = _gap(now[lo:hi], then[lo:hi])
            if not gap <= TOLERANCE[name]:
                return f"body {index} {name} departs by {gap:.3g} (tolerance {TOLERANCE[name]:g})"
    ropes, were = state["ropes"], recorded["ropes"]
    if sorted(ropes) != sorted(were):
        return f"ropes on anchors {sorted(ropes)}, recorded {sorted(were)}"
    for key in ropes:
        if len(ropes[key]) != len(were[key]):
            return f"rope {key} has {len(ropes[key])} arcs, recorded {len(were[key])}"
        gap = _gap(ropes[key], were[key]) if ropes[key] else 0.0
        if not gap <= TOLERANCE["curvature"]:
            return f"rope {key} curvature departs by {gap:.3g} 1/px (tolerance {TOLERANCE['curvature']:g})"
    return ""


def check_step(replay: Replay) -> None:
    """Refuse a replay recorded with another fixed step or with substeps outside 1..:data:`MAX_SUBSTEPS`."""
    if replay.fixed_step != TICK or not 1 <= replay.substeps <= MAX_SUBSTEPS:
        raise ReplayError(
            f"replay uses a step of {replay.fixed_step:.6g} s x {replay.substeps}; "
            f"this game steps {TICK:.6g} s x 1 to {MAX_SUBSTEPS}"
        )


def check_level(replay: Replay, level: Level) -> None:
    """Refuse a replay recorded against another version of the level."""
    if level.content_hash != replay.level_hash:
        raise ReplayError(
            f"the level {replay.level_file} has changed since this replay was recorded "
            f"(content hash {level.content_hash[:12]}, replay expects {replay.level_hash[:12]})"
        )


def find_level(replay: Replay, levels_dir: str | os.PathLike | None = None) -> Level:
    """Load the replay's level from ``levels_dir`` (default ``levels/``) and check it is unchanged."""
    folder = pathlib.Path(levels_dir) if levels_dir is not None else default_levels_dir()
    if not is_level_file_name(replay.level_file):
        raise ReplayError(f"{replay.level_file[:40]!r} is not the file name of a level")
    level = load_level(folder / replay.level_file)
    check_level(replay, level)
    return level


def play(replay: Replay, level: Level, *, exact: bool = False, on_tick: Callable[[World], None] | None = None) -> Verification:
    """Rebuild the world from ``level``, feed the replay's input, compare every checkpoint.

    ``on_tick`` (tests only) is called with the world after each tick.
    """
    check_step(replay)
    check_level(replay, level)
    world = World(level, seed=replay.seed, substeps=replay.substeps)
    input_at = replay.tick_inputs()
    checkpoints = {c.tick: c for c in replay.checkpoints}
    first_hash = first_fail = None
    reason = ""
    for tick in range(replay.ticks):
        world.step(input_at(tick))
        if on_tick is not None:
            on_tick(world)
        checkpoint = checkpoints.get(world.tick)
        if checkpoint is None:
            continue
        if world.state_hash() == checkpoint.hash:
            continue
        if first_hash is None:
            first_hash = world.tick
        departure = "state hash differs" if exact else state_departure(checkpoint.state, world.snapshot())
        if departure and first_fail is None:
            first_fail, reason = world.tick, f"tick {world.tick}: {departure}"
    if first_fail is None and world.outcome != replay.outcome:
        first_fail, reason = world.tick, f"outcome {world.outcome}, recorded {replay.outcome}"
    return Verification(
        world.outcome, world.tick, world.state_hash(), first_fail is None, first_hash is None, first_hash, first_fail,
        reason,
    )
