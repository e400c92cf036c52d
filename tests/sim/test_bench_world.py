"""The world benchmark runs, and a level without ropes (or with sleeping ones) does no rope work at all.

The pymunk chain it compares the ropes with is a working rope: its joints hold
it together while it swings.
"""

import math

import numpy as np

from game.bench import world as bench
from game.sim.level import SUBSTEPS


def test_no_rope_and_sleeping_ropes_take_no_rope_steps():
    assert bench.measure("no rope", 5)["rope-steps/tick"] == 0
    resting = bench.measure("20 ropes, resting", 5)
    assert resting["ropes"] == 20 and resting["rope-steps/tick"] == 0


def test_held_rope_steps_every_substep():
    held = bench.measure("1 rope, held", 3)
    assert held["ropes"] == 1 and held["rope-steps/tick"] == SUBSTEPS


def test_quick_run_prints_the_table(tmp_path, capsys):
    assert bench.main(["--quick", "--out", str(tmp_path)]) == 0
    table = capsys.readouterr().out
    assert table.count("\n|") >= 5 and "no rope" in table and "20 ropes, moving" in table
    assert "pymunk 30-body chain" in table and "level 1, held rope, pull: World.step" in table


def test_the_chain_swings_in_one_piece_within_its_length():
    space = bench.chain_space()
    pin = np.zeros(2)
    for _ in range(240):
        space.step(1.0 / 240.0)
    bodies = list(space.bodies)  # in the order they were added: from the pin outwards
    reach = max(float(np.hypot(*(np.array(body.position) - pin))) for body in bodies)
    assert len(bodies) == bench.CHAIN_LINKS
    assert reach <= (bench.CHAIN_LINKS - 0.5) * bench.CHAIN_LINK_LENGTH * 1.01
    links = [float(np.hypot(*(np.array(a.position) - np.array(b.position)))) for a, b in zip(bodies, bodies[1:])]
    assert max(links) <= bench.CHAIN_LINK_LENGTH * 1.05 and math.isfinite(sum(links))


def test_the_comparison_times_the_pull_every_substep_and_sleeping_ropes_not_at_all():
    rows = {row[0]: row for row in bench.against_chain(1, 3)}
    assert rows["pymunk 30-body chain"][3] == 1.0 and rows["pymunk 30-body chain"][2] > 0
    assert rows["level 1, held rope, pull: rope stepping"][4] == SUBSTEPS
    assert rows["20 wavy ropes, moving: World.step"][4] == 20 * SUBSTEPS
    assert rows["20 looped shipped ropes, moving: World.step"][4] == 20 * SUBSTEPS
    assert rows["100 wavy shipped ropes, moving: World.step"][4] == 100 * SUBSTEPS, "every one of 100 ropes stepped"
    assert rows["20 ropes, asleep: added to a tick"][4] == 0
