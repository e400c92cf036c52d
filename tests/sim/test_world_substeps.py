"""The world's substep count is a constructor parameter and every tick really takes that many substeps.

pymunk moves each body by its velocity before gravity updates that velocity,
so ``n`` substeps of ``h = T / n`` from rest drop a body by
``g h^2 n (n - 1) / 2 = g T^2 (n - 1) / (2 n)`` in one tick ``T``: the first
tick's drop names ``n`` exactly (up to rounding).
"""

import pytest

from game.sim.level import DEFAULT_SUBSTEPS, TICK
from game.sim.world import World

from .helpers import make_level

#: the character starts 200 px above its block: the whole first tick is free fall
AIRBORNE = {"start": [1000.0, 391.0], "size": [28.0, 40.0], "mass": 1.0, "hand": [0.0, 10.0],
            "walk_speed": 120.0, "grip": 1.5}


@pytest.mark.parametrize("substeps", [1, DEFAULT_SUBSTEPS, 8])
def test_one_tick_falls_as_far_as_its_substep_count_says(substeps):
    world = World(make_level(character=AIRBORNE), substeps=substeps)
    assert world.substeps == substeps
    y0 = world.character.position.y
    world.step()
    drop = y0 - world.character.position.y
    assert drop == pytest.approx(900.0 * TICK**2 * (substeps - 1) / (2 * substeps), rel=1e-12, abs=1e-12)


def test_a_world_is_built_at_the_default_substeps_unless_asked():
    assert World(make_level()).substeps == DEFAULT_SUBSTEPS == 4


@pytest.mark.parametrize("substeps", [0, -3])
def test_a_world_refuses_fewer_than_one_substep(substeps):
    with pytest.raises(ValueError, match="at least 1 substep"):
        World(make_level(), substeps=substeps)
