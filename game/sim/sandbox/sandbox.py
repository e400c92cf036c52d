"""The running sandbox: pymunk bodies and strands, advanced one tick at a time by per-tick input.

One :meth:`Sandbox.step` is one tick of :data:`~game.sim.level.TICK` = 1/60 s:
the tick's strokes become strands, the mouse grabs, aims or releases, then
:data:`~game.sim.level.SUBSTEPS` pymunk substeps run (kinematic motions, the
mouse body, the strands' reactions on dynamic bodies, the space), and last
every awake strand advances by one batched implicit step of the whole tick
with its clamp at its body's pose at the end of the tick
(:mod:`.strand_bank`). Nothing reads a clock or a global random source; the
app only turns events into :class:`SandboxInput`, so tests drive the same
code headless. Edits that are not timed (delete a strand, change its
settings, clear) are methods.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymunk

from game.sim.contact_query import HAIR_RADII, STRAND_RADII, Broadphase
from game.sim.level import SUBSTEPS, TICK

from .bodies import BodySpec, BuiltBody, build, default_bodies
from .drag import MouseDrag
from .sampling import sample_arcs
from .strand import RHO_S, SNAP_RADIUS, Strand, StrandRefused, StrandSettings, make_strand, prepare_stroke, resettled
from .strand_bank import BodyMotion, StrandBank

GRAVITY = (0.0, -900.0)
#: the world rectangle the scene is built for (px)
BOUNDS = (0.0, 0.0, 1280.0, 720.0)
FLOOR_Y = 24.0
#: The strands' reactions reach a body one tick late (explicit coupling), which
#: is stable while the strands' mass and moment of inertia stay below this
#: fraction of the body's; a body carrying more gets its strands' reaction
#: scaled down to that ratio.
COUPLING_LIMIT = 0.5
#: a press this close to a body (px) grabs it
GRAB_RADIUS = 6.0


@dataclass(frozen=True)
class SandboxInput:
    """What the player did during one tick (world px, y up).

    Attributes
    ----------
    pointer : (x, y) or None, the pointer at the end of the tick
    grab : bool, a drag started at ``pointer`` this tick
    release : bool, the drag ended this tick
    strokes : tuple of (points, StrandSettings), strokes finished this tick
    play_motion : bool, start the heads' keyframed motion
    """

    pointer: tuple[float, float] | None = None
    grab: bool = False
    release: bool = False
    strokes: tuple = field(default_factory=tuple)
    play_motion: bool = False


NO_INPUT = SandboxInput()


@dataclass(frozen=True)
class StrandView:
    """Drawable strands of one N: ids, body indices, centre lines (B, k, 2) and sleeping flags."""

    ids: tuple[int, ...]
    bodies: np.ndarray
    points: np.ndarray
    asleep: np.ndarray


class Sandbox:
    """A sandbox scene being played.

    Parameters
    ----------
    bodies : list of BodySpec, default :func:`~.bodies.default_bodies`
    gravity : (2,) px/s^2
    contact : bool, the strands touch the floor, the walls and the other bodies (default: they
        do; a sandbox whose strands pass through the floor looks broken. ``False`` for
        comparisons with the contact-free engine)

    Attributes
    ----------
    tick : int
    messages : list of str, what the last tick had to say (strand made or refused)
    """

    def __init__(self, bodies: list[BodySpec] | None = None, gravity=GRAVITY, *, contact: bool = True):
        self.gravity = (float(gravity[0]), float(gravity[1]))
        space = pymunk.Space(threaded=False)
        space.gravity = self.gravity
        space.iterations = 20
        space.sleep_time_threshold = 0.5
        x0, _, x1, y1 = BOUNDS
        slabs = []
        for a, b in (((x0 - 400, FLOOR_Y), (x1 + 400, FLOOR_Y)), ((x0, FLOOR_Y), (x0, y1 * 3)),
                     ((x1, FLOOR_Y), (x1, y1 * 3))):
            segment = pymunk.Segment(space.static_body, a, b, 4.0)
            segment.friction = 0.8
            space.add(segment)
            slabs.append(segment)
        # for the strands' contact the floor and the walls are thick slabs out of the scene
        floor, left, right = slabs
        thick = 1000.0
        slabs = [
            (floor, [(x0 - 400, FLOOR_Y - thick), (x1 + 400, FLOOR_Y - thick), (x1 + 400, FLOOR_Y + 4.0), (x0 - 400, FLOOR_Y + 4.0)]),
            (left, [(x0 - thick, FLOOR_Y - thick), (x0 + 4.0, FLOOR_Y - thick), (x0 + 4.0, y1 * 3), (x0 - thick, y1 * 3)]),
            (right, [(x1 - 4.0, FLOOR_Y - thick), (x1 + thick, FLOOR_Y - thick), (x1 + thick, y1 * 3), (x1 - 4.0, y1 * 3)]),
        ]
        self.space = space
        self.specs = list(default_bodies() if bodies is None else bodies)
        self.bodies: list[BuiltBody] = [build(space, spec) for spec in self.specs]
        self.drag = MouseDrag(space, math.hypot(*self.gravity))
        self.bank = StrandBank()
        self.strands: dict[int, Strand] = {}
        self.next_id = 1
        self.tick = 0
        self.time = 0.0
        self.messages: list[str] = []
        self._scale = np.ones(len(self.bodies))
        # a head is animated: its neck carries it and its hair (one-way, as in
        # the paper's animations); boxes and pendulums feel their strands
        self._two_way = np.array([b.neck is None for b in self.bodies], dtype=bool)
        self.motion = BodyMotion.read([b.body for b in self.bodies], None, TICK, self._two_way)
        # with contact the strands touch the floor, the walls and every body but their own
        self.contact = bool(contact)
        self._broadphase = Broadphase(fixed=slabs) if contact else None

    # -------------------------------------------------------------- strands
    def clamp_target(self, point) -> tuple[int, np.ndarray] | None:
        """The body whose outline is nearest to ``point`` within :data:`SNAP_RADIUS`, and the outline point."""
        best = None
        for index, built in enumerate(self.bodies):
            distance, nearest = built.outline_query(point)
            if abs(distance) <= SNAP_RADIUS and (best is None or abs(distance) < best[0]):
                best = (abs(distance), index, nearest)
        return None if best is None else (best[1], best[2])

    def add_stroke(self, points, settings: StrandSettings = StrandSettings()) -> Strand:
        """Turn a stroke (world px) into a strand on the body it starts at.

        Raises
        ------
        StrandRefused
            With a reason for the player.
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(points) < 2 or not np.all(np.isfinite(points)):
            raise StrandRefused("draw a strand from a body's outline")
        target = self.clamp_target(points[0])
        if target is None:
            raise StrandRefused("start a strand on or near a body's outline")
        index, clamp_point = target
        built = self.bodies[index]
        stroke = prepare_stroke(points, clamp_point, built.inside)
        strand = make_strand(self.next_id, index, built.pose(), stroke, settings, self.gravity)
        self._insert(strand)
        return strand

    def _insert(self, strand: Strand, curvatures=None) -> None:
        self.strands[strand.id] = strand
        self.next_id = max(self.next_id, strand.id + 1)
        self.bank.add(strand, curvatures, self.strand_radii(strand.body))
        self._update_coupling()

    def is_hair(self, body: int) -> bool:
        """Whether strands on body ``body`` are hair (thin, on a head) rather than ropes."""
        return self.bodies[body].spec.kind == "head"

    def strand_radii(self, body: int) -> tuple[float, float]:
        """A strand's capsule radius (px) at its clamp and at its tip on body ``body``: as it is drawn."""
        return HAIR_RADII if self.is_hair(body) else STRAND_RADII

    def delete_strand(self, strand_id: int) -> None:
        self.strands.pop(strand_id, None)
        self.bank.remove(strand_id)
        self._update_coupling()

    def clear(self) -> None:
        """Remove every strand."""
        self.strands.clear()
        self.bank.clear()
        self._update_coupling()

    def set_settings(self, strand_id: int, settings: StrandSettings) -> Strand:
        """New settings for a strand: refit (arcs), new rod (margin), new damping; the strand wakes."""
        old = self.strands[strand_id]
        strand = resettled(old, settings, self.gravity)
        same_n = strand.rod.n_arcs == old.rod.n_arcs
        self._insert(strand, self.bank.curvatures(strand_id) if same_n else None)
        return strand

    def _update_coupling(self) -> None:
        self._scale = self._coupling_scale()

    def _coupling_scale(self) -> np.ndarray:
        """Per body, the fraction of the strands' reaction it receives (see :data:`COUPLING_LIMIT`)."""
        count = len(self.bodies)
        mass, inertia = np.zeros(count), np.zeros(count)
        for view in self.strand_views(per_arc=2, rest=True):
            centre = self.motion.centre[view.bodies]
            segments = np.linalg.norm(np.diff(view.points, axis=1), axis=2)
            middle = 0.5 * (view.points[:, 1:] + view.points[:, :-1]) - centre[:, None]
            np.add.at(mass, view.bodies, RHO_S * segments.sum(axis=1))
            np.add.at(inertia, view.bodies, RHO_S * np.sum(segments * np.sum(middle * middle, axis=2), axis=1))
        scale = np.ones(count)
        for k, built in enumerate(self.bodies):
            body = built.body
            if body.body_type == pymunk.Body.DYNAMIC and mass[k] > 0.0:
                scale[k] = min(1.0, COUPLING_LIMIT * body.mass / mass[k], COUPLING_LIMIT * body.moment / inertia[k])
        return scale

    # ----------------------------------------------------------------- step
    def body_at(self, point, radius: float = GRAB_RADIUS) -> int | None:
        """Index of the draggable body under ``point`` (or within ``radius`` px of it)."""
        best = None
        for index, built in enumerate(self.bodies):
            if not built.draggable:
                continue
            distance, _ = built.outline_query(point)
            if distance <= radius and (best is None or distance < best[0]):
                best = (distance, index)
        return None if best is None else best[1]

    def step(self, tick_input: SandboxInput = NO_INPUT) -> list[str]:
        """Advance one tick; returns (and keeps in :attr:`messages`) what happened."""
        messages = []
        for points, settings in tick_input.strokes:
            try:
                strand = self.add_stroke(points, settings)
                messages.append(f"strand {strand.id}: {strand.rod.n_arcs} arcs, {strand.curve.total_length:.0f} px")
            except StrandRefused as refusal:
                messages.append(f"no strand: {refusal}")
        pointer = tick_input.pointer
        if tick_input.release:
            self.drag.release()
        if tick_input.grab and pointer is not None:
            index = self.body_at(pointer)
            if index is not None:
                self.drag.grab(self.bodies[index].body, pointer)
        if pointer is not None:
            self.drag.aim(pointer)
        if tick_input.play_motion:
            for built in self.bodies:
                if built.neck is not None:
                    built.clip_start = self.time
        h = TICK / SUBSTEPS
        loads = self.bank.reactions if len(self.bank.reactions) == len(self.bodies) else None
        for k in range(SUBSTEPS):
            for built in self.bodies:
                built.drive(self.time, h)
            self.drag.drive((k + 1) / SUBSTEPS, h)
            self._apply_loads(loads)
            self.space.step(h)
            self.time += h
        self.motion = BodyMotion.read([b.body for b in self.bodies], self.motion, TICK, self._two_way)
        if len(self.bank):
            touch = None if self._broadphase is None else (self.space, self._broadphase, [b.body for b in self.bodies])
            self.bank.step(self.motion, TICK, touch)
        self.tick += 1
        self.messages = messages
        return messages

    def _apply_loads(self, reactions) -> None:
        if reactions is None:
            return
        for built, (fx, fy, torque) in zip(self.bodies, reactions * self._scale[:, None]):
            body = built.body
            if body.body_type != pymunk.Body.DYNAMIC or (fx == 0.0 and fy == 0.0 and torque == 0.0):
                continue
            body.apply_force_at_world_point((fx, fy), body.local_to_world(body.center_of_gravity))
            body.torque += torque

    # -------------------------------------------------------------- reading
    def strand_views(self, per_arc: int = 3, rest: bool = False) -> list[StrandView]:
        """Centre lines of every strand, one view per N (``rest``: the drawn shapes carried by their bodies)."""
        views = []
        for group in self.bank.groups.values():
            index = np.arange(len(group.ids))
            clamp = group.clamp(self.motion, index)
            kappa = np.stack([r.curve.curvatures for r in group.rods]) if rest else group.curvatures
            points = sample_arcs(clamp.position, clamp.angle, kappa, group.model.lengths, per_arc)
            views.append(StrandView(tuple(group.ids), group.body.copy(), points, group.asleep.copy()))
        return views

    def tips(self) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Per strand id: its tip now and the tip of its drawn shape carried by its body (px)."""
        now = self.strand_views(per_arc=1)
        drawn = self.strand_views(per_arc=1, rest=True)
        return {i: (a.points[k, -1], b.points[k, -1]) for a, b in zip(now, drawn) for k, i in enumerate(a.ids)}

    def strand_near(self, point, radius: float = 10.0) -> int | None:
        """The strand passing nearest to ``point`` within ``radius`` px, if any."""
        p = np.asarray(point, dtype=float)
        best = None
        for view in self.strand_views(per_arc=4):
            d = np.linalg.norm(view.points - p, axis=2).min(axis=1)
            k = int(np.argmin(d))
            if d[k] <= radius and (best is None or d[k] < best[0]):
                best = (float(d[k]), view.ids[k])
        return None if best is None else best[1]

    def body_poses(self) -> np.ndarray:
        """(K, 3) x, y, angle of every body."""
        return np.array([b.pose() for b in self.bodies])
