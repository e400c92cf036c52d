"""Stroke fits in a worker process, so that no frame of the game waits for one.

A fit takes 5 to 15 ms (:func:`game.solver.fit_arcs`): done on the frame the
player releases the mouse (or changes N), it is a hitch. The play scene asks
:meth:`BackgroundFits.ready` instead; the first ask sends the points to one
worker process (on the other core: the main loop keeps its frame rate) and
the preview says "fitting" until the answer is in. Finished fits go to
:func:`game.sim.fit_memory.remember`, so the preview's rope and the world's
rope on the confirming tick both find them there. The worker runs the same
pure function on the same bytes, so this changes no result (a test compares
it bit for bit with a fit in this process).

Decisions: one worker, started with the app (``spawn``: a fresh interpreter,
nothing of pygame or SDL inherited; like every spawned process it imports the
main module, so a script that makes an App with ``background_fits`` keeps its
top level under ``if __name__ == "__main__"``, as the game's entry points do);
when it cannot start or breaks, fits are made in this process as before, and
the game says nothing (a slower frame is all that changes). Tests and
headless tools do not start it.

The worker also fits each asked N's neighbours (:data:`NEIGHBOURS`) before it
is asked for them, so that a player scrolling N sees every next preview at
once; a new stroke's fit never waits behind the last stroke's neighbours
(those not yet started are cancelled when it is asked).
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import time
from concurrent.futures.process import BrokenProcessPool
from typing import NamedTuple

import numpy as np

from game.sim import fit_memory
from game.solver.curve import ArcCurve

PATIENCE = 1.5
"""Seconds a preview waits for the worker before the fit is made in this process after all
(a worker still starting up, or stuck): a preview never stays "fitting" for long."""


NEIGHBOURS = (-1, 1)
"""N on either side of an asked fit that the worker fits too, unasked (the next previews when N is scrolled)."""

JOIN_SECONDS = 1.0
"""Seconds :meth:`BackgroundFits.close` lets the worker finish before it is terminated."""
STOP_SECONDS = 1.0
"""Seconds given to a terminated (then a killed) worker to go."""


def _fit(points: np.ndarray, n_arcs: int) -> tuple:
    """The worker's job: the fit's fields (plain arrays pickle; an ArcCurve is rebuilt by the caller)."""
    from game.solver import fit_arcs

    curve = fit_arcs(points, n_arcs)
    return curve.origin, curve.theta0, curve.curvatures, curve.lengths


def _warm_up() -> None:
    """Load the solver in the worker before the first stroke needs it."""
    import importlib

    importlib.import_module("game.solver.fitting.fit")


class _Pending(NamedTuple):
    """A fit sent to the worker: its points and N, its future, and when the preview first asked for it
    (None for a neighbour nobody has asked for yet)."""

    points: np.ndarray
    n_arcs: int
    future: concurrent.futures.Future
    asked: float | None


class BackgroundFits:
    """Fits of stroke points done by a worker process (see the module docstring).

    Parameters
    ----------
    enabled : bool
        Start the worker; False makes :meth:`ready` always true (fits happen
        where they are asked for, in this process).
    """

    def __init__(self, enabled: bool = True) -> None:
        self._pool: concurrent.futures.ProcessPoolExecutor | None = None
        self._pending: dict[tuple, _Pending] = {}
        self._failed: set[tuple] = set()
        if enabled:
            try:
                self._pool = concurrent.futures.ProcessPoolExecutor(
                    max_workers=1, mp_context=multiprocessing.get_context("spawn")
                )
                self._pool.submit(_warm_up)
            except (OSError, RuntimeError, ValueError):
                self._pool = None

    @property
    def working(self) -> bool:
        """Whether a worker process is there to fit."""
        return self._pool is not None

    def ready(self, points: np.ndarray, n_arcs: int) -> bool:
        """Whether asking :func:`game.sim.fit_memory.fit` for this fit now costs no wait.

        True when the fit is remembered, when the worker failed on it (the
        fit in this process then raises the same refusal, at once), when it
        has waited :data:`PATIENCE` seconds, or when there is no worker.
        Otherwise the fit is sent to the worker (once) and False is returned
        until it is back.
        """
        points = np.ascontiguousarray(points, dtype=float)
        self.poll()
        if self._pool is None:
            return True
        if fit_memory.known(points, n_arcs):
            self._neighbours(points, n_arcs)
            return True
        key = fit_memory.key(points, n_arcs)
        if key in self._failed:
            return True
        pending = self._pending.get(key)
        if pending is None:
            self._cancel_neighbours_of_others(key)
            if not self._submit(points, n_arcs, time.monotonic()):
                return True
            self._neighbours(points, n_arcs)
            return False
        if pending.asked is None:
            # a neighbour the preview now waits for: its patience starts with the ask
            self._pending[key] = pending._replace(asked=time.monotonic())
            return False
        return time.monotonic() - pending.asked > PATIENCE

    def _submit(self, points: np.ndarray, n_arcs: int, asked: float | None) -> bool:
        """Send one fit to the worker; False (and no worker any more) when it is broken."""
        try:
            future = self._pool.submit(_fit, points.copy(), int(n_arcs))
        except (BrokenProcessPool, RuntimeError):
            self.close()
            return False
        self._pending[fit_memory.key(points, n_arcs)] = _Pending(points.copy(), int(n_arcs), future, asked)
        return True

    def _neighbours(self, points: np.ndarray, n_arcs: int) -> None:
        """Send the :data:`NEIGHBOURS` of an asked fit that are neither known, on their way nor refused."""
        for step in NEIGHBOURS:
            n = int(n_arcs) + step
            key = fit_memory.key(points, n)
            if n >= 1 and self._pool is not None and key not in self._pending and key not in self._failed \
                    and not fit_memory.known(points, n):
                self._submit(points, n, None)

    def _cancel_neighbours_of_others(self, key: tuple) -> None:
        """Drop the unasked neighbours of other strokes that the worker has not started: a new stroke first."""
        for other, pending in list(self._pending.items()):
            if pending.asked is None and other[:2] != key[:2] and pending.future.cancel():
                del self._pending[other]

    def poll(self) -> None:
        """Hand the finished fits to :mod:`game.sim.fit_memory`."""
        for key, (points, n_arcs, future, _) in list(self._pending.items()):
            if not future.done():
                continue
            del self._pending[key]
            try:
                origin, theta0, curvatures, lengths = future.result()
            except BrokenProcessPool:
                self.close()
                return
            except Exception:  # the fit's own refusal, whatever it is: this process repeats it at once
                self._failed.add(key)
                continue
            fit_memory.remember(points, n_arcs, ArcCurve(origin, theta0, curvatures, lengths))

    def close(self) -> None:
        """Stop the worker (pending fits are dropped; later fits happen in this process).

        Never waits long: a worker still busy after :data:`JOIN_SECONDS` is
        terminated, then killed. Without that, a stuck fit would hang the
        interpreter's exit, which joins every worker of an executor.
        """
        pool, self._pool = self._pool, None
        self._pending.clear()
        if pool is None:
            return
        # private, but the executor has no public way to stop a worker that does not return
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        deadline = time.monotonic() + JOIN_SECONDS
        for process in processes:
            process.join(max(0.0, deadline - time.monotonic()))
        for process in processes:
            for stop in (process.terminate, process.kill):
                if process.is_alive():
                    stop()
                    process.join(STOP_SECONDS)
