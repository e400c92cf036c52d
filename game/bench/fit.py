"""``python -m game.bench fit``: stroke to arcs, error and time against N, ours against the paper's.

For every N in 4, 8, 12, 16, 20 and every stroke of
:func:`game.bench.stroke_corpus.corpus` (synthetic pointer strokes with
loops, spirals, S-curves, hooks, near-straight lines, fast 15-30 point
variants, Hershey font glyphs), the methods fit the same points:

- ours alone: :func:`~game.solver.fitting.fit.fit_arcs`, each N on its own
  (what one preview costs);
- ours in a series: :func:`~game.solver.fitting.fit.fit_series` over all five
  N, each fit a start for its neighbours (what a game that keeps the
  neighbouring N ready shows);
- the paper's method (:func:`~game.bench.paper_fit.paper_fit`);

- error: discrete Frechet distance (px) between the fitted curve sampled at
  300 points evenly in arclength and the stroke polyline resampled at 300
  points evenly in arclength;
- worse than the paper: strokes where ours is worse than the paper's method
  by more than ``NOISE`` px (goal 0 at every N);
- rises with N: strokes where ours is worse than at the previous N of the
  table by more than ``NOISE`` px (goal 0);
- added loops: fits with more self-crossings than the stroke polyline;
- time: median wall time of one whole fit from raw points (smoothing,
  segmentation, reconstruction and, for ours, refinement), the median over
  strokes of per-stroke medians, and processor time for ours.

Then the speed goal at N = 18: the median processor time over the
benchmark's strokes and over 150 to 300-point hand strokes (the load average
is printed with it, the machine is shared).
Prints Markdown tables on stdout, progress on stderr, and writes
``fit_error_time.png`` into ``--out``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from game.bench import report
from game.bench.frechet import discrete_frechet
from game.bench.paper_fit import paper_fit
from game.bench.stroke_corpus import clean_shapes, corpus, pointer_samples
from game.solver.fitting.fit import count_self_crossings, fit_arcs, fit_series, max_arcs
from game.solver.fitting.stroke import resample_polyline

ARC_COUNTS = (4, 8, 12, 16, 20)
SAMPLES = 300
#: Differences in error below this (px) are noise, not a worse fit.
NOISE = 0.5
#: N of the speed goal, and its goal (ms, median processor time).
SPEED_ARCS, SPEED_GOAL_MS = 18, 5.0


def frechet_error(curve, points: np.ndarray) -> float:
    """The issue's measure: curve at 300 points against the stroke polyline resampled at 300 (px)."""
    stroke = resample_polyline(np.asarray(points, dtype=float), SAMPLES)
    return discrete_frechet(curve.sample(SAMPLES), stroke)


def _time(function, repeat: int) -> float:
    return report.median_time(function, repeat=repeat)


def median_cpu_time(function, repeat: int) -> float:
    """Median processor time of one call (s): what the fit costs, whatever else the machine runs.

    Wall time on a shared 2-core machine includes the time the process waits
    for a core; the process clock does not, so both are reported (the
    process clock, so that work in BLAS threads counts too).
    """
    return report.median_cpu_time(function, repeat=repeat, clock=time.process_time)


def load_average() -> str:
    """The 1-minute load average, for the record (``n/a`` where the OS has none)."""
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except (AttributeError, OSError):
        return "n/a"


def speed_stroke(count: int = 300, shape: str = "loop", seed: int = 7) -> np.ndarray:
    """A ``count``-point pointer stroke with 1 px jitter (the loop shape by default), as the speed goal asks."""
    clean = clean_shapes()[shape]
    length = float(np.sum(np.hypot(*np.diff(clean, axis=0).T)))
    rng = np.random.default_rng(seed)
    points = pointer_samples(clean, rng, mean_step=length / count, jitter=1.0, rest=0)
    return points[:count]


def hand_strokes() -> list[np.ndarray]:
    """150 to 300-point hand strokes of every synthetic shape, for the speed goal."""
    return [speed_stroke(count, shape, seed) for seed, shape in enumerate(clean_shapes())
            for count in (150, 300)]


