"""Random strokes and key sequences over 2000 ticks: the world never raises and never holds a NaN."""

import math

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from game.sim.input import KEYS, Stroke, TickInput
from game.sim.world import World

from .helpers import make_level

TICKS = 2000
# cheap ropes (few arcs, strongly damped so they soon sleep) keep 2000 ticks affordable
LEVEL = make_level(arcs={"min": 1, "max": 4, "default": 3}, rope={"rho_s": 0.001, "damping": 0.5})
ANCHOR = LEVEL.anchors[0].position
HAND = (1000.0, 201.0)

coordinate = st.floats(-200.0, 1500.0, allow_nan=False, allow_infinity=False)
jitter = st.floats(-40.0, 40.0, allow_nan=False, allow_infinity=False)


@st.composite
def strokes(draw):
    count = draw(st.integers(1, 25))
    near_anchor = draw(st.booleans())
    start = (ANCHOR[0] + draw(jitter), ANCHOR[1] + draw(jitter)) if near_anchor else (draw(coordinate), draw(coordinate))
    middle = [(draw(coordinate), draw(coordinate)) for _ in range(count)]
    end = [(HAND[0] + draw(jitter), HAND[1] + draw(jitter))] if draw(st.booleans()) else []
    n_arcs = draw(st.one_of(st.none(), st.integers(-1, 6)))
    return Stroke(tuple([start] + middle + end), n_arcs)


events = st.lists(
    st.tuples(
        st.integers(0, TICKS - 1),
        st.one_of(
            st.tuples(st.just("stroke"), strokes()),
            st.tuples(st.just("press"), st.sampled_from(KEYS)),
            st.tuples(st.just("hold"), st.frozensets(st.sampled_from(("left", "right")))),
        ),
    ),
    max_size=30,
)

_LOOP = tuple(
    (ANCHOR[0] + (HAND[0] - ANCHOR[0]) * t - 40.0 * math.sin(4 * math.pi * t),
     ANCHOR[1] + (HAND[1] - ANCHOR[1]) * t + 40.0 * (1 - math.cos(4 * math.pi * t)))
    for t in np.linspace(0.0, 1.0, 60)
)


def _inputs(program):
    by_tick: dict[int, list] = {}
    for tick, event in program:
        by_tick.setdefault(tick, []).append(event)
    held = frozenset()
    for tick in range(TICKS):
        pressed, drawn = set(), []
        for kind, value in by_tick.get(tick, ()):
            if kind == "stroke":
                drawn.append(value)
            elif kind == "press":
                pressed.add(value)
            else:
                held = value
        yield TickInput(held, frozenset(pressed), tuple(drawn))


def _finite(world):
    for body in world.bodies():
        values = (*body.position, body.angle, *body.velocity, body.angular_velocity)
        if not all(math.isfinite(v) for v in values):
            return False
    return all(np.all(np.isfinite(r.curvatures)) and np.all(np.isfinite(r.rates)) for r in world.ropes.values())


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(events)
@example([(0, ("stroke", Stroke(_LOOP, 4))), (10, ("hold", frozenset({"right"}))), (60, ("hold", frozenset())),
          (70, ("press", "action")), (100, ("press", "action")), (400, ("press", "retry")),
          (401, ("stroke", Stroke(_LOOP, 2))), (402, ("press", "action"))])
def test_random_play_never_raises_and_never_makes_nan(program):
    world = World(LEVEL)
    for tick_input in _inputs(program):
        world.step(tick_input)
        assert _finite(world), f"non-finite state at tick {world.tick}"
    assert world.tick == TICKS
    assert len(world.state_hash()) == 64
