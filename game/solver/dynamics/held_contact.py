"""Contacts of held ropes: the hand constraint and the rope's unilateral contacts solved together.

A held rope's step is the engine's implicit step with the hand constraint
(:func:`game.solver.dynamics.engine.solve_holds`): the hands' impulses ``P``
(2H,) satisfy ``S P = t - J_tip dq'``, with ``S = blockdiag(J A^-1 J^T) +
W_hands`` and ``t`` the relative velocity to remove from the free rates. Its
contacts (found and sampled as a free rope's, :mod:`.contact`) have the
impulses ``lambda`` (2C,) with rows ``J_c`` and ``D = J_c A^-1 J_c^T +
W_bodies``. Both act through the same ``A^-1``: the contacts' velocity is

    ``u = D lambda + G P + b``, ``G = J_c A^-1 J_tip^T`` (2C, 2H),

and the hands' equation is ``S P + G^T lambda = t``. The hands are
equalities: eliminating ``P = S^-1 (t - G^T lambda)`` leaves one contact
problem on the Schur complement ``D - G S^-1 G^T`` with the bias
``b + G S^-1 t`` (the contacts' velocity with the hands but no contact),
solved by the same projected Gauss-Seidel (:func:`.contact.solve_contacts`).
So a rope pulled across a block's edge by its hand wraps on it in the step:
the contact bears the tension the hand pulls with, and the hand feels it.

The contact impulses are folded into the held ropes' free rates
(``q' += A^-1 J_c^T lambda``); the engine's hand solve (with its Newton
iterations on the tip position) then runs on them as without contact and
finds the same ``P`` to first order. As for a free rope, the new shape is
checked at every sample and where a point ends deeper than
:data:`.contact.DEPTH_TOLERANCE` the rows are made again there and the
normal impulses that lift it (with the hands kept) added, up to
:data:`.contact.CORRECTIONS` times.

The contacts are inelastic and their friction only takes energy, so the
rope and the body holding it gain none from them beyond the slow recovery of
a point that started inside (:data:`HELD_RECOVERY`) and the position passes;
the caller's energy guard covers the hands' cluster as without contact.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from . import contact, small_linalg
from .model import Clamp, RopeModel


HELD_RECOVERY = 5.0
"""px/s: the fastest a held rope's point that starts a step inside a block is lifted out in the
velocity solve. A body swinging on a rope wrapped over a corner leaves the corner's points a few
tenths of a pixel inside each step (the rows are linear, the wrap is not); lifting them at
``depth / h`` put up to 1 % of the swing's energy back per step (measured: a 0.1 mass on a rope
over a corner, tests/solver/test_held_contact.py), 5 px/s none, with the points at most 0.44 px
inside. Deeper points are the position passes' (:data:`.contact.DEPTH_TOLERANCE`)."""


class HeldRope(NamedTuple):
    """One held rope with contacts, as the hands' solve sees it.

    Attributes
    ----------
    hand : int, its hand's index in the :class:`game.solver.dynamics.engine.Holds`
    model : RopeModel (1 rope); q0 : (N,) curvatures at the step's start (1/px)
    end : Clamp (1,) at the step's end
    matrix : (N, N) ``A`` of its implicit step
    mobility : (N, 2) ``A^-1 J_tip^T``
    tip_jacobian : (2, N) ``J_tip`` at the step's start
    found : contact.Found, its contacts at the step's start
    which : (K',) int, the obstacles it may touch
    radius : (2,) its capsule radius at the clamp and at the tip (px)
    margin : the speculative margin ``found`` was found with (px)
    sampled : contact.ContactSamples, its contact samples
    """

    hand: int
    model: RopeModel
    q0: np.ndarray
    end: Clamp
    matrix: np.ndarray
    mobility: np.ndarray
    tip_jacobian: np.ndarray
    found: contact.Found
    which: np.ndarray
    radius: np.ndarray
    margin: float
    sampled: contact.ContactSamples


