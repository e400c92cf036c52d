"""Checks the editor shows before saving: a level that loads can still be unplayable.

Each :class:`Problem` names the things it concerns, so the editor can mark
them on the canvas. The checks:

- the character's box overlaps a block (separating-axis test on the two
  convex outlines; touching is fine: that is standing);
- an anchor lies strictly inside a block;
- the character starts, or the goal lies, outside the level bounds;
- the character starts inside the goal (it would win at once);
- the goal sits on a block but does not cover its top, or a character standing
  there is not in it (:func:`~game.sim.level.goal_platform_blocks`: landing on
  the flag's own platform would lose);
- the level has no anchor;
- **reachability**: no rope of the allowed length reaches the character's
  hand. A rope is held when its tip ends within
  :data:`~game.sim.rope_maker.GRAB_RADIUS` of the hand, and no curve from
  an anchor to a point is shorter than the straight segment, so anchor
  ``i`` can serve the hand only if ``|hand - a_i| - GRAB_RADIUS <=
  max_length`` (``a_i`` the anchor's position at time 0, moving anchors
  included). The straight stroke achieves this bound for a free anchor, so
  for free anchors the rule is exact; for a clamped anchor the rope must
  first leave along the clamp, so the rule is necessary but not sufficient
  there. A level without ``max_length`` allows any length and always passes.
  The longest rope must also be at least :data:`~game.sim.rope_maker.MIN_LENGTH`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from game.sim.level import Level, goal_platform_blocks
from game.sim.rope_maker import GRAB_RADIUS, MIN_LENGTH

from .geometry import box_vertices, character_box
from .model import ANCHOR, BLOCK, CHARACTER_REF, GOAL_REF, Ref

#: overlaps shallower than this (px) count as touching
TOUCH = 1e-6


@dataclass(frozen=True)
class Problem:
    """One reason the level may not play; ``refs`` are the things to mark."""

    message: str
    refs: tuple[Ref, ...] = ()


def _axes(vertices):
    n = len(vertices)
    for i in range(n):
        a, b = vertices[i], vertices[(i + 1) % n]
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        if length > 0.0:
            yield (-ey / length, ex / length)


def convex_overlap(p, q) -> bool:
    """Whether two convex polygons overlap by more than :data:`TOUCH` (separating axis theorem)."""
    for axis in list(_axes(p)) + list(_axes(q)):
        pa = [axis[0] * x + axis[1] * y for x, y in p]
        qa = [axis[0] * x + axis[1] * y for x, y in q]
        if min(max(pa), max(qa)) - max(min(pa), min(qa)) <= TOUCH:
            return False
    return True


def anchor_start(anchor) -> tuple[float, float]:
    """Where a (possibly moving) anchor is at time 0."""
    if anchor.motion is None:
        return anchor.position
    s = math.sin(anchor.motion.phase)
    return (anchor.position[0] + anchor.motion.amplitude[0] * s, anchor.position[1] + anchor.motion.amplitude[1] * s)


def hand_start(level: Level) -> tuple[float, float]:
    c = level.character
    return (c.start[0] + c.hand[0], c.start[1] + c.hand[1])


def reachable_anchors(level: Level) -> tuple[int, ...]:
    """Anchors from which a rope of the allowed length can end in the hand (the module's rule)."""
    limit = level.rope.max_length
    hand = hand_start(level)
    return tuple(
        i for i, anchor in enumerate(level.anchors)
        if limit is None or math.dist(anchor_start(anchor), hand) - GRAB_RADIUS <= limit
    )


def problems(level: Level) -> list[Problem]:
    """Every problem found, in a fixed order (empty for a level that can be played)."""
    found: list[Problem] = []
    xmin, ymin, xmax, ymax = level.bounds

    def inside(p) -> bool:
        return xmin <= p[0] <= xmax and ymin <= p[1] <= ymax

    body = box_vertices(*character_box(level))
    for i, block in enumerate(level.blocks):
        if convex_overlap(body, block.vertices):
            found.append(Problem(f"the character overlaps block {i + 1}", (CHARACTER_REF, Ref(BLOCK, i))))
    for j, anchor in enumerate(level.anchors):
        for i, block in enumerate(level.blocks):
            if block.contains(anchor.position):
                found.append(Problem(f"anchor {j + 1} is inside block {i + 1}", (Ref(ANCHOR, j), Ref(BLOCK, i))))
    if not inside(level.character.start):
        found.append(Problem("the character starts outside the level", (CHARACTER_REF,)))
    if not (inside(level.goal.min) and inside(level.goal.max)):
        found.append(Problem("the goal is not inside the level", (GOAL_REF,)))
    if level.goal.contains(level.character.start):
        found.append(Problem("the character starts in the goal", (CHARACTER_REF, GOAL_REF)))
    for i, what in goal_platform_blocks(level):
        found.append(Problem(what.format(block=f"block {i + 1}"), (GOAL_REF, Ref(BLOCK, i))))
    limit = level.rope.max_length
    if not level.anchors:
        found.append(Problem("the level has no anchor to draw a rope from"))
    elif limit is not None and limit < MIN_LENGTH:
        found.append(Problem(f"the longest rope ({limit:.0f} px) is shorter than any rope ({MIN_LENGTH:.0f} px)"))
    elif not reachable_anchors(level):
        nearest = min(math.dist(anchor_start(a), hand_start(level)) for a in level.anchors)
        found.append(Problem(
            f"no rope of at most {limit:.0f} px reaches the hand (nearest anchor {nearest:.0f} px away)",
            (CHARACTER_REF,) + tuple(Ref(ANCHOR, i) for i in range(len(level.anchors))),
        ))
    return found
