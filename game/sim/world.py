"""The world: a level's pymunk space and its ropes, advanced at a fixed step.

One :meth:`World.step` is one tick of :data:`~game.sim.level.TICK` = 1/60 s:
the tick's input is applied (strokes become ropes, keys move the phase
machine of :mod:`game.sim.rules`), then :attr:`World.substeps` equal
substeps (:data:`~game.sim.level.DEFAULT_SUBSTEPS` = 4 of 1/240 s unless
asked) each advance, in this order, the kinematic anchors, the
character's feet, the tip-constraint forces found so far (onto the character
here, onto the ropes inside their step), the clamp reactions onto dynamic
anchors, the pymunk space, every awake rope (one batched solver call per arc
count), and the tip impulses with their position correction; last, the rules
look for a win or a loss. Nothing reads the clock or a global random
source: the same level and inputs give the same state bit for bit (pymunk
single-threaded, fixed step). The only generator is :attr:`World.rng`, seeded
at construction and part of the state hash.

A retry rebuilds the whole space from the level (pymunk's contact caches make
a restored copy diverge), so every attempt starts from the same state; the
tick counter keeps counting across attempts.
"""

from __future__ import annotations

import hashlib
import math
import operator
import struct
from dataclasses import replace

import numpy as np
import pymunk

from game.solver.dynamics.contact import Obstacles

from . import rope as rope_module
from .contact_query import ROPE_RADII
from .rope_step import RopeStepper
from .coupling import BATCH_FROM, AnchorPoint, BodyReader, TipLink
from .input import NO_INPUT, Stroke, TickInput
from .level import DEFAULT_SUBSTEPS, TICK, Level
from .rope_maker import RopeRefused, make_rope
from .rules import PULLED, Event, Rules
from .settling import air_drag

#: collision category of the character (ropes have no shapes: they collide with nothing)
CHARACTER_CATEGORY = 0b10
#: friction of the character's box against blocks
CHARACTER_FRICTION = 0.9
#: a body's velocity setter itself: ``body.velocity = v`` goes first through pymunk's ``__setattr__`` (a
#: typing mixin that only passes it on), which costs as much again, for every moving anchor every substep
_SET_VELOCITY = pymunk.Body.velocity.fset


def _on_law(anchor, t: float) -> tuple[float, float]:
    """Where a moving anchor is ``t`` s into an attempt (px): its position plus amplitude x sin(2 pi t / period + phase)."""
    motion = anchor.motion
    return _law(anchor.position, motion.amplitude, motion.period, motion.phase, t, math)


def _law(position, amplitude, period, phase, t: float, trig) -> tuple:
    """:func:`_on_law` of floats (``trig`` ``math``) or of arrays, x and y rows (``trig`` ``numpy``): the same operations."""
    s = trig.sin(2.0 * math.pi * t / period + phase)
    return position[0] + amplitude[0] * s, position[1] + amplitude[1] * s


class _MovingAnchors:
    """A level's moving anchors and their kinematic bodies, for :func:`_on_law` of all of them at once."""

    def __init__(self, anchors, bodies):
        pairs = [(anchor, body) for anchor, body in zip(anchors, bodies) if anchor.motion is not None]
        # each law's numbers, not the level's Anchor: a World must deep-copy (the solution searches branch
        # on copies) and a level's ``extra`` mappings do not
        self._laws = [(tuple(a.position), tuple(a.motion.amplitude), a.motion.period, a.motion.phase) for a, _ in pairs]
        self.bodies = [body for _, body in pairs]
        self._reader = BodyReader(self.bodies)
        self._position = np.array([law[0] for law in self._laws], dtype=float).reshape(-1, 2).T
        self._amplitude = np.array([law[1] for law in self._laws], dtype=float).reshape(-1, 2).T
        self._period = np.array([law[2] for law in self._laws], dtype=float)
        self._phase = np.array([law[3] for law in self._laws], dtype=float)

    def velocities(self, space: pymunk.Space, t: float, h: float) -> list:
        """Each body's velocity that lands it on its law at ``t`` from where it is now, over ``h`` s.

        From :data:`~game.sim.coupling.BATCH_FROM` anchors on, one batched read and numpy; below, each body.
        """
        if len(self.bodies) < BATCH_FROM:
            velocities = []
            for law, body in zip(self._laws, self.bodies):
                target, (x, y) = _law(*law, t, math), body.position
                velocities.append(((target[0] - x) / h, (target[1] - y) / h))
            return velocities
        x, y = self._reader.read(space)[:, :2].T
        tx, ty = _law(self._position, self._amplitude, self._period, self._phase, t, np)
        return np.stack(((tx - x) / h, (ty - y) / h), axis=1).tolist()