def _hand_impulses(system: np.ndarray, target: np.ndarray, ropes: Sequence[HeldRope], rates: list, start: list) -> np.ndarray:
    """(2H,) the hands' impulses for the free rates ``rates`` (one (N,) per entry of ``ropes``).

    ``target`` (2H,) is the hands' right-hand side for the free rates ``start``; a contact changes
    its rope's tip velocity by ``J_tip dq'``, which the hand removes.
    """
    target = target.copy()
    for rope, v, v0 in zip(ropes, rates, start):
        target[2 * rope.hand: 2 * rope.hand + 2] -= rope.tip_jacobian @ (v - v0)
    with np.errstate(all="ignore"):
        return np.linalg.solve(system, target)


def _pass(ropes, founds, rates, system, impulse, obstacles, h, limit, first: bool):
    """One contact solve with the hands kept: the rate changes (one (N,) per rope) and the impulses (C, 2) per rope."""
    rows, columns, directions, bias, coupling_rows, count = [], [], [], [], [], []
    for rope, found, v in zip(ropes, founds, rates):
        lengths = rope.model.lengths[0]
        row, direction = contact._rows(lengths, rope.q0 if first else rope.q0 + h * (v + rope.mobility @ impulse[2 * rope.hand: 2 * rope.hand + 2]),
                                       rope.end, found)
        mobility = small_linalg.solve_columns(rope.matrix[None], row.T[None])[0]  # (N, 2C)
        if first:
            # the contacts' velocity with the hands' impulses but no contact, less the obstacles'
            velocity = v + rope.mobility @ impulse[2 * rope.hand: 2 * rope.hand + 2]
            obstacle = np.repeat(obstacles.point_velocity(found.obstacle, found.surface), 2, axis=0)
            b = row @ velocity - (direction * obstacle).sum(axis=1)
        else:
            # a correction: the gaps are measured at the shape the rates make
            b = np.zeros(len(row))
        if first:
            # a point already inside is lifted at HELD_RECOVERY at most: a faster lift pumps the
            # tension the hand pulls with into the rope (Baumgarte's energy)
            b[0::2] += np.where(found.gap >= 0.0, found.gap, np.maximum(found.gap, -h * HELD_RECOVERY)) / h
        else:
            b[0::2] += found.gap / h
        g = np.zeros((len(row), system.shape[0]))
        g[:, 2 * rope.hand: 2 * rope.hand + 2] = row @ rope.mobility
        rows.append(row)
        columns.append(mobility)
        directions.append(direction)
        bias.append(b)
        coupling_rows.append(g)
        count.append(len(row))
    size = sum(count)
    delassus = np.zeros((size, size))
    at = 0
    for row, mobility in zip(rows, columns):
        delassus[at: at + len(row), at: at + len(row)] = row @ mobility
        at += len(row)
    every = np.concatenate([f.obstacle for f in founds])
    surfaces = np.concatenate([f.surface for f in founds])
    body = contact.body_coupling(obstacles, every, surfaces, np.concatenate(directions))
    if body is not None:
        delassus = delassus + body
    g = np.concatenate(coupling_rows)
    with np.errstate(all="ignore"):
        through = np.linalg.solve(system, g.T)  # (2H, 2C) S^-1 G^T
    if not np.all(np.isfinite(through)):
        through = np.zeros_like(through)  # a singular hand system: the contacts alone
    delassus = delassus - g @ through
    friction = obstacles.friction[every] if first else np.zeros(len(every))
    lam = contact.solve_contacts(delassus, np.concatenate(bias), friction, limit)
    changes, vectors = [], []
    at = 0
    for direction, mobility, n in zip(directions, columns, count):
        part = lam[at: at + n]
        changes.append(mobility @ part)
        vectors.append((direction * part[:, None]).reshape(-1, 2, 2).sum(axis=1))
        at += n
    return changes, vectors


