"""``python -m game.bench fit``: stroke to arcs, error and time against N, ours against the paper's.

For every N in 4, 8, 12, 16, 20 and every stroke of
:func:`game.bench.stroke_corpus.corpus` (synthetic pointer strokes with
loops, spirals, S-curves, hooks, near-straight lines, fast 15-30 point
variants, and Hershey font glyphs), both methods fit the same points:

- error: discrete Frechet distance (px) between the fitted curve sampled at
  300 points evenly in arclength and the stroke polyline resampled at 300
  points evenly in arclength;
- added loops: fits with more self-crossings than the stroke polyline;
- time: median wall time of one whole fit from raw points (smoothing,
  segmentation, reconstruction and, for ours, refinement), the median over
  strokes of per-stroke medians.

Then the speed goal: a 300-point stroke at N = 18, median of many fits, in
wall time and in processor time (the machine is shared; the load average is
printed with it).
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
from game.solver.fitting.fit import count_self_crossings, fit_arcs
from game.solver.fitting.stroke import resample_polyline

ARC_COUNTS = (4, 8, 12, 16, 20)
SAMPLES = 300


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


def speed_stroke(count: int = 300) -> np.ndarray:
    """A 300-point pointer stroke (the loop shape), as the speed goal asks."""
    clean = clean_shapes()["loop"]
    length = float(np.sum(np.hypot(*np.diff(clean, axis=0).T)))
    rng = np.random.default_rng(7)
    points = pointer_samples(clean, rng, mean_step=length / count, rest=0)
    return points[:count]


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench fit", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="smoke test: few strokes, two N, few repeats")
    parser.add_argument("--seed", type=int, default=0, help="seed of the synthetic strokes")
    args = parser.parse_args(argv)

    strokes = corpus(args.seed)
    arc_counts = ARC_COUNTS
    repeat, speed_repeat = 5, 200
    if args.quick:
        strokes, arc_counts, repeat, speed_repeat = strokes[::6], (4, 12), 1, 10

    stroke_loops = [count_self_crossings(resample_polyline(s.points, SAMPLES)) for s in strokes]
    rows, summary = [], []
    started = time.perf_counter()
    for n in arc_counts:
        ours_err, paper_err, ours_t, paper_t, ours_cpu_t = [], [], [], [], []
        ours_loops = paper_loops = 0
        for stroke, loops in zip(report.progress(strokes, f"N = {n}"), stroke_loops):
            ours = fit_arcs(stroke.points, n)
            paper = paper_fit(stroke.points, n)
            ours_err.append(frechet_error(ours, stroke.points))
            paper_err.append(frechet_error(paper, stroke.points))
            ours_loops += count_self_crossings(ours.sample(SAMPLES)) > loops
            paper_loops += count_self_crossings(paper.sample(SAMPLES)) > loops
            ours_t.append(_time(lambda: fit_arcs(stroke.points, n), repeat))
            ours_cpu_t.append(median_cpu_time(lambda: fit_arcs(stroke.points, n), repeat))
            paper_t.append(_time(lambda: paper_fit(stroke.points, n), repeat))
        mean_ours, mean_paper = float(np.mean(ours_err)), float(np.mean(paper_err))
        summary.append((n, mean_ours, mean_paper, statistics.median(ours_t), statistics.median(paper_t)))
        rows.append((n, mean_ours, mean_paper, f"{100.0 * (1.0 - mean_ours / mean_paper):.0f}%",
                     float(np.max(ours_err)), float(np.max(paper_err)),
                     1e3 * statistics.median(ours_t), 1e3 * statistics.median(ours_cpu_t),
                     1e3 * statistics.median(paper_t),
                     f"{ours_loops}/{len(strokes)}", f"{paper_loops}/{len(strokes)}"))

    print(f"Fit of {len(strokes)} strokes (seed {args.seed}); Frechet error in px, "
          f"{SAMPLES} samples each side; time of one whole fit from raw points "
          f"(wall, and processor time for ours; load average {load_average()}).\n")
    report.print_table(
        ("N", "ours mean px", "paper mean px", "ours below paper", "ours max px", "paper max px",
         "ours median ms", "ours CPU ms", "paper median ms", "ours added loops", "paper added loops"),
        rows,
    )

    points = speed_stroke()
    for _ in report.progress([0], "speed goal"):
        ours_ms = 1e3 * report.median_time(lambda: fit_arcs(points, 18), repeat=speed_repeat)
        paper_ms = 1e3 * report.median_time(lambda: paper_fit(points, 18), repeat=speed_repeat)
        ours_cpu = 1e3 * median_cpu_time(lambda: fit_arcs(points, 18), speed_repeat)
        paper_cpu = 1e3 * median_cpu_time(lambda: paper_fit(points, 18), speed_repeat)
    print(f"\nSpeed goal: {len(points)}-point stroke, N = 18, median of {speed_repeat} fits "
          f"(load average {load_average()} on {os.cpu_count()} cores).\n")
    report.print_table(
        ("method", "median wall ms", "median CPU ms", "goal ms"),
        [("ours (refinement included)", ours_ms, ours_cpu, 8.0), ("paper (no refinement)", paper_ms, paper_cpu, "")],
    )
    print(f"\ntotal bench time {time.perf_counter() - started:.1f} s")

    plt = report.pyplot()
    if plt is not None:
        n_values = [row[0] for row in summary]
        figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
        left.semilogy(n_values, [row[1] for row in summary], "o-", label="ours (refined)")
        left.semilogy(n_values, [row[2] for row in summary], "s--", label="paper (DP + Lemma 5.1)")
        left.set_xlabel("N arcs")
        left.set_ylabel("mean discrete Frechet error (px)")
        left.legend()
        left.grid(True, which="both", alpha=0.3)
        right.plot(n_values, [1e3 * row[3] for row in summary], "o-", label="ours")
        right.plot(n_values, [1e3 * row[4] for row in summary], "s--", label="paper")
        right.axhline(8.0, color="grey", lw=0.8, ls=":", label="goal 8 ms (300 points, N = 18)")
        right.set_xlabel("N arcs")
        right.set_ylabel("median time per fit (ms)")
        right.legend()
        right.grid(True, alpha=0.3)
        report.save_figure(figure, args.out, "fit_error_time.png", dpi=110)
    return 0
