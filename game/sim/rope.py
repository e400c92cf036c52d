"""A solver rope living in the world: its rod, its clamp, its state between substeps.

All rope physics is the solver's rope engine (:mod:`game.solver.dynamics.engine`),
which :mod:`game.sim.rope_step` calls once per substep for every rope of the
world; a :class:`Rope` keeps what the world and its views read: the state,
the clamp's pose, whether a hand holds it, whether it sleeps.
"""

from __future__ import annotations

import numpy as np

from game.solver.curve import ArcCurve
from game.solver.dynamics import Clamp, RopeModel, RopeState, energy, tip_motion
from game.solver.dynamics.model import frozen

from .coupling import AnchorPoint, ClampMotion, motion_rows


def clamp_of(motions: list[ClampMotion]) -> Clamp:
    """The solver's clamps (B,) of clamp motions (:func:`clamp_of_rows` of their fields)."""
    return clamp_of_rows(motion_rows(motions))


def clamp_of_rows(values: np.ndarray) -> Clamp:
    """The solver's clamps (B,) of ``values`` (B, 9), the fields of a :class:`ClampMotion` per row.

    Every substep builds a few: the values are checked at once (a non-finite
    one gets the validating constructor and its one-line error), and the
    fields are read-only views of them (``values`` is made read-only).
    """
    constructor = Clamp if not np.isfinite(values).all() else Clamp.unchecked
    frozen(values)
    return constructor(values[:, 0:2], values[:, 2], values[:, 3:5], values[:, 5], values[:, 6:8], values[:, 8])


class Rope:
    """One rope: ``rod`` (from :func:`game.solver.rest_rod`) clamped at ``clamp``.

    Parameters
    ----------
    rod : the stable rod (its curve is the rest shape)
    clamp : AnchorPoint
    damping : float
        Internal friction gamma (s).
    drag : float
        Air drag nu (mass/(px s)).

    Attributes
    ----------
    model : RopeModel of this one rope
    state : RopeState (1, N) (made when first asked after an engine step, which leaves :attr:`rows`)
    rows : (curvatures (N,), rates (N,)), the state's one row of each, as the engine takes and gives them
    motion : ClampMotion, the clamp now (:meth:`clamp_now` is the solver's clamp of it)
    held : bool, a hand holds the tip (set by the world)
    asleep : bool
    calm : int, substeps in a row the rope met the engine's sleep rule
    snapped : bool, set when the engine put the rope back at rest (the world reads and clears it)
    reaction : (force (2,), torque) or None, what the rope's last step exerts on a dynamic anchor body
    """

    def __init__(self, rod, clamp: AnchorPoint, *, damping: float = 0.0, drag: float = 0.0):
        self.rod = rod
        self.clamp = clamp
        # A rod made for a tip load (loaded statics) gets that load from the
        # body holding it, through the hand constraint: not as a constant force.
        self.model = RopeModel(
            lengths=rod.curve.lengths[None], ei=[rod.ei], rho_s=[rod.rho_s], gravity=rod.gravity[None],
            natural_curvatures=rod.natural_curvatures[None], tip_load=np.zeros((1, 2)), damping=[damping], drag=[drag],
        )
        self.state = RopeState.at_rest([rod])
        self.motion = clamp.motion(1.0)
        self._clamp_now: Clamp | None = None
        self._clamp_motion: ClampMotion | None = None  # the motion _clamp_now is of
        self.held = False
        self.asleep = False
        self.calm = 0
        self.snapped = False
        self.reaction: tuple[np.ndarray, float] | None = None

    @property
    def state(self) -> RopeState:
        if self._state is None:
            curvatures, rates = self._rows
            self._state = RopeState(curvatures[None], rates[None])
        return self._state

    @state.setter
    def state(self, state: RopeState) -> None:
        self._state, self._rows = state, None

    @property
    def rows(self) -> tuple[np.ndarray, np.ndarray]:
        if self._rows is None:
            self._rows = (self._state.curvatures[0], self._state.rates[0])
        return self._rows

    def stepped(self, curvatures: np.ndarray, rates: np.ndarray, calm: int, asleep: bool, snapped: bool) -> None:
        """Take an engine step's result: the new curvatures and rates (N,), the sleep rule's count and verdict,
        and whether the engine put the rope back at rest."""
        self._rows, self._state = (curvatures, rates), None
        self.calm, self.asleep, self.snapped = calm, asleep, snapped

    # ------------------------------------------------------------- reading
    @property
    def curvatures(self) -> np.ndarray:
        """Current curvatures (N,), 1/px."""
        return self.rows[0]

    @property
    def rates(self) -> np.ndarray:
        """Current curvature rates (N,), 1/(px s)."""
        return self.rows[1]

    def clamp_now(self) -> Clamp:
        """The solver's clamp (1,) now: one object per :attr:`motion`, made when first asked.

        The energy guard evaluates a held rope at it and the next substep
        starts from it, so the engine finds its evaluation's clamp to be the
        same object and compares nothing.
        """
        motion = self.motion
        if motion is not self._clamp_motion:
            self._clamp_now, self._clamp_motion = clamp_of([motion]), motion
        return self._clamp_now

    def shape(self) -> ArcCurve:
        """The rope's centre line now: clamp pose now, curvatures now."""
        return ArcCurve(self.motion.position, self.motion.angle, self.curvatures, self.rod.curve.lengths)

    def energy(self) -> float:
        """Kinetic plus potential energy (mass px^2/s^2)."""
        return float(energy(self.model, self.state, self.clamp_now())[0])

    def tip_position(self) -> np.ndarray:
        """World position of the tip (2,), px."""
        return tip_motion(self.model, self.state, self.clamp_now()).position[0]

    def tip_velocity(self) -> np.ndarray:
        """Velocity of the tip (2,), px/s."""
        return tip_motion(self.model, self.state, self.clamp_now()).velocity[0]

    @property
    def dormant(self) -> bool:
        """Asleep, free and on a clamp that does not move: a substep has nothing to do for it."""
        if not self.asleep or self.held:
            return False
        body = self.clamp.body
        if self.clamp.static:
            return True
        v = body.velocity
        return v.x == 0.0 and v.y == 0.0 and body.angular_velocity == 0.0 and self.motion.still

    # ------------------------------------------------------------- writing
    def set_state(self, state: RopeState, *, wake: bool = True) -> None:
        self.state = state
        if wake:
            self.asleep = False
            self.calm = 0

    def reset(self, curvatures, rates=None) -> None:
        """Put the rope in another state (curvatures (N,), rates (N,) default zero), awake."""
        curvatures = np.asarray(curvatures, dtype=float).reshape(1, -1)
        rates = np.zeros_like(curvatures) if rates is None else np.asarray(rates, dtype=float).reshape(1, -1)
        self.set_state(RopeState(curvatures, rates))
