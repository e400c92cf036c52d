"""Every strand's dynamics, batched: one rope-engine step per number of arcs and tick.

Strands of the same N live in one :class:`_Group` of arrays (model, state,
clamp in the body frame, the body's index). Each tick the bodies are read once
(:class:`BodyMotion`: pose, velocity and acceleration of every body), every
awake strand's clamp is computed from its body in one array operation, and
each group advances by one call of the rope engine's group step
(:func:`game.solver.dynamics.engine.step_group`: the linearly implicit Euler step,
split where it fails, energy-guarded on still clamps), unconditionally
stable at the game's 1/60 s. The world steps its ropes through
:func:`game.solver.dynamics.engine.step`, reading each clamp from pymunk one rope at a
time; a head of hair has hundreds of strands on one body, so here the clamps
are read per body and spread over the strands in bulk.

Two-way coupling: the clamp reactions of the awake strands on two-way bodies
(:func:`game.solver.dynamics.clamp_reaction`) are summed per body into one
force at the body's centre of gravity and one torque, applied over the next
tick; a sleeping strand keeps weighing on its body with its last reaction.

Sleeping is the engine's rule (:func:`game.solver.dynamics.engine.sleep_rule`): a
strand whose body is still (:data:`STILL_SPEED`, :data:`STILL_ACCELERATION`
at its clamp) and whose shape has moved slower than the engine's sleep rate
for its sleep steps sleeps: its rates are zeroed and it is left out of the
step, so a still scene costs no rope work at all. It wakes when its body
moves, or when its settings change. A strand the engine cannot follow even
in split steps is put back at rest (:attr:`StrandBank.resets` counts them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from game.solver.dynamics import contact, engine
from game.solver.dynamics import Clamp, RopeModel, RopeState, clamp_reaction

from ..contact_query import STRAND_RADII, Reaches, boxes_meeting, moving_shapes, obstacles_of, push_bodies

#: a body slower than this (px/s at its farthest strand clamp) is still
STILL_SPEED = 0.05
#: nor accelerating faster than this (px/s^2)
STILL_ACCELERATION = 0.5


@dataclass(frozen=True, eq=False)
class BodyMotion:
    """Pose and motion of the K bodies strands hang on, at one instant.

    Attributes
    ----------
    position : (K, 2) body origin (px)
    angle : (K,) rad
    centre : (K, 2) centre of gravity in the world (px)
    velocity : (K, 2) of the centre of gravity (px/s)
    angular_velocity : (K,) rad/s
    acceleration : (K, 2) px/s^2
    angular_acceleration : (K,) rad/s^2
    dynamic : (K,) bool, bodies that receive the strands' reactions (two-way)
    """

    position: np.ndarray
    angle: np.ndarray
    centre: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    acceleration: np.ndarray
    angular_acceleration: np.ndarray
    dynamic: np.ndarray

    @classmethod
    def read(cls, bodies, previous: "BodyMotion | None", h: float, two_way=None) -> "BodyMotion":
        """Read pymunk ``bodies``; accelerations are the velocity change since ``previous`` over ``h``.

        ``two_way`` (K,) bool marks the bodies that receive reactions (default: the dynamic ones).
        """
        import pymunk

        k = len(bodies)
        rows = np.empty((k, 8))
        dynamic = np.zeros(k, dtype=bool)
        for i, body in enumerate(bodies):
            p, c = body.position, body.local_to_world(body.center_of_gravity)
            v = body.velocity
            rows[i] = (p.x, p.y, body.angle, c.x, c.y, v.x, v.y, body.angular_velocity)
            dynamic[i] = body.body_type == pymunk.Body.DYNAMIC
        if two_way is not None:
            dynamic &= np.asarray(two_way, dtype=bool)
        velocity, omega = rows[:, 5:7], rows[:, 7]
        if previous is None or previous.velocity.shape != velocity.shape:
            acceleration, alpha = np.zeros((k, 2)), np.zeros(k)
        else:
            acceleration = (velocity - previous.velocity) / h
            alpha = (omega - previous.angular_velocity) / h
        return cls(rows[:, 0:2], rows[:, 2], rows[:, 3:5], velocity, omega, acceleration, alpha, dynamic)


def _rotate(vectors: np.ndarray, angles: np.ndarray) -> np.ndarray:
    c, s = np.cos(angles), np.sin(angles)
    return np.stack((c * vectors[:, 0] - s * vectors[:, 1], s * vectors[:, 0] + c * vectors[:, 1]), axis=1)


def _cross_z(omega: np.ndarray, r: np.ndarray) -> np.ndarray:
    """``omega e_z x r`` for (B,) and (B, 2)."""
    return np.stack((-omega * r[:, 1], omega * r[:, 0]), axis=1)


class _Group:
    """Strands of one N: their arrays, in insertion order."""

    def __init__(self, n_arcs: int):
        self.n_arcs = n_arcs
        self.ids: list[int] = []
        self.rods: list = []
        self.damping: list[float] = []
        self.body = np.zeros(0, dtype=int)
        self.local_point = np.zeros((0, 2))
        self.local_angle = np.zeros(0)
        self.curvatures = np.zeros((0, n_arcs))
        self.rates = np.zeros((0, n_arcs))
        self.asleep = np.zeros(0, dtype=bool)
        self.calm = np.zeros(0, dtype=int)
        # the clamp of each strand's last step (position, angle, velocity, spin, acceleration,
        # angular acceleration); NaN before its first
        self.last_clamp = np.zeros((0, 9))
        self.reaction = np.zeros((0, 3))
        # each strand's capsule radius at its clamp and at its tip (px), and its contact samples
        self.radius = np.zeros((0, 2))
        self.sampled: list = []
        self.model: RopeModel | None = None
        self._sub: tuple[bytes, RopeModel] | None = None

    def rebuild(self) -> None:
        self.model = RopeModel.from_rods(self.rods, damping=np.array(self.damping)) if self.rods else None
        self._sub = None

    def submodel(self, index: np.ndarray) -> RopeModel:
        key = index.tobytes()
        if self._sub is None or self._sub[0] != key:
            self._sub = (key, self.model if len(index) == len(self.ids) else self.model.take(index))
        return self._sub[1]

    def previous_clamp(self, index: np.ndarray, now: Clamp) -> Clamp:
        """The clamps (B,) of the strands' last steps, ``now`` for those that have none."""
        rows = self.last_clamp[index]
        fresh = np.isnan(rows[:, 0])
        if fresh.all():
            return now
        rows = rows.copy()
        rows[fresh] = np.concatenate(
            (now.position, now.angle[:, None], now.velocity, now.angular_velocity[:, None],
             now.acceleration, now.angular_acceleration[:, None]), axis=1,
        )[fresh]
        return Clamp(rows[:, 0:2], rows[:, 2], rows[:, 3:5], rows[:, 5], rows[:, 6:8], rows[:, 8])

    def clamp(self, motion: BodyMotion, index: np.ndarray) -> Clamp:
        b = self.body[index]
        angle = motion.angle[b]
        point = motion.position[b] + _rotate(self.local_point[index], angle)
        r = point - motion.centre[b]
        omega, alpha = motion.angular_velocity[b], motion.angular_acceleration[b]
        velocity = motion.velocity[b] + _cross_z(omega, r)
        acceleration = motion.acceleration[b] + _cross_z(alpha, r) - (omega * omega)[:, None] * r
        return Clamp(point, angle + self.local_angle[index], velocity, omega, acceleration, alpha)


