"""One substep of a world's ropes and pymunk space together, through the rope engine.

:class:`RopeStepper` advances every rope of the world (one call of
:func:`game.solver.dynamics.engine.step`) and the pymunk space, in this order:

1. the clamps at the substep's start (as the ropes last saw them) and end
   (predicted from the anchor bodies' velocities: exact for static and
   kinematic bodies); the hands' bodies' inverse effective masses, their
   velocities if only gravity and the constraint forces found so far acted,
   and the hand-tip position errors;
2. the engine step: each rope's linearly implicit step with every hand
   constraint solved in it (a Schur complement over the held tips), so a
   held rope and its body share one implicit step;
3. each body feels minus the constraint force of its hands over the substep
   (the force found so far plus the step's impulse, per second) and pymunk
   steps;
4. whatever pymunk changed beyond that (contacts of the body: the ground
   under gripping feet) leaves the tip off its hand: the tip is moved onto
   the hand by the least change of shape, and one more impulse through the
   same matrices removes the relative velocity (a perfectly inelastic
   projection, in the same substep: a gap left to the next substep's position
   correction would be closed by lifting the rope, a gain of energy);
5. **energy guarantee**: a body and the ropes it holds, on still anchors, end
   the substep with at most the energy they had at its start (after the
   feet's walking impulse, which is the player's work): where they would have
   more (the position correction, the explicit centripetal terms, pymunk's
   own symplectic-Euler creep), every velocity of the cluster is scaled by one
   factor (:func:`game.solver.dynamics.engine.scale_to_budget`), which keeps the hand
   constraint.

A rope the engine cannot follow is put back at rest in its drawn shape and
its hand lets go (``Rope.snapped``).
"""

from __future__ import annotations

import math
import operator
from typing import Sequence

import numpy as np
import pymunk

from game.solver.dynamics import engine, small_linalg
from game.solver.dynamics import Clamp, RopeState, clamp_reaction

from .contact_query import ROPE_RADII, Broadphase, Reaches, push_bodies, woken
from .coupling import AnchorSet, ClampMotion, TipLink, hand_coupling, motion_rows
from .rope import Rope, clamp_of_rows

def body_energy(body: pymunk.Body, gravity) -> tuple[float, float]:
    """(potential, kinetic) of a dynamic body (mass px^2/s^2) in uniform ``gravity``."""
    v = body.velocity
    spin = 0.5 * body.moment * body.angular_velocity**2 if math.isfinite(body.moment) else 0.0
    kinetic = 0.5 * body.mass * (v.x * v.x + v.y * v.y) + spin
    return -body.mass * (gravity[0] * body.position.x + gravity[1] * body.position.y), kinetic


