"""Small levels built in code for the world's tests."""

import copy
import math

import numpy as np
from hypothesis import strategies as st

from game.sim.level import level_from_dict

#: any JSON value (no NaN), small: what a corrupted file may hold in place of a real item
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=False) | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3),
    max_leaves=8,
)


def level_dict(**changes) -> dict:
    """A valid level: a start block on the right, a goal block on the left, one anchor above."""
    data = {
        "format": "springline-level",
        "version": "1.0",
        "name": "Test level",
        "gravity": [0.0, -900.0],
        "bounds": [0.0, 0.0, 1280.0, 720.0],
        "arcs": {"min": 1, "max": 20, "default": 6},
        "rope": {"rho_s": 0.01, "margin": 1.5, "bound": "exact", "damping": 0.02, "max_length": None},
        "blocks": [
            {"shape": "box", "center": [1000.0, 150.0], "size": [300.0, 40.0], "angle": 0.0, "friction": 0.9},
            {"shape": "polygon", "points": [[100.0, 130.0], [350.0, 130.0], [350.0, 170.0], [100.0, 170.0]]},
        ],
        "anchors": [{"position": [800.0, 500.0], "angle": None, "motion": None}],
        "character": {"start": [1000.0, 191.0], "size": [28.0, 40.0], "mass": 1.0, "hand": [0.0, 10.0],
                      "walk_speed": 120.0, "grip": 1.5},
        "goal": {"min": [120.0, 170.0], "max": [330.0, 260.0]},
        "par_time": 10.0,
    }
    data.update(changes)
    return data


def make_level(**changes):
    return level_from_dict(level_dict(**changes))


def corrupted(data: dict, path: tuple, value) -> dict:
    """A deep copy of ``data`` with the item at ``path`` (keys and indices) replaced by ``value``."""
    data = copy.deepcopy(data)
    target = data
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return data


def item_paths(data, list_items=None, prefix=()):
    """Every path (keys and indices) into nested dicts and lists, the root ``()`` first.

    ``list_items`` keeps only the first items of each list (None: all).
    """
    yield prefix
    if isinstance(data, dict):
        for key, value in data.items():
            yield from item_paths(value, list_items, prefix + (key,))
    elif isinstance(data, list):
        for index, value in enumerate(data[:list_items]):
            yield from item_paths(value, list_items, prefix + (index,))


def shaken_anchors(count: int) -> list[dict]:
    """``count`` anchors in a row 60 px apart, each shaken kinematically at its own period (a level's ``anchors``)."""
    return [{"position": [100.0 + 60.0 * i, 600.0], "angle": -math.pi / 2,
             "motion": {"amplitude": [12.0, 6.0], "period": 0.8 + 0.05 * i, "phase": 0.3 * i}} for i in range(count)]


def shaken_level(count: int):
    """A level of :func:`shaken_anchors` without blocks, its ropes damped and dragged."""
    return make_level(anchors=shaken_anchors(count), blocks=[], rope={"damping": 0.2, "drag": 1.0})


def hang_wavy_ropes(world) -> None:
    """A hanging wavy rope of 6 arcs (180 px) on every anchor of ``world``."""
    from game.sim.input import Stroke

    for i in range(len(world.level.anchors)):
        x, y = world.anchor_point(i)
        points = [(x + 15.0 * math.sin(3.0 * math.pi * t), y - 180.0 * t) for t in np.linspace(0.0, 1.0, 40)]
        assert world.add_stroke(Stroke(tuple(points), 6)).kind == "rope_made"