def _counts(errors: np.ndarray, paper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per N: strokes worse than the paper by more than NOISE, and strokes worse than at the previous N."""
    worse = np.count_nonzero(errors > paper + NOISE, axis=0)
    rises = np.concatenate(([0], np.count_nonzero(errors[:, 1:] > errors[:, :-1] + NOISE, axis=0)))
    return worse, rises


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench fit", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="smoke test: few strokes, two N, few repeats")
    parser.add_argument("--seed", type=int, default=0, help="seed of the synthetic strokes")
    args = parser.parse_args(argv)

    strokes = corpus(args.seed)
    arc_counts = ARC_COUNTS
    repeat, speed_repeat = 3, 15
    if args.quick:
        strokes, arc_counts, repeat, speed_repeat = strokes[::6], (4, 12), 1, 3

    stroke_loops = [count_self_crossings(resample_polyline(s.points, SAMPLES)) for s in strokes]
    shape = (len(strokes), len(arc_counts))
    alone, series, paper = np.empty(shape), np.empty(shape), np.empty(shape)
    alone_loops, series_loops, paper_loops = np.zeros(shape, bool), np.zeros(shape, bool), np.zeros(shape, bool)
    alone_t, alone_cpu, series_t, paper_t = (np.empty(shape) for _ in range(4))
    started = time.perf_counter()
    for i, (stroke, loops) in enumerate(zip(report.progress(strokes, "strokes"), stroke_loops, strict=True)):
        points = stroke.points
        fits = fit_series(points, arc_counts)
        series_time = _time(lambda points=points: fit_series(points, arc_counts), repeat) / len(arc_counts)
        for j, n in enumerate(arc_counts):
            ours, theirs = fit_arcs(points, n), paper_fit(points, n)
            alone[i, j], paper[i, j] = frechet_error(ours, points), frechet_error(theirs, points)
            series[i, j] = frechet_error(fits[n].curve, points)
            alone_loops[i, j] = count_self_crossings(ours.sample(SAMPLES)) > loops
            series_loops[i, j] = count_self_crossings(fits[n].curve.sample(SAMPLES)) > loops
            paper_loops[i, j] = count_self_crossings(theirs.sample(SAMPLES)) > loops
            alone_t[i, j] = _time(lambda points=points, n=n: fit_arcs(points, n), repeat)
            alone_cpu[i, j] = median_cpu_time(lambda points=points, n=n: fit_arcs(points, n), repeat)
            paper_t[i, j] = _time(lambda points=points, n=n: paper_fit(points, n), repeat)
            series_t[i, j] = series_time

    alone_worse, alone_rises = _counts(alone, paper)
    series_worse, series_rises = _counts(series, paper)
    rows = []
    for j, n in enumerate(arc_counts):
        rows.append((n, float(alone[:, j].mean()), float(series[:, j].mean()), float(paper[:, j].mean()),
                     f"{alone_worse[j]}/{series_worse[j]}", f"{alone_rises[j]}/{series_rises[j]}",
                     float(series[:, j].max()), float(paper[:, j].max()),
                     1e3 * float(np.median(alone_t[:, j])), 1e3 * float(np.median(alone_cpu[:, j])),
                     1e3 * float(np.median(series_t[:, j])), 1e3 * float(np.median(paper_t[:, j])),
                     f"{alone_loops[:, j].sum()}/{series_loops[:, j].sum()}/{paper_loops[:, j].sum()}"))
    print(f"Fit of {len(strokes)} strokes (seed {args.seed}); Frechet error in px, "
          f"{SAMPLES} samples each side; 'alone' fits each N on its own, 'series' fits all N "
          f"together (fit_series); worse / rises: strokes more than {NOISE:g} px worse than the paper / "
          f"than at the previous N (alone/series); time of one whole fit from raw points "
          f"(wall, and processor time for ours alone; series: its time over N; load average {load_average()}).\n")
    report.print_table(
        ("N", "alone mean px", "series mean px", "paper mean px", "worse than paper", "rises with N",
         "series max px", "paper max px", "alone median ms", "alone CPU ms", "series ms per N",
         "paper median ms", "added loops alone/series/paper"),
        rows,
    )

    corpus_points = [s.points for s in strokes if max_arcs(s.points) >= SPEED_ARCS]
    hand = hand_strokes()
    speed_rows = []
    for label, group in (("benchmark strokes", corpus_points), ("150-300 point hand strokes", hand)):
        cpu, wall = [], []
        for points in report.progress(group, f"speed, {label}"):
            cpu.append(median_cpu_time(lambda points=points: fit_arcs(points, SPEED_ARCS), speed_repeat))
            wall.append(_time(lambda points=points: fit_arcs(points, SPEED_ARCS), speed_repeat))
        speed_rows.append((label, len(group), 1e3 * statistics.median(wall), 1e3 * statistics.median(cpu),
                           1e3 * max(cpu), SPEED_GOAL_MS))
    print(f"\nSpeed goal: N = {SPEED_ARCS}, median over strokes of the median of {speed_repeat} fits each "
          f"(load average {load_average()} on {os.cpu_count()} cores).\n")
    report.print_table(
        ("strokes", "count", "median wall ms", "median CPU ms", "slowest stroke CPU ms", "goal ms"),
        speed_rows,
    )
    summary = [(n, float(series[:, j].mean()), float(paper[:, j].mean()), float(np.median(alone_t[:, j])),
                float(np.median(paper_t[:, j]))) for j, n in enumerate(arc_counts)]
    print(f"\ntotal bench time {time.perf_counter() - started:.1f} s")

    plt = report.pyplot()
    if plt is not None:
        n_values = [row[0] for row in summary]
        figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
        left.semilogy(n_values, [row[1] for row in summary], "o-", label="ours (series)")
        left.semilogy(n_values, [row[2] for row in summary], "s--", label="paper (DP + Lemma 5.1)")
        left.set_xlabel("N arcs")
        left.set_ylabel("mean discrete Frechet error (px)")
        left.legend()
        left.grid(True, which="both", alpha=0.3)
        right.plot(n_values, [1e3 * row[3] for row in summary], "o-", label="ours")
        right.plot(n_values, [1e3 * row[4] for row in summary], "s--", label="paper")
        right.axhline(SPEED_GOAL_MS, color="grey", lw=0.8, ls=":", label=f"goal {SPEED_GOAL_MS:g} ms (N = 18)")
        right.set_xlabel("N arcs")
        right.set_ylabel("median time per fit (ms)")
        right.legend()
        right.grid(True, alpha=0.3)
        report.save_figure(figure, args.out, "fit_error_time.png", dpi=110)
    return 0