class StrandBank:
    """The dynamics of every strand of a sandbox.

    Attributes
    ----------
    reactions : (K, 3) per body, the force (x, y) at its centre of gravity and
        the torque the strands exerted over the last tick (zero for
        kinematic bodies)
    stepped : int, strands advanced in the last tick
    resets : int, strands put back at rest by the engine so far
    """

    def __init__(self) -> None:
        self.settings = engine.DEFAULT_SETTINGS
        self.groups: dict[int, _Group] = {}
        self.where: dict[int, tuple[int, int]] = {}
        self.reactions = np.zeros((0, 3))
        self.stepped = 0
        self.resets = 0

    def __len__(self) -> int:
        return len(self.where)

    def __contains__(self, strand_id: int) -> bool:
        return strand_id in self.where

    # ------------------------------------------------------------ editing
    def add(self, strand, curvatures: np.ndarray | None = None, radius=STRAND_RADII) -> None:
        """Add a strand (:class:`~.strand.Strand`) at its rest (or at ``curvatures``), awake.

        ``radius`` is its capsule radius (px) against the shapes, at its clamp and at its tip.
        """
        if strand.id in self.where:
            self.remove(strand.id)
        n = strand.rod.n_arcs
        group = self.groups.setdefault(n, _Group(n))
        rest = np.asarray(strand.rod.curve.curvatures if curvatures is None else curvatures, dtype=float)
        group.ids.append(strand.id)
        group.rods.append(strand.rod)
        group.damping.append(strand.settings.damping)
        group.body = np.append(group.body, strand.body)
        group.local_point = np.vstack((group.local_point, strand.local_point))
        group.local_angle = np.append(group.local_angle, strand.local_angle)
        group.curvatures = np.vstack((group.curvatures, rest))
        group.rates = np.vstack((group.rates, np.zeros(n)))
        group.asleep = np.append(group.asleep, False)
        group.calm = np.append(group.calm, 0)
        group.last_clamp = np.vstack((group.last_clamp, np.full(9, np.nan)))
        group.reaction = np.vstack((group.reaction, np.zeros(3)))
        group.radius = np.vstack((group.radius, contact.radii(radius)))
        group.sampled.append(contact.sampling(strand.rod.curve.lengths, group.radius[-1]))
        group.rebuild()
        self.where[strand.id] = (n, len(group.ids) - 1)

    def remove(self, strand_id: int) -> None:
        """Remove a strand (unknown ids are ignored)."""
        if strand_id not in self.where:
            return
        n, row = self.where.pop(strand_id)
        group = self.groups[n]
        keep = np.arange(len(group.ids)) != row
        del group.ids[row], group.rods[row], group.damping[row], group.sampled[row]
        for name in ("body", "local_point", "local_angle", "curvatures", "rates", "asleep", "calm", "last_clamp", "reaction", "radius"):
            setattr(group, name, getattr(group, name)[keep])
        if not group.ids:
            del self.groups[n]
        else:
            group.rebuild()
            for r, other in enumerate(group.ids):
                self.where[other] = (n, r)

    def clear(self) -> None:
        self.groups.clear()
        self.where.clear()

    # ------------------------------------------------------------ reading
    def curvatures(self, strand_id: int) -> np.ndarray:
        n, row = self.where[strand_id]
        return self.groups[n].curvatures[row].copy()

    def rates(self, strand_id: int) -> np.ndarray:
        n, row = self.where[strand_id]
        return self.groups[n].rates[row].copy()

    def asleep(self, strand_id: int) -> bool:
        n, row = self.where[strand_id]
        return bool(self.groups[n].asleep[row])

    @property
    def awake_count(self) -> int:
        return int(sum(np.count_nonzero(~g.asleep) for g in self.groups.values()))

    # ------------------------------------------------------------- stepping
    def step(self, motion: BodyMotion, h: float, touch=None) -> None:
        """Advance every awake strand by ``h`` s, clamps at ``motion`` (the bodies at the end of the step).

        ``touch`` (space, :class:`~game.sim.contact_query.Broadphase`, the bodies' pymunk bodies in
        order) lets the strands touch the space's shapes other than their own body's; a strand
        with a contact takes the engine's contact step instead of the group step.
        """
        reactions = np.zeros((len(motion.angle), 3))
        speed = np.hypot(motion.velocity[:, 0], motion.velocity[:, 1])
        accel = np.hypot(motion.acceleration[:, 0], motion.acceleration[:, 1])
        self.stepped = 0
        if touch is not None:
            self._wake(touch, motion, h)
        for group in self.groups.values():
            reach = np.hypot(*group.local_point.T) if len(group.ids) else np.zeros(0)
            b = group.body
            moving = speed[b] + np.abs(motion.angular_velocity[b]) * reach > STILL_SPEED
            moving |= accel[b] + np.abs(motion.angular_acceleration[b]) * reach > STILL_ACCELERATION
            group.asleep &= ~moving
            group.calm[moving] = 0
            index = np.flatnonzero(~group.asleep)
            if index.size == 0:
                continue
            self.stepped += index.size
            model = group.submodel(index)
            clamp = group.clamp(motion, index)
            state = RopeState(group.curvatures[index], group.rates[index])
            # the clamp moved from where the body was: the engine interpolates within split steps
            start = group.previous_clamp(index, clamp)
            done = engine.step_group(model, state, start, clamp, h, None, ~moving[index], self.settings)
            if touch is not None:
                done = self._touch(touch, group, model, state, clamp, h, index, ~moving[index], done)
            new = self._reset(group, index, done)
            group.curvatures[index] = new.curvatures
            group.rates[index] = new.rates
            accelerations = (new.rates - state.rates) / h
            group.reaction[index] = self._react(group, model, new, clamp, accelerations, index, motion)
            calm, asleep = engine.sleep_rule(
                group.calm[index], engine.shape_speed(model.lengths, new.rates), ~moving[index], self.settings
            )
            group.calm[index] = calm
            group.asleep[index] = asleep
            group.rates[index[asleep]] = 0.0
            group.last_clamp[index] = np.concatenate(
                (clamp.position, clamp.angle[:, None], clamp.velocity, clamp.angular_velocity[:, None],
                 clamp.acceleration, clamp.angular_acceleration[:, None]), axis=1,
            )
        for group in self.groups.values():
            # a sleeping strand still weighs on its body: its last reaction stands
            np.add.at(reactions, group.body, group.reaction)
        self.reactions = reactions

    def _wake(self, touch, motion: BodyMotion, h: float) -> None:
        """Wake the sleeping strands a moving shape may reach within the step (a box thrown onto still hair).

        The batched bound of the contact step (:meth:`_touch`) against the shapes whose bodies
        move, other than the strand's own: a strand asleep on a still shape (the floor) stays asleep.
        """
        _, broadphase, bodies = touch
        moving = moving_shapes(bodies, STILL_SPEED, h)
        if not moving.shapes:
            return
        obstacles = None
        for group in self.groups.values():
            index = np.flatnonzero(group.asleep)
            if not index.size:
                continue
            # the box of each strand's element ends first: most sleeping strands are far from what moves
            clamp = group.clamp(motion, index)
            lengths, curvatures = group.model.lengths[index], group.curvatures[index]
            ends = contact.joints(lengths, curvatures, clamp.position, clamp.angle)
            grow = (0.5 * lengths.max(axis=1) + broadphase.radius + 1.0)[:, None]
            near = boxes_meeting(np.concatenate((ends.min(axis=1) - grow, ends.max(axis=1) + grow), axis=1), moving.boxes)
            near &= moving.owner[None, :] != group.body[index][:, None]
            rows = np.flatnonzero(near.any(axis=1))
            if not rows.size:
                continue
            index, clamp, lengths, curvatures, near = index[rows], clamp.take(rows), lengths[rows], curvatures[rows], near[rows]
            obstacles = obstacles_of(moving.shapes, moving.outlines) if obstacles is None else obstacles
            woken = index[contact.may_touch(lengths, curvatures, np.zeros_like(curvatures), group.model.gravity[index],
                                            clamp, broadphase.radius, obstacles, near, h)]
            group.asleep[woken] = False
            group.calm[woken] = 0

    def _touch(self, touch, group: _Group, model, state, clamp: Clamp, h: float, index: np.ndarray, still: np.ndarray, done):
        """``done`` with the strands that touch a shape stepped again with their contacts (:mod:`game.solver.dynamics.contact`)."""
        space, broadphase, bodies = touch
        reaches = Reaches(
            model.lengths, state.curvatures, state.rates, clamp.position, clamp.angle, clamp.velocity,
            clamp.angular_velocity, [bodies[b] for b in group.body[index].tolist()], np.ones(len(index), dtype=bool),
        )
        contacts, shapes = broadphase.gather(space, reaches, h)
        if contacts is None:
            return done
        curvatures, rates, ok = done.state.curvatures.copy(), done.state.rates.copy(), done.ok.copy()
        obstacles = contacts.obstacles
        candidates = np.array([r for r, which in enumerate(contacts.near) if len(which)], dtype=int)
        near = np.zeros((len(candidates), len(obstacles)), dtype=bool)
        for k, r in enumerate(candidates.tolist()):
            near[k, contacts.near[r]] = True
        # most strands near a shape touch nothing: one batched bound spares them the per-strand detection
        lengths, at = model.lengths[candidates], clamp.take(candidates)
        reach = contact.may_touch(lengths, state.curvatures[candidates], state.rates[candidates], model.gravity[candidates],
                                  at, broadphase.radius, obstacles, near, h)
        for r in candidates[reach].tolist():
            which = contacts.near[r]
            rows = np.array([r])
            one, at = model.take(rows), clamp.take(rows)
            margin = contact.speculative_margin(one, state.rates[r], at, obstacles, which, h)
            found = contact.find_contacts(one.lengths[0], state.curvatures[r], at.position[0], float(at.angle[0]),
                                          group.radius[index[r]], obstacles, which, margin,
                                          sampled=group.sampled[index[r]])
            if not len(found.gap):
                continue
            moving_obstacles = obstacles.velocity[which].any() or obstacles.angular_velocity[which].any()
            stepped = contact.rope_step(one, state.take(rows), at, h, None, group.radius[index[r]], obstacles, which,
                                        bool(still[r]) and not moving_obstacles, self.settings, found=found,
                                        sampled=group.sampled[index[r]])
            curvatures[r], rates[r], ok[r] = stepped.state.curvatures[0], stepped.state.rates[0], stepped.ok
            push_bodies(shapes, stepped.impulses)
        return done._replace(state=RopeState(curvatures, rates), ok=ok)

    def _reset(self, group: _Group, index: np.ndarray, done) -> RopeState:
        """The step's state, with any strand the engine could not follow put back at rest (counted in :attr:`resets`)."""
        wild = ~done.ok
        if not np.any(wild):
            return done.state
        self.resets += int(np.count_nonzero(wild))
        rest = np.stack([group.rods[i].curve.curvatures for i in index[wild]])
        curvatures, rates = done.state.curvatures.copy(), done.state.rates.copy()
        curvatures[wild], rates[wild] = rest, 0.0
        return RopeState(curvatures, rates)

    @staticmethod
    def _react(group, model, state, clamp, accelerations, index, motion) -> np.ndarray:
        """(b, 3) what the strands at ``index`` exert on their bodies: force at the centre of gravity, torque."""
        b = group.body[index]
        on_dynamic = motion.dynamic[b]
        if not np.any(on_dynamic):
            return np.zeros((len(index), 3))
        force, torque = clamp_reaction(model, state, clamp, accelerations)
        # the body receives -F at the clamp and -T
        r = clamp.position - motion.centre[b]
        moment = -torque - (r[:, 0] * force[:, 1] - r[:, 1] * force[:, 0])
        rows = np.stack((-force[:, 0], -force[:, 1], moment), axis=1)
        rows[~on_dynamic] = 0.0
        return rows