class RopeStepper:
    """Steps a world's ropes with its space.

    Between substeps it holds what the engine returns for the next one, and what
    depends only on its awake ropes (the engine's RopeSet, their clamps' AnchorSet,
    kept while the ropes and clamps are the same objects) and the array of the clamp
    motions the last substep made (used only for the very same motions).

    Parameters
    ----------
    settings : game.solver.dynamics.engine.EngineSettings
    contact : bool, the ropes touch the space's shapes (:mod:`.contact_query` finds them; the
        engine solves the contacts in the step; dynamic bodies take the contacts' impulses; a
        sleeping rope a moving dynamic body comes near is woken)
    exclude : int, collision categories the ropes never touch (the character's: see game/sim/README.md)
    radius : the ropes' capsule radius (px) at the clamp and at the tip (or one for both)
    fixed : the space's static shapes that never move (their obstacles are made once)
    """

    def __init__(self, settings: engine.EngineSettings = engine.DEFAULT_SETTINGS, *, contact: bool = False,
                 exclude: int = 0, radius=ROPE_RADII, fixed: Sequence[pymunk.Shape] = ()):
        self.settings = settings
        self.contact = contact
        self._broadphase = Broadphase(exclude=exclude, radius=radius, fixed=fixed) if contact else None
        self._exclude = exclude
        self._ropes: tuple = ()  # the ropes the RopeSet was made of (kept: compared by identity)
        self._set: engine.RopeSet | None = None
        self._lengths: list = []  # each rope's element lengths (N_i,), px, as the RopeSet
        self._anchors: AnchorSet | None = None  # the ropes' clamps, as the RopeSet (kept: compared by identity)
        self._now: tuple = ((), None)  # the clamp motions the last substep ended with, and their fields (or None)
        self._reuse = engine.NO_REUSE

    def _anchor_set(self, ropes: list[Rope]) -> AnchorSet:
        clamps = [rope.clamp for rope in ropes]
        if self._anchors is None or not self._anchors.same(clamps):
            self._anchors = AnchorSet(clamps)
        return self._anchors

    def _start_rows(self, starts: list[ClampMotion]) -> np.ndarray:
        """(R, 9) the fields of the ropes' motions ``starts``: the last substep's array of them where they are
        the motions made of it (the same objects), else read from them."""
        motions, rows = self._now
        if rows is not None and len(motions) == len(starts) and all(map(operator.is_, starts, motions)):
            return rows
        return motion_rows(starts)

    def _rope_set(self, ropes: list[Rope]) -> engine.RopeSet:
        if self._set is None or len(ropes) != len(self._ropes) or not all(map(operator.is_, ropes, self._ropes)):
            # a new set of ropes: nothing of the last substep's applies
            self._set = engine.RopeSet.of([rope.model for rope in ropes], [rope.rod.curve.curvatures for rope in ropes])
            self._lengths = [rope.model.lengths[0] for rope in ropes]
            self._ropes = tuple(ropes)
            self._reuse = engine.NO_REUSE
        return self._set

    def substep(self, space: pymunk.Space, ropes: list[Rope], links: list[TipLink], h: float) -> list[Rope]:
        """Advance ``ropes``, the hands ``links`` and ``space`` by ``h`` s; returns the ropes that snapped."""
        awake, sleeping = [], []
        for rope in ropes:
            # a rope weighs on a dynamic anchor with its last reaction, asleep or not
            if rope.reaction is not None:
                rope.clamp.apply_reaction(*rope.reaction)
            # a sleeping rope on a clamp that does not move costs nothing, not even a look at its clamp
            (sleeping if rope.asleep and rope.dormant else awake).append(rope)
        if sleeping and self.contact:
            # a sleeping rope does not see a body coming at it: a moving one near it wakes it
            wakes = woken(space, sleeping, self._exclude, self._broadphase.radius, h)
            if any(wakes):
                for rope, wake in zip(sleeping, wakes):
                    if wake:
                        rope.asleep, rope.calm = False, 0
                awake = [rope for rope in ropes if not rope.dormant]  # in their order: the engine's
        ropes = awake
        if not ropes:
            space.step(h)
            return []
        rope_set = self._rope_set(ropes)
        anchors = self._anchor_set(ropes)
        index = {id(rope): k for k, rope in enumerate(ropes)} if links else None
        starts = [rope.motion for rope in ropes]
        lasts = anchors.last(h)
        start_values = self._start_rows(starts)
        # a rope's motion is its anchor's last one (the same object) unless the rope was given another
        last_values = start_values if all(map(operator.is_, lasts, starts)) else motion_rows(lasts)
        end_values = anchors.predicted(last_values, h, anchors.read(space))
        gravity = space.gravity
        forces = np.zeros((len(ropes), 2))
        holds = None
        budgets = {}
        if links:
            for link in links:
                forces[index[id(link.rope)]] = link.force
            holds = self._holds(links, index, gravity, h)
            budgets = self._bodies(links, gravity)
        curvatures, rates = zip(*[rope.rows for rope in ropes])
        state = engine.EngineState(curvatures, rates, tuple([rope.calm for rope in ropes]), tuple([rope.asleep for rope in ropes]))
        start_clamps = ropes[0].clamp_now() if len(ropes) == 1 else clamp_of_rows(start_values)
        # clamps on still bodies end the substep where they start (the same motions): one Clamp for both
        end_clamps = start_clamps if end_values is start_values else clamp_of_rows(end_values)
        contacts, shapes = self._contacts(space, anchors, state, end_clamps, h) if self.contact else (None, ())
        drive = engine.Drive(start_clamps, end_clamps, forces if links else None, holds, contacts)
        with np.errstate(all="ignore"):
            result = engine.step(rope_set, state, drive, h, settings=self.settings, reuse=self._reuse)
        self._reuse = result.reuse
        new = result.state
        for k in anchors.dynamic:
            rope = ropes[k]
            accelerations = (new.rates[k] - rope.rates)[None] / h
            # found after the step, felt from the next substep on (pymunk has stepped the body with the last one)
            end = clamp_of_rows(end_values[k : k + 1])
            rope.reaction = self._reaction(rope, RopeState(new.curvatures[k][None], new.rates[k][None]), end, accelerations, forces[k])
        for rope, *step in zip(ropes, new.curvatures, new.rates, new.calm, new.asleep, result.snapped.tolist()):
            rope.stepped(*step)
        if contacts is not None:
            push_bodies(shapes, result.contacts)
        if links:
            for hand, link in enumerate(links):
                link.force = link.force + result.held.impulse[hand] / h
                if link.body.body_type == pymunk.Body.DYNAMIC:
                    force = link.force
                    link.body.apply_force_at_world_point((-float(force[0]), -float(force[1])), tuple(link.hand()))
        space.step(h)
        self._now = anchors.current(last_values, h, anchors.read(space))
        for rope, motion in zip(ropes, self._now[0]):
            rope.motion = motion
        if links:
            self._project(links, index, result.held, h)
            self._guard(links, budgets, result.held, gravity, index, h)
        return [rope for rope in ropes if rope.snapped] if result.snapped.any() else []

    # ------------------------------------------------------------ contact
    def _contacts(self, space: pymunk.Space, anchors: AnchorSet, state, ends, h: float):
        """(Contacts or None, their shapes): what each awake rope (clamped at ``anchors``) may touch this substep
        (:mod:`.contact_query`)."""
        active = ~np.array(state.asleep, dtype=bool)
        reaches = Reaches(
            self._lengths, state.curvatures, state.rates, ends.position, ends.angle,
            ends.velocity, ends.angular_velocity, anchors.bodies, active,
        )
        return self._broadphase.gather(space, reaches, h)

    # ------------------------------------------------------------ the hands
    def _holds(self, links: list[TipLink], index: dict, gravity, h: float) -> engine.Holds:
        hands = [(link.body, link.hand()) for link in links]
        coupling = hand_coupling(hands)
        forces = np.array([link.force for link in links])
        velocity = np.array([link.hand_velocity() for link in links])
        dynamic = np.array([link.body.body_type == pymunk.Body.DYNAMIC for link in links])
        # what gravity and the forces found so far (minus on the body) will do over the substep
        velocity = velocity + h * dynamic[:, None] * np.array((gravity[0], gravity[1]))
        velocity -= h * np.einsum("abij,bj->ai", coupling, forces)
        ropes = np.array([index[id(link.rope)] for link in links])
        return engine.Holds(ropes, coupling, np.array([hand for _, hand in hands]), velocity)

    def _bodies(self, links: list[TipLink], gravity) -> dict:
        """Per dynamic body holding ropes: [body, its hands (indices), its energy now, all its anchors still]."""
        bodies: dict = {}
        for hand, link in enumerate(links):
            body = link.body
            if body.body_type != pymunk.Body.DYNAMIC:
                continue
            entry = bodies.setdefault(id(body), [body, [], sum(body_energy(body, gravity)), True])
            entry[1].append(hand)
            entry[3] = entry[3] and link.rope.motion.still and not link.rope.clamp.dynamic
        return bodies

    def _project(self, links: list[TipLink], index: dict, held: engine.HeldTips, h: float) -> None:
        """Put the held tips back on hands that pymunk's contacts moved otherwise than the solve assumed.

        The tips went where the solve expected the hands; where a contact (the
        ground under gripping feet) held a body back, each tip is moved onto
        its hand by the least change of shape in the step's metric
        (``dq = A^-1 J^T (J A^-1 J^T)^-1 e``), and one inelastic impulse
        removes the relative velocity. Left to the next step's position
        correction, the gap would be closed by lifting the rope a substep
        later, a rise of energy the energy guard cannot scale away.
        """
        hands = np.array([link.hand_velocity() for link in links])
        if np.all(np.abs(hands - held.hand_velocity) <= 1e-9 * (1.0 + np.abs(hands))):
            return  # the bodies moved as the engine's solve assumed: the hands and tips agree
        gaps = np.array([link.hand() for link in links]) - held.position
        for k, link in enumerate(links):
            rope = link.rope
            with np.errstate(all="ignore"):
                # NaN where the tip cannot move (a taut rope along its own line): then it is left
                shift = held.mobility[k] @ small_linalg.solve(held.inverse_mass[k][None], gaps[k][None])[0]
            if np.all(np.isfinite(shift)) and np.any(gaps[k] != 0.0):
                rope.state = RopeState(rope.state.curvatures + shift[None], rope.state.rates)
        rates = [link.rope.state.rates[0] for link in links]
        relative = held.tip_velocity(rates) - hands
        if not np.any(np.abs(relative) > 1e-12):
            return
        coupling = hand_coupling([(link.body, link.hand()) for link in links])
        impulse = engine.solve_holds(held.inverse_mass, coupling, -relative)
        if not np.all(np.isfinite(impulse)):
            return
        for k, link in enumerate(links):
            rope = link.rope
            rope.state = RopeState(rope.state.curvatures, (rates[k] + held.mobility[k] @ impulse[k])[None])
            if link.body.body_type == pymunk.Body.DYNAMIC:
                link.body.apply_impulse_at_world_point((-float(impulse[k][0]), -float(impulse[k][1])), tuple(link.hand()))
            link.force = link.force + impulse[k] / h

    def _guard(self, links, bodies: dict, held: engine.HeldTips, gravity, index, h: float) -> None:
        """Scale each still cluster's velocities down to its energy at the substep's start.

        The held ropes' evaluations at their final states (with the hands'
        forces for the next substep) give the energies, and are what the
        next substep linearizes about, unless the velocities were scaled.
        """
        for body, hands, body_start, still in bodies.values():
            if not still:
                continue
            budget = body_start + float(held.start_energy[hands].sum())
            potential, kinetic = body_energy(body, gravity)
            evaluations = []
            for hand in hands:
                link = links[hand]
                rope = link.rope
                k = index[id(rope)]
                clamp = rope.clamp_now()
                # the rate derivative only where the next step uses it (a rope that spins)
                spinning = engine.spinning(rope.model, rope.state, clamp, h)
                parts = engine.evaluate(rope.model, rope.state, clamp, link.force[None], gyroscopic=spinning)
                evaluations.append(((k,), (rope.state.curvatures, rope.state.rates, clamp, link.force[None], parts)))
                potential += float(parts.potential[0])
                kinetic += float(parts.kinetic[0])
            # pymunk's symplectic Euler gains m g^2 h^2 / 2 per substep in free flight: tolerated, not corrected
            creep = 0.5 * body.mass * (gravity[0] ** 2 + gravity[1] ** 2) * h * h
            scale = float(engine.scale_to_budget(np.array([potential]), np.array([kinetic]), np.array([budget]), np.array([creep]))[0])
            if scale >= 1.0:
                self._reuse.groups.update(evaluations)
                continue
            body.velocity = (body.velocity.x * scale, body.velocity.y * scale)
            body.angular_velocity = body.angular_velocity * scale
            for hand in hands:
                rope = links[hand].rope
                rope.state = RopeState(rope.state.curvatures, rope.state.rates * scale)

    @staticmethod
    def _reaction(rope: Rope, state: RopeState, end: Clamp, accelerations: np.ndarray, tip_force: np.ndarray):
        """What the rope's clamp (``end`` (1,) at the substep's end) exerts on its dynamic anchor body over the
        substep: (force (2,), torque)."""
        force, torque = clamp_reaction(rope.model, state, end, accelerations, tip_force[None])
        return -force[0], -float(torque[0])
