"""What every benchmark shares: progress on stderr, a table on stdout, plots, timing."""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from typing import Callable, Iterable, Sequence, TypeVar

T = TypeVar("T")

DEFAULT_OUT = os.path.join(tempfile.gettempdir(), "game-bench")


def progress(items: Sequence[T], label: str) -> Iterable[T]:
    """Yield ``items`` while drawing ``label [k/n]`` on standard error."""
    total = len(items)
    for index, item in enumerate(items, 1):
        sys.stderr.write(f"\r{label} [{index}/{total}]")
        sys.stderr.flush()
        yield item
    sys.stderr.write("\r" + " " * (len(label) + 16) + "\r")
    sys.stderr.flush()


def print_table(headers: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """Print rows as a Markdown table (ready for an issue note) and return its text."""
    cells = [[_cell(value) for value in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(headers)]
    lines = [
        "| " + " | ".join(h.ljust(w) for h, w in zip(headers, widths)) + " |",
        "|" + "|".join("-" * (w + 2) for w in widths) + "|",
    ]
    lines += ["| " + " | ".join(c.rjust(w) for c, w in zip(row, widths)) + " |" for row in cells]
    text = "\n".join(lines)
    print(text, flush=True)
    return text


def _cell(value: object) -> str:
    if isinstance(value, float):
        if value == 0.0:
            return "0"
        if abs(value) >= 1e4 or abs(value) < 1e-3:
            return f"{value:.3e}"
        return f"{value:.4g}"
    return str(value)


def median_time(function: Callable[[], object], *, repeat: int = 30, min_time: float = 0.0) -> float:
    """Median wall time of one call (s), over ``repeat`` calls after one warm-up."""
    function()
    times = []
    start_all = time.perf_counter()
    while len(times) < repeat or time.perf_counter() - start_all < min_time:
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    times.sort()
    return times[len(times) // 2]


def median_cpu_time(
    function: Callable[[], object], *, repeat: int, clock: Callable[[], float] = time.thread_time
) -> float:
    """Median CPU time of one call (s), over ``repeat`` calls after one warm-up.

    Unlike wall time it does not count the time the process waits for a core
    on a shared machine. ``clock`` is this thread's by default;
    ``time.process_time`` also counts the work of library threads (BLAS).
    """
    function()
    times = []
    for _ in range(repeat):
        start = clock()
        function()
        times.append(clock() - start)
    return statistics.median(times)


def time_frame(update: Callable[[], object], draw: Callable[[], object]) -> tuple[float, float, float]:
    """One frame: wall seconds of ``update()`` and of ``draw()``, and this thread's CPU seconds of both."""
    cpu = time.thread_time()
    start = time.perf_counter()
    update()
    middle = time.perf_counter()
    draw()
    end = time.perf_counter()
    return middle - start, end - middle, time.thread_time() - cpu


def save_figure(figure, out_dir: str, name: str, *, dpi: int = 120) -> str:
    """Lay out ``figure``, write it to ``out_dir/name`` (creating the folder), say where; return the path."""
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name)
    figure.tight_layout()
    figure.savefig(path, dpi=dpi)
    print(f"plot: {path}", flush=True)
    return path


def pyplot():
    """matplotlib's pyplot on the Agg backend, or None (with a note) when not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot skipped: matplotlib is not installed (pip install -e '.[bench]')", file=sys.stderr)
        return None
    return plt
