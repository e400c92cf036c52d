"""A varied, reproducible set of strokes for tests and the fitting benchmark.

Synthetic shapes (loops, a spiral, S-curves, a hook, a near-straight line,
an Euler spiral, a damped wave) are sampled the way a pointer samples a
hand: at a fixed time step while the speed varies along the stroke (slow at
both ends, fast in the middle), so the spacing is uneven; a resting pen at
the start gives repeated samples; coordinates are rounded to whole pixels;
optional jitter is added before rounding. Fast variants have 15 to 30 points.

Real pen strokes come from the Hershey Simplex stroke font (A. V. Hershey,
U.S. National Bureau of Standards, 1967; public domain), whose glyphs are
polylines on a grid about 21 units tall: a handful of single-stroke glyphs,
scaled by 12 to pixels. Coordinates as in Paul Bourke's widely copied table
of the Simplex font (read from a public repository's VectorFont.js), y up.

Everything is in pixels, y up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Hershey Simplex single-stroke glyphs (font units, y up).
HERSHEY_SIMPLEX = {
    "S": [(17, 18), (15, 20), (12, 21), (8, 21), (5, 20), (3, 18), (3, 16), (4, 14), (5, 13), (7, 12),
          (13, 10), (15, 9), (16, 8), (17, 6), (17, 3), (15, 1), (12, 0), (8, 0), (5, 1), (3, 3)],
    "2": [(4, 16), (4, 17), (5, 19), (6, 20), (8, 21), (12, 21), (14, 20), (15, 19), (16, 17), (16, 15),
          (15, 13), (13, 10), (3, 0), (17, 0)],
    "6": [(16, 18), (15, 20), (12, 21), (10, 21), (7, 20), (5, 17), (4, 12), (4, 7), (5, 3), (7, 1),
          (10, 0), (11, 0), (14, 1), (16, 3), (17, 6), (17, 7), (16, 10), (14, 12), (11, 13), (10, 13),
          (7, 12), (5, 10), (4, 7)],
    "8": [(8, 21), (5, 20), (4, 18), (4, 16), (5, 14), (7, 13), (11, 12), (14, 11), (16, 9), (17, 7),
          (17, 4), (16, 2), (15, 1), (12, 0), (8, 0), (5, 1), (4, 2), (3, 4), (3, 7), (4, 9), (6, 11),
          (9, 12), (13, 13), (15, 14), (16, 16), (16, 18), (15, 20), (12, 21), (8, 21)],
    "9": [(16, 14), (15, 11), (13, 9), (10, 8), (9, 8), (6, 9), (4, 11), (3, 14), (3, 15), (4, 18),
          (6, 20), (9, 21), (10, 21), (13, 20), (15, 18), (16, 14), (16, 9), (15, 4), (13, 1), (10, 0),
          (8, 0), (5, 1), (4, 3)],
    "C": [(18, 16), (17, 18), (15, 20), (13, 21), (9, 21), (7, 20), (5, 18), (4, 16), (3, 13), (3, 8),
          (4, 5), (5, 3), (7, 1), (9, 0), (13, 0), (15, 1), (17, 3), (18, 5)],
    "J": [(12, 21), (12, 5), (11, 2), (10, 1), (8, 0), (6, 0), (4, 1), (3, 2), (2, 5), (2, 7)],
    "s_lower": [(14, 11), (13, 13), (10, 14), (7, 14), (4, 13), (3, 11), (4, 9), (6, 8), (11, 7), (13, 6),
          (14, 4), (14, 3), (13, 1), (10, 0), (7, 0), (4, 1), (3, 3)],
    "e_lower": [(3, 8), (15, 8), (15, 10), (14, 12), (13, 13), (11, 14), (8, 14), (6, 13), (4, 11), (3, 8),
          (3, 6), (4, 3), (6, 1), (8, 0), (11, 0), (13, 1), (15, 3)],
    "at_sign": [(18, 16), (17, 8), (17, 6), (19, 5), (21, 5), (23, 7), (24, 10), (24, 12), (23, 15), (22, 17),
          (20, 19), (18, 20), (15, 21), (12, 21), (9, 20), (7, 19), (5, 17), (4, 15), (3, 12), (3, 9),
          (4, 6), (5, 4), (7, 2), (9, 1), (12, 0), (15, 0), (18, 1), (20, 2), (21, 3)],
}
#: More Hershey Simplex glyphs, never used while tuning the fit (held out): single strokes, or the
#: named stroke of a glyph of several. Read from the Simplex table as distributed by James Hurt,
#: in a public repository's copy (a Rust source listing all 95 glyphs), y up.
HERSHEY_HELD_OUT = {
    "0": [(9, 21), (6, 20), (4, 17), (3, 12), (3, 9), (4, 4), (6, 1), (9, 0), (11, 0), (14, 1), (16, 4),
          (17, 9), (17, 12), (16, 17), (14, 20), (11, 21), (9, 21)],
    "3": [(5, 21), (16, 21), (10, 13), (13, 13), (15, 12), (16, 11), (17, 8), (17, 6), (16, 3), (14, 1),
          (11, 0), (8, 0), (5, 1), (4, 2), (3, 4)],
    "5": [(15, 21), (5, 21), (4, 12), (5, 13), (8, 14), (11, 14), (14, 13), (16, 11), (17, 8), (17, 6),
          (16, 3), (14, 1), (11, 0), (8, 0), (5, 1), (4, 2), (3, 4)],
    "O": [(9, 21), (7, 20), (5, 18), (4, 16), (3, 13), (3, 8), (4, 5), (5, 3), (7, 1), (9, 0), (13, 0),
          (15, 1), (17, 3), (18, 5), (19, 8), (19, 13), (18, 16), (17, 18), (15, 20), (13, 21), (9, 21)],
    "U": [(4, 21), (4, 6), (5, 3), (7, 1), (10, 0), (12, 0), (15, 1), (17, 3), (18, 6), (18, 21)],
    "G_bowl": [(18, 16), (17, 18), (15, 20), (13, 21), (9, 21), (7, 20), (5, 18), (4, 16), (3, 13), (3, 8),
               (4, 5), (5, 3), (7, 1), (9, 0), (13, 0), (15, 1), (17, 3), (18, 5), (18, 8)],
    "c_lower": [(15, 11), (13, 13), (11, 14), (8, 14), (6, 13), (4, 11), (3, 8), (3, 6), (4, 3), (6, 1),
                (8, 0), (11, 0), (13, 1), (15, 3)],
    "o_lower": [(8, 14), (6, 13), (4, 11), (3, 8), (3, 6), (4, 3), (6, 1), (8, 0), (11, 0), (13, 1), (15, 3),
                (16, 6), (16, 8), (15, 11), (13, 13), (11, 14), (8, 14)],
    "ampersand": [(23, 12), (23, 13), (22, 14), (21, 14), (20, 13), (19, 11), (17, 6), (15, 3), (13, 1),
                  (11, 0), (7, 0), (5, 1), (4, 2), (3, 4), (3, 6), (4, 8), (5, 9), (12, 13), (13, 14),
                  (14, 16), (14, 18), (13, 20), (11, 21), (9, 20), (8, 18), (8, 16), (9, 13), (11, 10),
                  (16, 3), (18, 1), (20, 0), (22, 0), (23, 1), (23, 2)],
    "paren": [(11, 25), (9, 23), (7, 20), (5, 16), (4, 11), (4, 7), (5, 2), (7, -2), (9, -5), (11, -7)],
    "tilde": [(3, 6), (3, 8), (4, 11), (6, 12), (8, 12), (10, 11), (14, 8), (16, 7), (18, 7), (20, 8),
              (21, 10)],
    "j_tail": [(6, 14), (6, -3), (5, -6), (3, -7), (1, -7)],
}
HERSHEY_SCALE = 12.0
HERSHEY_SOURCE = (
    "Hershey Simplex font (A. V. Hershey, U.S. National Bureau of Standards, 1967), "
    "public domain; glyph table as in Paul Bourke's Simplex listing"
)


@dataclass(frozen=True, eq=False)
class CorpusStroke:
    """One test stroke.

    Attributes
    ----------
    name : str
    points : ndarray, shape (n, 2)
        What a pointer would report: whole pixels, uneven spacing, repeats.
    clean : ndarray, shape (k, 2)
        The noise-free curve, densely sampled (the Hershey polyline itself).
    source : str
    """

    name: str
    points: np.ndarray
    clean: np.ndarray
    source: str


def _arclength(points: np.ndarray) -> np.ndarray:
    return np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))))


def pointer_samples(clean: np.ndarray, rng: np.random.Generator, *, mean_step: float,
                    jitter: float = 0.0, rest: int = 3) -> np.ndarray:
    """Sample a dense curve as a pointer would, at whole pixels.

    Parameters
    ----------
    clean : ndarray, shape (k, 2), dense
    rng : numpy Generator
    mean_step : float
        Mean distance between samples (px).
    jitter : float
        Root mean square displacement of the hand's jitter (px): Gaussian with
        ``jitter / sqrt(2)`` per coordinate, independent from sample to sample.
    rest : int
        Repeated samples of the first point (a resting pen).

    Returns
    -------
    ndarray, shape (n, 2), integer-valued floats.
    """
    s = _arclength(clean)
    count = max(8, int(round(s[-1] / mean_step)))
    tau = np.linspace(0.0, 1.0, 4 * count)
    # speed: slow at the ends, fast in the middle, with a random wobble
    phase = rng.uniform(0.0, 2.0 * np.pi)
    speed = 0.25 + np.sin(np.pi * tau) ** 2 + 0.3 * np.sin(7.0 * tau + phase) ** 2
    travelled = np.concatenate(([0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]))))
    times = np.linspace(0.0, travelled[-1], count)
    where = np.interp(times, travelled, np.linspace(0.0, s[-1], len(tau)))
    xy = np.stack([np.interp(where, s, clean[:, k]) for k in range(2)], axis=-1)
    if jitter > 0.0:
        xy = xy + rng.normal(0.0, jitter / np.sqrt(2.0), xy.shape)
    xy = np.round(xy)
    return np.concatenate((np.repeat(xy[:1], rest, axis=0), xy))


def _dense(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.stack((x, y), axis=-1)


def clean_shapes() -> dict[str, np.ndarray]:
    """The synthetic shapes, densely sampled (px)."""
    t = np.linspace(0.0, 1.0, 4001)
    shapes = {}
    a = t * (2.0 * np.pi + 2.4) - 1.2
    shapes["loop"] = _dense(300 + 35 * a - 70 * np.sin(a), 300 - 70 * np.cos(a))
    a = t * (4.0 * np.pi + 2.4) - 1.2
    shapes["double_loop"] = _dense(200 + 30 * a - 55 * np.sin(a), 300 - 55 * np.cos(a))
    theta = t * 4.0 * np.pi
    radius = 16 + 14 * theta
    shapes["spiral"] = _dense(400 + radius * np.cos(theta), 400 + radius * np.sin(theta))
    shapes["s_curve"] = _dense(100 + 420 * t, 300 + 90 * np.sin(2 * np.pi * t))
    arc = np.clip((t - 0.45) / 0.55, 0.0, 1.0) * 1.5 * np.pi
    straight = np.clip(t / 0.45, 0.0, 1.0) * 220.0
    shapes["hook"] = _dense(100 + straight + 60 * np.sin(arc), 400 - 60 * (1 - np.cos(arc)))
    shapes["near_straight"] = _dense(80 + 520 * t, 200 + 4 * np.sin(3 * t) + 18 * t)
    s = t * 520.0
    heading = s * s / (2.0 * 240.0**2)
    step = np.diff(s)
    shapes["euler_spiral"] = _dense(
        100 + np.concatenate(([0.0], np.cumsum(0.5 * (np.cos(heading[1:]) + np.cos(heading[:-1])) * step))),
        100 + np.concatenate(([0.0], np.cumsum(0.5 * (np.sin(heading[1:]) + np.sin(heading[:-1])) * step))),
    )
    x = 600 * t
    shapes["damped_wave"] = _dense(60 + x, 300 + 70 * np.sin(x / 45) * (1 - 0.8 * t))
    theta = t * 1.6 * np.pi
    shapes["arc"] = _dense(300 + 130 * np.cos(theta), 300 + 130 * np.sin(theta))
    return shapes


def extra_shapes() -> dict[str, np.ndarray]:
    """More shapes, added after the fit was tuned: a ruler line, a slight bow, a curl and a figure eight (px)."""
    t = np.linspace(0.0, 1.0, 4001)
    shapes = {}
    shapes["ruler_line"] = _dense(120 + 430 * t, 380 - 160 * t)
    shapes["slight_bow"] = _dense(100 + 500 * t, 250 + 9 * np.sin(np.pi * t))
    # one turn of a 28 px circle on a straight line, eased in and out: a loop, continuous at both ends
    ramp = np.clip((t - 0.4) / 0.2, 0.0, 1.0)
    phi = 2.0 * np.pi * ramp * ramp * (3.0 - 2.0 * ramp)
    shapes["curl"] = _dense(100 + 420 * t - 28 * np.sin(phi), 300 + 28 * (1 - np.cos(phi)))
    theta = t * 2.0 * np.pi
    shapes["figure_eight"] = _dense(350 + 150 * np.sin(theta), 300 + 90 * np.sin(2.0 * theta))
    return shapes


def hershey_strokes(glyphs: dict | None = None) -> list[CorpusStroke]:
    """Hershey glyphs (default: the tuning set) as strokes: their own vertices, scaled to px and rounded."""
    strokes = []
    for glyph, vertices in (HERSHEY_SIMPLEX if glyphs is None else glyphs).items():
        points = np.round(np.asarray(vertices, dtype=float) * HERSHEY_SCALE + 50.0)
        strokes.append(CorpusStroke(f"hershey_{glyph}", points, points.copy(), HERSHEY_SOURCE))
    return strokes


def synthetic_strokes(seed: int = 0, *, jitter: float = 0.0, shapes: dict | None = None) -> list[CorpusStroke]:
    """Every synthetic shape (default :func:`clean_shapes`) as a slow stroke (2 to 6 px apart) and a fast one (15 to 30 points)."""
    rng = np.random.default_rng(seed)
    strokes = []
    for name, clean in (clean_shapes() if shapes is None else shapes).items():
        length = _arclength(clean)[-1]
        slow = pointer_samples(clean, rng, mean_step=rng.uniform(2.0, 6.0), jitter=jitter)
        fast = pointer_samples(clean, rng, mean_step=length / rng.integers(15, 31), jitter=jitter, rest=1)
        source = "synthetic" + (f", jitter {jitter:g} px" if jitter else "")
        strokes.append(CorpusStroke(name, slow, clean, source))
        strokes.append(CorpusStroke(f"{name}_fast", fast, clean, source))
    return strokes


def corpus(seed: int = 0) -> list[CorpusStroke]:
    """The benchmark's stroke set: the synthetic strokes and the Hershey glyphs the fit was tuned on,
    then the held-out ones: more shapes (1 px jitter), fast ones among them, and more glyphs."""
    held_out = synthetic_strokes(seed + 1, jitter=1.0, shapes=extra_shapes())
    return synthetic_strokes(seed) + hershey_strokes() + held_out + hershey_strokes(HERSHEY_HELD_OUT)
