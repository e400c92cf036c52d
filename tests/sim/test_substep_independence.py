"""A solution wins by its physics, not by the step size: same outcome at 4 and 32 substeps (issue 14).

Every solution replay in ``tests/replays`` is played with its own inputs in a
world of 4 and of 32 substeps per tick. Both must end the same way (after the
inputs run out the world goes on without input until the rules decide, at most
:data:`EXTRA_TICKS` ticks), and the character's speed when the hands let go
(its speed at the end of the tick before the ``let_go`` event: the hands let go
before that tick's first substep) may differ by at most 10 % of the speed at 32
substeps, or by the velocity a replay checkpoint already accepts as the same
state (``TOLERANCE["velocity"]``, 10 px/s) when 10 % is less: a character
that lets go nearly at rest (``03_down_the_well``, 5 to 14 px/s) has no
meaningful relative speed. An integrator of first order at 4 substeps of 1/240 s is within a
few per cent of its converged motion for these smooth swings; 10 % leaves
room for that and for the pymunk contacts, while a solution that needs the
coarse step's error to win (``90_editor_made`` as it was with its rope of rho_s 0.01 and margin 1.5:
about 760 px/s at 4 substeps, 200 at 32) fails it. The solution searches
(tests/replays/find_solutions.py, and the editor's own ``python -m game.app.editor.make_level``) keep
only wins that pass this at 8 %. ``python -m tests.sim.test_substep_independence``
prints the outcome and let-go speed of every replay at 4, 16 and 32 substeps.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
import sys

import pytest

from game.sim.replay import TOLERANCE, find_level, load_replay
from game.sim.world import World

ROOT = pathlib.Path(__file__).resolve().parents[2]
REPLAYS = sorted((ROOT / "tests" / "replays").glob("*.json"))
#: ticks (10 s) the world may run on without input after the replay's last tick
EXTRA_TICKS = 600
#: largest relative difference of the let-go speeds at 4 and 32 substeps
SPEED_TOLERANCE = 0.10


@dataclasses.dataclass(frozen=True)
class Run:
    """How a replay's inputs ended at one substep count.

    Attributes
    ----------
    outcome : str
        ``won``, ``lost`` or ``unfinished``.
    ticks : int
        Ticks stepped.
    let_go_tick : int or None
        The tick of the ``let_go`` event (None: the hands never let go).
    let_go_speed : float
        The character's speed (px/s) as the hands let go (NaN when they never did).
    """

    outcome: str
    ticks: int
    let_go_tick: int | None
    let_go_speed: float


def play_at(path: pathlib.Path, substeps: int) -> Run:
    """Play the replay at ``path`` with its inputs in a world of ``substeps`` substeps."""
    replay = load_replay(path)
    world = World(find_level(replay), seed=replay.seed, substeps=substeps)
    input_at = replay.tick_inputs()
    let_go_tick, let_go_speed = None, math.nan
    for tick in range(replay.ticks + EXTRA_TICKS):
        if tick >= replay.ticks and world.outcome != "unfinished":
            break
        v = world.character.velocity
        speed = math.hypot(v.x, v.y)
        events = world.step(input_at(tick))
        if let_go_tick is None and any(e.kind == "let_go" for e in events):
            let_go_tick, let_go_speed = tick, speed
    return Run(world.outcome, world.tick, let_go_tick, let_go_speed)


@pytest.mark.parametrize("path", [pytest.param(path, marks=pytest.mark.slow, id=path.name) for path in REPLAYS])
def test_a_solution_ends_the_same_and_lets_go_as_fast_at_4_and_32_substeps(path):
    coarse, fine = play_at(path, 4), play_at(path, 32)
    assert coarse.let_go_tick is not None and fine.let_go_tick is not None, "the hands never let go"
    assert coarse.outcome == fine.outcome, f"{coarse.outcome} at 4 substeps, {fine.outcome} at 32"
    gap = abs(coarse.let_go_speed - fine.let_go_speed)
    assert gap <= max(SPEED_TOLERANCE * fine.let_go_speed, TOLERANCE["velocity"]), (
        f"let-go speed {coarse.let_go_speed:.1f} px/s at 4 substeps, {fine.let_go_speed:.1f} at 32"
    )


def main() -> int:
    """Print every replay's outcome and let-go speed at 4, 16 and 32 substeps (Markdown; progress on stderr)."""
    counts = (4, 16, 32)
    print("| replay | " + " | ".join(f"{n} substeps" for n in counts) + " | speed 4 vs 32 |")
    print("|---|" + "---|" * len(counts) + "---:|")
    for path in REPLAYS:
        runs = []
        for n in counts:
            print(f"{path.name} at {n} substeps", file=sys.stderr)
            runs.append(play_at(path, n))
        cells = [f"{r.outcome} (tick {r.ticks}), {r.let_go_speed:.1f} px/s" for r in runs]
        change = (runs[0].let_go_speed - runs[-1].let_go_speed) / runs[-1].let_go_speed
        print(f"| {path.stem.removesuffix('.replay')} | " + " | ".join(cells) + f" | {change:+.1%} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
