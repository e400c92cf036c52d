"""``python -m game.bench statics``: inverse statics plus stability, timed, and the
exact threshold against the paper's bound.

Curves are random "drawn" curves in game units (150 to 600 px long, element
lengths uneven, turning about 0.6 rad per element, one element in twelve
looping once more), clamped at a random angle; gravity (0, -900) px/s^2 and
rhoS = 5e-4 as in the game's levels.

Tables:

- time: the median over curves of the median wall time of one
  ``rest_rod`` call (natural curvatures, both thresholds, the rod) and of its
  CPU time (the same on an idle machine; wall time grows when other processes
  share the cores), against the goal and the paper's figures; and the wall
  time per rope with ``rest_rods`` on 100 curves of the same N at once;
- ratio: ``ei_min_exact / ei_min_paper`` over many curves, among those with a
  positive threshold, and the share of rests that are stable for every EI.

The plot (``statics.png`` in ``--out``) shows the time against N and the
distribution of the ratio.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from game.bench import report
from game.solver.curve import ArcCurve
from game.solver.statics import rest_rod, rest_rods

GRAVITY = (0.0, -900.0)
RHO_S = 5e-4
GOALS_MS = {10: 0.1, 30: 0.25}
PAPER_MS = {10: 0.1, 30: 0.5}
BATCH = 100


def drawn_curve(rng: np.random.Generator, n: int) -> ArcCurve:
    """A random curve of ``n`` arcs shaped like a player's stroke (px)."""
    total = rng.uniform(150.0, 600.0)
    lengths = total * rng.dirichlet(np.full(n, 4.0))
    turning = rng.normal(0.0, 0.6, n)
    loops = rng.random(n) < 1.0 / 12.0
    turning[loops] += np.sign(turning[loops]) * 2.0 * math.pi
    return ArcCurve(rng.uniform(0.0, 1280.0, 2), rng.uniform(-math.pi, math.pi), turning / lengths, lengths)




def time_table(sizes: list[int], n_curves: int, repeat: int, rng: np.random.Generator) -> list[tuple]:
    rows = []
    for n in report.progress(sizes, "timing"):
        curves = [drawn_curve(rng, n) for _ in range(n_curves)]
        single = [report.median_time(lambda c=c: rest_rod(c, RHO_S, GRAVITY), repeat=repeat) for c in curves]
        cpu = [report.median_cpu_time(lambda c=c: rest_rod(c, RHO_S, GRAVITY), repeat=repeat) for c in curves]
        batch = [drawn_curve(rng, n) for _ in range(BATCH)]
        batched = report.median_time(lambda: rest_rods(batch, RHO_S, GRAVITY), repeat=max(3, repeat // 5)) / BATCH
        wall, cpu_ms = 1e3 * float(np.median(single)), 1e3 * float(np.median(cpu))
        rows.append((n, wall, cpu_ms, GOALS_MS.get(n, "-"), PAPER_MS.get(n, "-"), 1e3 * batched))
    return rows


def ratio_table(sizes: list[int], n_curves: int, rng: np.random.Generator) -> tuple[list[tuple], list[float]]:
    rows, every_ratio = [], []
    for n in report.progress(sizes, "ratios"):
        rods = rest_rods([drawn_curve(rng, n) for _ in range(n_curves)], RHO_S, GRAVITY)
        ratios = np.array([r.ei_min_exact / r.ei_min_paper for r in rods if r.ei_min_paper > 0.0])
        free = sum(r.ei_min_exact == 0.0 for r in rods) / len(rods)
        if ratios.size:
            every_ratio.extend(ratios.tolist())
            stats = tuple(float(v) for v in (np.median(ratios), np.percentile(ratios, 10), ratios.min(), ratios.max()))
        else:
            stats = ("-", "-", "-", "-")
        rows.append((n, n_curves, round(100.0 * free, 1), *stats))
    return rows, every_ratio


def plot(out_dir: str, times: list[tuple], ratios: list[float]) -> str | None:
    plt = report.pyplot()
    if plt is None:
        return None
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    sizes = [row[0] for row in times]
    left.plot(sizes, [row[1] for row in times], "o-", label="rest_rod, one curve")
    left.plot(sizes, [row[5] for row in times], "s-", label=f"rest_rods, {BATCH} curves (per rope)")
    left.plot(list(PAPER_MS), list(PAPER_MS.values()), "k^", label="paper (2010)")
    left.plot(list(GOALS_MS), list(GOALS_MS.values()), "r_", markersize=20, label="goal")
    left.set_xlabel("N (arcs)")
    left.set_ylabel("median time (ms)")
    left.set_yscale("log")
    left.legend(fontsize=8)
    right.hist(ratios, bins=40)
    right.set_xlabel("ei_min_exact / ei_min_paper")
    right.set_ylabel("curves")
    path = report.save_figure(figure, out_dir, "statics.png", dpi=110)
    plt.close(figure)
    return path


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m game.bench statics", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=report.DEFAULT_OUT, help="folder for the plot")
    parser.add_argument("--quick", action="store_true", help="a few curves only (smoke test)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    quick = args.quick
    sizes = [10, 30] if quick else [5, 10, 20, 30, 50]
    times = time_table(sizes, 3 if quick else 25, 5 if quick else 40, rng)
    print("Inverse statics plus stability (rest_rod), median over curves of the median time:\n")
    headers = ["N", "rest_rod wall (ms)", "rest_rod CPU (ms)", "goal (ms)", "paper (ms)"]
    report.print_table([*headers, f"rest_rods x{BATCH}, per rope (ms)"], times)
    ratio_rows, ratios = ratio_table([2, 5, 10, 20, 30, 50], 40 if quick else 500, rng)
    print("\nExact threshold over the paper's bound (curves with a positive threshold):\n")
    report.print_table(
        ["N", "curves", "stable for every EI (%)", "median exact/paper", "10th pct", "min", "max"], ratio_rows
    )
    plot(args.out, times, ratios)
    return 0
