"""The world benchmark runs, and a level without ropes (or with sleeping ones) does no rope work at all."""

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
