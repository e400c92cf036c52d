"""A held rope never gains energy while nothing drives it (issue 14).

Level 1's solution inputs are played, at 4 substeps, with the character's mass,
the rope's ``rho_s`` and its stiffness margin changed. During the pull (phase
``pulled``: the hand holds the rope's tip, the anchor is static, the feet
neither walk nor grip) no force does work on the system of ropes and bodies
except gravity, which is in the energy; the rope's internal friction only takes
energy away. So the total :meth:`World.energy` (every rope's kinetic + elastic +
gravity, every dynamic body's kinetic + gravity) may not rise from one tick to
the next, except by what pymunk's own integrator adds to a body in free flight:
moving the body by its velocity before gravity updates it gains exactly
``m g^2 h^2 / 2`` per substep of ``h`` (``m`` the character's mass), plus
``1e-6 m |g| H`` (``H`` the level's height) for rounding and solver
tolerances. No rope may snap back to its drawn shape and nothing may turn
non-finite.

The quick run tries two corners of the grid; the whole grid (character masses
0.1 to 100, ``rho_s`` 0.0002 and 0.01, margins 1.01, 1.5 and 7.5) runs when
``CI=true`` or ``SPRINGLINE_LONG_TESTS=1``. ``python -m tests.sim.test_held_rope_energy``
prints, per case, the largest rise measured.
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import sys

import numpy as np
import pytest

from game.sim.level import TICK, Level, load_level
from game.sim.replay import load_replay
from game.sim.rules import PULLED
from game.sim.world import World

ROOT = pathlib.Path(__file__).resolve().parents[2]
LEVEL = ROOT / "levels" / "01_first_swing.json"
REPLAY = ROOT / "tests" / "replays" / "01_first_swing.replay.json"
SUBSTEPS = 4
MASSES = (0.1, 1.0, 10.0, 100.0)
RHO_S = (0.0002, 0.01)
MARGINS = (1.01, 1.5, 7.5)
#: (mass, rho_s, margin) of the quick loop: the heaviest body on the level's
#: light rope at a barely stable margin, a unit body on it at a moderate one, and
#: the lightest body on the heavy rope, which the ground holds back while the
#: rope pulls (the tips must be put back on the hands in the same substep)
QUICK = ((100.0, 0.0002, 1.01), (1.0, 0.0002, 1.5), (0.1, 0.01, 7.5))
LONG = os.environ.get("CI") == "true" or os.environ.get("SPRINGLINE_LONG_TESTS") == "1"
#: the solution's pull lasts 70 ticks; a run with far fewer did not test a pull
MIN_PULL_TICKS = 60


@dataclasses.dataclass(frozen=True)
class PullEnergy:
    """What one run showed during its pull.

    Attributes
    ----------
    largest_rise : float
        Largest rise of the total energy from one tick to the next while the
        tip was held (mass px^2/s^2; negative when it only fell).
    rise_tick : int
        The tick that ended with that rise.
    allowed : float
        The largest rise the bound allows in one tick.
    scale : float
        ``m |g| H`` of the level, to read ``largest_rise`` in.
    pull_ticks : int
        Ticks stepped in the pull with the tip held.
    snaps : tuple of int
        Ticks of ``rope_snapped`` events up to the end of the pull.
    finite : bool
        Energy, bodies and ropes stayed finite through the pull.
    """

    largest_rise: float
    rise_tick: int
    allowed: float
    scale: float
    pull_ticks: int
    snaps: tuple[int, ...]
    finite: bool


def modified_level(mass: float, rho_s: float, margin: float) -> Level:
    """Level 1 with the character's mass, the rope's ``rho_s`` and its stiffness margin replaced."""
    level = load_level(LEVEL)
    return level.with_changes(
        character=dataclasses.replace(level.character, mass=mass),
        rope=dataclasses.replace(level.rope, rho_s=rho_s, margin=margin),
    )


def _finite(world: World) -> bool:
    body = world.character
    numbers = [world.energy(), *body.position, *body.velocity]
    return bool(np.isfinite(numbers).all()) and all(
        np.isfinite(rope.curvatures).all() and np.isfinite(rope.rates).all() for rope in world.ropes.values()
    )


def pull_energy(mass: float, rho_s: float, margin: float) -> PullEnergy:
    """Play level 1's solution inputs on the modified level until the hands let go."""
    level = modified_level(mass, rho_s, margin)
    replay = load_replay(REPLAY)
    world = World(level, seed=replay.seed, substeps=SUBSTEPS)
    input_at = replay.tick_inputs()
    g = math.hypot(*level.gravity)
    h = TICK / SUBSTEPS
    scale = mass * g * (level.bounds[3] - level.bounds[1])
    allowed = SUBSTEPS * 0.5 * mass * (g * h) ** 2 + 1e-6 * scale
    rise, rise_tick, pull_ticks, snaps, finite = -math.inf, -1, 0, [], True
    before = world.energy()
    for tick in range(replay.ticks):
        events = world.step(input_at(tick))
        after = world.energy()
        snapped = [e.tick for e in events if e.kind == "rope_snapped"]
        snaps += snapped
        # The release tick counts from the energy before it: its action press
        # takes the feet off before its first substep, so all of it is pull.
        if world.phase == PULLED:
            finite = finite and _finite(world)
            if world.links and not snapped:
                pull_ticks += 1
                if after - before > rise:
                    rise, rise_tick = after - before, world.tick
        elif pull_ticks:
            break
        before = after
    return PullEnergy(rise, rise_tick, allowed, scale, pull_ticks, tuple(snaps), finite)