class World:
    """A running level.

    Parameters
    ----------
    level : Level
    seed : int
        Seed of :attr:`rng`.
    substeps : int
        Substeps per tick (at least 1), each of ``TICK / substeps``.
    contact : bool
        The ropes touch the blocks (the default, what the game plays: game/sim/README.md).

    Attributes
    ----------
    tick : int
        Ticks stepped since construction (across retries).
    attempt : int
        Number of retries so far.
    attempt_tick : int
        Ticks since the current attempt started (the level timer).
    events : list of Event
        Events of the last tick.
    """

    def __init__(self, level: Level, *, seed: int = 0, substeps: int = DEFAULT_SUBSTEPS, contact: bool = True):
        if operator.index(substeps) < 1:
            raise ValueError(f"a world needs at least 1 substep per tick (got {substeps})")
        self.level = level
        self.seed = int(seed)
        self.substeps = operator.index(substeps)
        self.contact = bool(contact)
        self.rng = np.random.default_rng(self.seed)
        self.tick = 0
        self.attempt = 0
        self.events: list[Event] = []
        self._build()

    # ------------------------------------------------------------- building
    def _build(self) -> None:
        level = self.level
        space = pymunk.Space(threaded=False)
        space.gravity = level.gravity
        space.iterations = 20
        space.sleep_time_threshold = 0.5
        blocks = []
        for block in level.blocks:
            shape = pymunk.Poly(space.static_body, block.vertices)
            shape.friction = block.friction
            space.add(shape)
            blocks.append(shape)
        self.anchor_bodies: list[pymunk.Body] = []
        for anchor in level.anchors:
            if anchor.motion is None:
                body = space.static_body
            else:
                body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
                # on its motion law from the start, already moving as over the first substep:
                # a body started at rest elsewhere would jerk every rope on it
                h = TICK / self.substeps
                body.position = _on_law(anchor, 0.0)
                later = _on_law(anchor, h)
                body.velocity = ((later[0] - body.position.x) / h, (later[1] - body.position.y) / h)
                space.add(body)
            self.anchor_bodies.append(body)
        self._moving_anchors = _MovingAnchors(level.anchors, self.anchor_bodies)
        c = level.character
        body = pymunk.Body(c.mass, math.inf)
        body.position = c.start
        shape = pymunk.Poly.create_box(body, c.size, radius=1.0)
        shape.friction = CHARACTER_FRICTION
        shape.filter = pymunk.ShapeFilter(categories=CHARACTER_CATEGORY)
        space.add(body, shape)
        self.space = space
        self.character = body
        self.character_shape = shape
        self.ropes: dict[int, rope_module.Rope] = {}
        self.links: dict[int, TipLink] = {}
        self.rules = Rules(level)
        self.attempt_tick = 0
        self._time = 0.0
        self._snapped: list[int] = []
        self._stepper = RopeStepper(contact=self.contact, exclude=CHARACTER_CATEGORY, fixed=blocks if self.contact else ())
        # with contact a stroke whose rope would pass through a block is refused
        self._blocks = None
        if self.contact and level.blocks:
            self._blocks = Obstacles.of([b.vertices for b in level.blocks], [b.friction for b in level.blocks])

    def retry(self) -> None:
        """Start the level again (a fresh space; the tick counter goes on)."""
        self.attempt += 1
        self._build()

    # ---------------------------------------------------------------- state
    @property
    def phase(self) -> str:
        return self.rules.phase

    @property
    def outcome(self) -> str:
        """``"won"``, ``"lost"`` or ``"unfinished"``."""
        return self.rules.phase if self.rules.finished else "unfinished"

    @property
    def hand(self) -> np.ndarray:
        """World position of the character's hand (px)."""
        p = self.character.local_to_world(self.level.character.hand)
        return np.array((p.x, p.y))

    def stop_anchors(self) -> None:
        """Stop every moving anchor where it is, for the rest of the attempt (a retry moves them again).

        A moving anchor drives its rope for ever by design; the settle checks
        (``tests/sim/settle.py``) stop them when the character lets go, to watch
        the released rope alone come to rest about a still clamp.
        """
        for body in self._moving_anchors.bodies:
            body.velocity = (0.0, 0.0)
        self._moving_anchors = _MovingAnchors((), ())

    def anchor_point(self, index: int) -> np.ndarray:
        """Current world position of anchor ``index`` (px)."""
        body = self.anchor_bodies[index]
        if body.body_type == pymunk.Body.STATIC:
            return np.array(self.level.anchors[index].position, dtype=float)
        return np.array((body.position.x, body.position.y))

    # ----------------------------------------------------------------- ropes
    def add_stroke(self, stroke: Stroke) -> Event:
        """Turn a stroke into a rope (replacing the anchor's previous rope) or refuse it."""
        if not self.rules.may_draw:
            return Event("rope_refused", self.tick, "ropes can only be drawn before the jump", stroke=stroke)
        anchors = [(self.anchor_point(i), self.level.anchors[i].angle) for i in range(len(self.level.anchors))]
        try:
            made = make_rope(stroke, self.level, anchors, self.hand, blocks=self._blocks, radius=ROPE_RADII)
        except RopeRefused as refusal:
            return Event("rope_refused", self.tick, str(refusal), stroke=stroke)
        index = made.anchor
        clamp = AnchorPoint.at_world(self.anchor_bodies[index], made.rod.curve.origin, made.rod.curve.theta0)
        self.add_rope(made.rod, clamp, key=index, hold=made.attached)
        detail = f"{made.rod.curve.n_arcs} arcs, {made.rod.curve.total_length:.0f} px"
        if made.attached:
            detail += ", held"
        return Event("rope_made", self.tick, detail, index, replace(stroke, fit=made.fit))

    def add_rope(self, rod, clamp: AnchorPoint, *, key: int, hold: bool = False) -> rope_module.Rope:
        """Put a rope (any rod, clamped at ``clamp``) into the world under ``key``, replacing any there.

        With ``hold`` the character's hand takes the rope's tip where it is now.
        Keys below the number of anchors are the anchors' ropes.
        """
        drag = air_drag(self.level.rope.drag, rod)
        rope = rope_module.Rope(rod, clamp, damping=self.level.rope.damping, drag=drag)
        self.ropes[key] = rope
        self.rules.note_rope(key, rod.curve)
        self.links.pop(key, None)
        if hold:
            tip = rope.tip_position()
            local = self.character.world_to_local((float(tip[0]), float(tip[1])))
            self.links[key] = TipLink(rope, self.character, (local.x, local.y))
            rope.held = True
        self.ropes = dict(sorted(self.ropes.items()))
        self.links = dict(sorted(self.links.items()))
        return rope

    # ------------------------------------------------------------------ step
    def step(self, tick_input: TickInput = NO_INPUT) -> list[Event]:
        """Advance one tick under ``tick_input``; returns (and keeps in :attr:`events`) its events."""
        events: list[Event] = []
        if "retry" in tick_input.pressed:
            self.retry()
            events.append(Event("retry", self.tick, "retry"))
        for stroke in tick_input.strokes:
            events.append(self.add_stroke(stroke))
        if "action" in tick_input.pressed:
            phase_events = self.rules.on_action(self.tick)
            # While the ropes pull, the feet neither grip nor drag on the block.
            self.character_shape.friction = 0.0 if self.rules.phase == PULLED else CHARACTER_FRICTION
            if any(e.kind == "let_go" for e in phase_events):
                for link in self.links.values():
                    link.release()
                    link.rope.held = False
                self.links.clear()
            events += phase_events
        h = TICK / self.substeps
        walk = tick_input.walk if self.rules.grip else 0
        self._snapped = []
        for _ in range(self.substeps):
            self._substep(h, walk)
        events += [
            Event("rope_snapped", self.tick, "the rope snapped back to its drawn shape", key) for key in self._snapped
        ]
        self.tick += 1
        self.attempt_tick += 1
        v = self.character.velocity
        events += self.rules.check(self.tick, tuple(self.character.position), math.hypot(v.x, v.y))
        self.events = events
        return events

    def _substep(self, h: float, walk: int) -> None:
        self._move_anchors(h)
        if self.rules.grip:
            self._feet(h, walk)
        snapped = self._stepper.substep(self.space, list(self.ropes.values()), list(self.links.values()), h)
        self._time += h
        for key in [k for k, rope in self.ropes.items() if rope.snapped] if snapped else ():
            self._snapped.append(key)
            self.ropes[key].snapped = False
            link = self.links.pop(key, None)
            if link is not None:
                link.release()
                link.rope.held = False

    def _move_anchors(self, h: float) -> None:
        # Velocity chosen so the body lands exactly on the motion law at the
        # end of the substep: no drift however long the level runs.
        moving = self._moving_anchors
        for body, velocity in zip(moving.bodies, moving.velocities(self.space, self._time + h, h)):
            _SET_VELOCITY(body, velocity)

    def _on_ground(self) -> bool:
        below = []
        bottom = self.character.position.y - self.level.character.size[1] / 2.0 + 2.0

        def visit(arbiter: pymunk.Arbiter) -> None:
            below.extend(p.point_a.y <= bottom or p.point_b.y <= bottom for p in arbiter.contact_point_set.points)

        self.character.each_arbiter(visit)
        return any(below)

    def _feet(self, h: float, walk: int) -> None:
        # The feet push horizontally toward the walking speed with at most
        # `grip` times the character's weight: a rope pulling harder wins.
        if not self._on_ground():
            return
        c = self.level.character
        body = self.character
        target = walk * c.walk_speed
        limit = c.grip * c.mass * math.hypot(*self.level.gravity) * h
        impulse = min(max(c.mass * (target - body.velocity.x), -limit), limit)
        if impulse:
            body.apply_impulse_at_local_point((impulse, 0.0))

    # ------------------------------------------------------------- checking
    def bodies(self) -> list[pymunk.Body]:
        """The moving bodies in a fixed order: the character, then moving anchors."""
        return [self.character] + [b for b in self.anchor_bodies if b.body_type != pymunk.Body.STATIC]

    def state_hash(self) -> str:
        """SHA-256 (hex) over the exact bits of every body and rope, the tick, phase and generator."""
        digest = hashlib.sha256()
        digest.update(struct.pack("<qqq", self.tick, self.attempt, self.attempt_tick))
        digest.update(self.rules.phase.encode())
        for body in self.bodies():
            digest.update(
                struct.pack(
                    "<6d", body.position.x, body.position.y, body.angle, body.velocity.x, body.velocity.y,
                    body.angular_velocity,
                )
            )
        for index, rope in self.ropes.items():
            digest.update(struct.pack("<q?", index, index in self.links))
            digest.update(np.ascontiguousarray(rope.curvatures, dtype="<f8").tobytes())
            digest.update(np.ascontiguousarray(rope.rates, dtype="<f8").tobytes())
        digest.update(repr(self.rng.bit_generator.state).encode())
        return digest.hexdigest()

    def snapshot(self) -> dict:
        """The toleranced state a replay checkpoint keeps (JSON-ready floats)."""
        return {
            "phase": self.rules.phase,
            "bodies": [
                [body.position.x, body.position.y, body.angle, body.velocity.x, body.velocity.y, body.angular_velocity]
                for body in self.bodies()
            ],
            "ropes": {str(i): [float(k) for k in rope.curvatures] for i, rope in self.ropes.items()},
        }

    def energy(self) -> float:
        """Total mechanical energy (mass px^2/s^2): bodies' kinetic + gravity, plus every rope's."""
        g = np.array(self.level.gravity, dtype=float)
        total = 0.0
        for body in self.bodies():
            if body.body_type == pymunk.Body.DYNAMIC:
                # (pymunk's Body.kinetic_energy leaves out the 1/2)
                v = body.velocity
                spin = 0.5 * body.moment * body.angular_velocity**2 if math.isfinite(body.moment) else 0.0
                kinetic = 0.5 * body.mass * (v.x * v.x + v.y * v.y) + spin
                total += kinetic - body.mass * float(g @ np.array(body.position))
        return total + sum(rope.energy() for rope in self.ropes.values())