def held_contacts(ropes: Sequence[HeldRope], rates: list, system: np.ndarray, target: np.ndarray,
                  obstacles: contact.Obstacles, h: float) -> tuple[list, contact.ContactImpulses]:
    """The held ropes' free rates with their contacts' impulses in them, and those impulses.

    Parameters
    ----------
    ropes : the held ropes that have contacts (R')
    rates : their free rates (R' arrays (N,), ``A^-1 rhs``)
    system : (2H, 2H) the hands' ``S`` (every hand)
    target : (2H,) the hands' right-hand side ``S P = target`` for the free rates ``rates``
    obstacles : contact.Obstacles; h : the step (s)

    Returns the new free rates (R' arrays (N,)) and the contact impulses (their ``rope`` column:
    the index into ``ropes``).
    """
    start = [np.array(v, dtype=float) for v in rates]
    rates = list(start)
    founds, held_depth = [], []
    for rope in ropes:
        lengths = rope.model.lengths[0]
        travel = float(np.hypot(*rope.end.velocity[0])) + abs(float(rope.end.angular_velocity[0])) * float(lengths.sum())
        found = rope.found
        floor = np.minimum(0.0, found.samples + h * (contact.RECOVERY + travel))
        if floor.any():
            found = contact.find_contacts(lengths, rope.q0, rope.end.position[0], float(rope.end.angle[0]), rope.radius,
                                          obstacles, rope.which, rope.margin, floor, rope.sampled)
        founds.append(found)
        held_depth.append(np.minimum(0.0, found.samples))
    limit = contact.IMPULSE_SPEED * max(float(rope.model.rho_s[0] * rope.model.lengths[0].sum()) for rope in ropes)
    records = [[] for _ in ropes]
    live = [k for k, f in enumerate(founds) if len(f.gap)]
    if live:
        impulse = _hand_impulses(system, target, ropes, rates, start)
        changes, vectors = _pass([ropes[k] for k in live], [founds[k] for k in live], [rates[k] for k in live],
                                 system, impulse, obstacles, h, limit, first=True)
        for k, change, vector in zip(live, changes, vectors):
            rates[k] = rates[k] + change
            records[k].append((founds[k], vector))
    for _ in range(contact.CORRECTIONS):
        impulse = _hand_impulses(system, target, ropes, rates, start)
        if not np.all(np.isfinite(impulse)):
            break
        deep_ropes, deep_found = [], []
        for k, rope in enumerate(ropes):
            lengths = rope.model.lengths[0]
            q1 = rope.q0 + h * (rates[k] + rope.mobility @ impulse[2 * rope.hand: 2 * rope.hand + 2])
            if not np.all(np.isfinite(q1)):
                continue
            position, angle = rope.end.position[0], float(rope.end.angle[0])
            gaps = contact.sample_gaps(lengths, q1, position, angle, rope.radius, obstacles, rope.which, rope.sampled)
            if (gaps - held_depth[k]).min() >= -contact.DEPTH_TOLERANCE:
                continue
            deep = contact.find_contacts(lengths, q1, position, angle, rope.radius, obstacles, rope.which,
                                         contact.DEPTH_TOLERANCE, held_depth[k], rope.sampled)
            # the obstacles' own motion over the step is already in the first pass's gaps
            moved = h * (deep.normal * obstacles.point_velocity(deep.obstacle, deep.surface)).sum(axis=1)
            deep_ropes.append(k)
            deep_found.append(deep._replace(gap=deep.gap - moved))
        if not deep_ropes:
            break
        changes, vectors = _pass([ropes[k] for k in deep_ropes], deep_found, [rates[k] for k in deep_ropes],
                                 system, impulse, obstacles, h, limit, first=False)
        for k, found, change, vector in zip(deep_ropes, deep_found, changes, vectors):
            rates[k] = rates[k] + change
            records[k].append((found, vector))
    parts = [(k, f, v) for k, entries in enumerate(records) for f, v in entries]
    if not parts:
        return rates, contact.NO_IMPULSES
    return rates, contact.ContactImpulses(
        np.concatenate([np.full(len(f.gap), k, dtype=int) for k, f, _ in parts]),
        np.concatenate([f.obstacle for _, f, _ in parts]),
        np.concatenate([f.surface for _, f, _ in parts]),
        np.concatenate([v for _, _, v in parts]),
    )
