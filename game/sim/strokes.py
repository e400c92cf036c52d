"""Synthetic strokes: what benchmarks, tests and scripted level solutions draw."""

from __future__ import annotations

import math

import numpy as np

from .input import Stroke


def looped_stroke(start, end, loops: int, radius: float, *, n_arcs: int | None = None, side: float = 1.0,
                  samples: int = 160, lead: float = 0.0, lead_angle: float = 0.0) -> Stroke:
    """A stroke from ``start`` to ``end`` (px) along a prolate cycloid with ``loops`` loops.

    In the frame of the chord (``u`` along it, ``v`` to its left times
    ``side``) the stroke is ``u = D t - R sin(2 pi k t)``, ``v = R (1 - cos(2 pi k t))``
    for ``t`` in [0, 1]: it ends exactly on ``end``, and it loops when
    ``2 pi k R > D``. ``loops = 0`` or ``radius = 0`` draws the straight chord.
    With ``lead > 0`` the stroke first runs straight for ``lead`` px in the
    direction ``lead_angle`` (rad; to leave a fixed clamp along its arrow),
    and the cycloid starts from there.
    """
    if lead > 0.0:
        first = np.asarray(start, dtype=float)
        turn = first + lead * np.array((math.cos(lead_angle), math.sin(lead_angle)))
        head = first + np.outer(np.linspace(0.0, 1.0, 8)[:-1], turn - first)
        rest = looped_stroke(turn, end, loops, radius, n_arcs=n_arcs, side=side, samples=samples)
        return Stroke(tuple(map(tuple, head)) + rest.points, n_arcs)
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    chord = b - a
    distance = float(np.hypot(*chord))
    along = chord / distance if distance > 0.0 else np.array((1.0, 0.0))
    left = side * np.array((-along[1], along[0]))
    t = np.linspace(0.0, 1.0, samples)
    phase = 2.0 * math.pi * loops * t
    u = distance * t - radius * np.sin(phase)
    v = radius * (1.0 - np.cos(phase))
    points = a + np.outer(u, along) + np.outer(v, left)
    return Stroke(tuple(map(tuple, points)), n_arcs)


def arched_stroke(start, end, height: float, *, n_arcs: int | None = None, side: float = 1.0, samples: int = 160,
                  lead: float = 0.0, lead_angle: float = 0.0) -> Stroke:
    """A stroke from ``start`` to ``end`` (px) bulging ``height`` px off the chord: ``v = height sin(pi t)``.

    ``side`` picks the side (left of the chord for +1); ``lead`` and ``lead_angle``
    start with a straight run as in :func:`looped_stroke`.
    """
    if lead > 0.0:
        first = np.asarray(start, dtype=float)
        turn = first + lead * np.array((math.cos(lead_angle), math.sin(lead_angle)))
        head = first + np.outer(np.linspace(0.0, 1.0, 8)[:-1], turn - first)
        rest = arched_stroke(turn, end, height, n_arcs=n_arcs, side=side, samples=samples)
        return Stroke(tuple(map(tuple, head)) + rest.points, n_arcs)
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    chord = b - a
    distance = float(np.hypot(*chord))
    along = chord / distance if distance > 0.0 else np.array((1.0, 0.0))
    left = side * np.array((-along[1], along[0]))
    t = np.linspace(0.0, 1.0, samples)
    points = a + np.outer(distance * t, along) + np.outer(height * np.sin(math.pi * t), left)
    return Stroke(tuple(map(tuple, points)), n_arcs)