GRID = [(m, r, k) for m in MASSES for r in RHO_S for k in MARGINS]


def _case(cell):
    marks = []
    if cell not in QUICK:
        marks = [pytest.mark.slow, pytest.mark.skipif(not LONG, reason="the whole grid: CI=true or SPRINGLINE_LONG_TESTS=1")]
    return pytest.param(*cell, marks=marks, id=f"m{cell[0]:g}-rho{cell[1]:g}-margin{cell[2]:g}")


@pytest.mark.parametrize("mass, rho_s, margin", [_case(cell) for cell in GRID])
def test_a_held_rope_never_gains_energy_during_the_pull(mass, rho_s, margin):
    result = pull_energy(mass, rho_s, margin)
    assert result.finite, "the pull turned non-finite"
    assert not result.snaps, f"ropes snapped at ticks {result.snaps}"
    assert result.pull_ticks >= MIN_PULL_TICKS, f"only {result.pull_ticks} ticks of pull with the tip held"
    assert result.largest_rise <= result.allowed, (
        f"energy rose by {result.largest_rise:.4g} ({result.largest_rise / result.scale:.3g} m|g|H) at tick "
        f"{result.rise_tick}; allowed {result.allowed:.4g}"
    )


def main() -> int:
    """Print the largest rise of every case of the grid as a Markdown table (progress on stderr)."""
    print("| mass | rho_s | margin | largest rise | in m g H | allowed | at tick | pull ticks | snaps | finite | passes |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|")
    for mass, rho_s, margin in GRID:
        print(f"m={mass:g} rho_s={rho_s:g} margin={margin:g}", file=sys.stderr)
        r = pull_energy(mass, rho_s, margin)
        passes = r.finite and not r.snaps and r.pull_ticks >= MIN_PULL_TICKS and r.largest_rise <= r.allowed
        print(
            f"| {mass:g} | {rho_s:g} | {margin:g} | {r.largest_rise:.4g} | {r.largest_rise / r.scale:.3g} | "
            f"{r.allowed:.4g} | {r.rise_tick} | {r.pull_ticks} | {','.join(map(str, r.snaps)) or '-'} | "
            f"{'yes' if r.finite else 'NO'} | {'yes' if passes else 'no'} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
