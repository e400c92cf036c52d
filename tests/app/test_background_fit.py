"""Fits in the worker process are the fits of this process, bit for bit; the preview waits for them."""

import time

import numpy as np
import pytest

from game.app.background_fit import BackgroundFits
from game.app.stroke import StrokeDraft
from game.sim import fit_memory
from game.sim.replay import solution_replays
from game.sim.rope_maker import rope_points
from game.solver import fit_arcs
from game.app.application import load_entries
from game.sim.world import World


def _wait(fits, points, n_arcs, seconds=60.0):
    deadline = time.monotonic() + seconds
    while not fits.ready(points, n_arcs):
        assert time.monotonic() < deadline, "the worker never answered"
        time.sleep(0.01)


def _replay_fits():
    """The points and N of the first stroke of every solution replay, as the rope maker fits them."""
    cases = []
    for entry in load_entries():
        replays, _ = solution_replays(entry.path.name)
        if entry.level is None or not replays:
            continue
        replay = replays[0]
        at = replay.tick_inputs()
        stroke = next(s for t in range(replay.ticks) for s in at(t).strokes)
        # where the anchors are when the replay draws (a moving anchor starts on its motion law)
        world = World(entry.level)
        anchors = [(world.anchor_point(i), a.angle) for i, a in enumerate(entry.level.anchors)]
        wanted = rope_points(stroke, entry.level, anchors)
        cases.append((wanted.points, wanted.n_arcs))
    return cases


@pytest.fixture
def worker():
    fit_memory.forget()
    fits = BackgroundFits()
    assert fits.working
    yield fits
    fits.close()
    fit_memory.forget()


def test_the_workers_fits_are_this_process_fits_bit_for_bit(worker):
    cases = _replay_fits()
    assert len(cases) >= 8
    for points, n_arcs in cases:
        assert not worker.ready(points, n_arcs)
    for points, n_arcs in cases:
        _wait(worker, points, n_arcs)
        remembered = fit_memory.fit(points, n_arcs)
        here = fit_arcs(points, n_arcs)
        for name in ("origin", "curvatures", "lengths"):
            assert np.array_equal(getattr(remembered, name), getattr(here, name)), name
        assert remembered.theta0 == here.theta0


def test_a_fit_the_worker_refuses_is_left_to_this_process(worker):
    points = np.array([[0.0, 0.0], [1.0, 0.0]])
    _wait(worker, points, 50)
    assert not fit_memory.known(points, 50)


def test_a_fit_that_keeps_the_preview_waiting_too_long_is_left_to_this_process(worker, monkeypatch):
    import concurrent.futures

    import game.app.background_fit as background_fit

    # a worker that never answers
    monkeypatch.setattr(worker._pool, "submit", lambda *args, **kwargs: concurrent.futures.Future())
    points = np.array([[0.0, 0.0], [30.0, 5.0], [60.0, 0.0], [90.0, -8.0]])
    assert not worker.ready(points, 2)
    assert not worker.ready(points, 2)
    monkeypatch.setattr(background_fit, "PATIENCE", -1.0)
    assert worker.ready(points, 2)
    assert not fit_memory.known(points, 2)


def test_without_a_worker_every_fit_is_ready_at_once():
    fits = BackgroundFits(enabled=False)
    assert not fits.working
    assert fits.ready(np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 5.0]]), 2)
    stopped = BackgroundFits()
    stopped.close()
    assert not stopped.working and stopped.ready(np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 5.0]]), 2)


def test_a_pending_preview_shows_no_curve_and_confirming_it_fits_at_once():
    answers = {"ready": False}
    draft = StrokeDraft(2, 8, 4, ready=lambda points, n: answers["ready"])
    draft.begin((0.0, 0.0))
    for x in range(1, 40):
        draft.extend((5.0 * x, 20.0 * np.sin(x / 6.0)))
    preview = draft.finish()
    assert preview.pending and preview.curve is None
    assert draft.preview.pending
    stroke = draft.confirm()
    assert stroke is not None and stroke.n_arcs == 4 and draft.state == "empty"
    draft.begin((0.0, 0.0))
    for x in range(1, 40):
        draft.extend((5.0 * x, 20.0 * np.cos(x / 6.0)))
    draft.finish()
    answers["ready"] = True
    assert not draft.preview.pending and draft.preview.curve is not None


def test_the_neighbours_of_an_asked_fit_are_fitted_unasked_with_the_same_bits(worker):
    points, n_arcs = _replay_fits()[0]
    _wait(worker, points, n_arcs)
    deadline = time.monotonic() + 60.0
    while not all(fit_memory.known(points, n_arcs + step) for step in (-1, 1)):
        assert time.monotonic() < deadline, "the neighbours were never fitted"
        worker.poll()
        time.sleep(0.01)
    for n in (n_arcs - 1, n_arcs + 1):
        assert worker.ready(points, n), "a scrolled N is ready at once"
        remembered, here = fit_memory.fit(points, n), fit_arcs(points, n)
        assert np.array_equal(remembered.curvatures, here.curvatures) and np.array_equal(remembered.lengths, here.lengths)


def test_a_new_stroke_does_not_wait_behind_the_last_strokes_neighbours(worker, monkeypatch):
    import concurrent.futures

    sent = []

    def submit(function, points, n_arcs):
        sent.append((points[-1].tolist(), n_arcs, concurrent.futures.Future()))  # never started
        return sent[-1][2]

    monkeypatch.setattr(worker._pool, "submit", submit)
    first = np.array([[0.0, 0.0], [30.0, 5.0], [60.0, 0.0], [90.0, -8.0]])
    second = first + np.array([0.0, 40.0])
    assert not worker.ready(first, 3)
    assert [(n, future.cancelled()) for _, n, future in sent] == [(3, False), (2, False), (4, False)]
    assert not worker.ready(second, 3)
    assert [(n, future.cancelled()) for _, n, future in sent[:3]] == [(3, False), (2, True), (4, True)], (
        "the first stroke's unasked neighbours are dropped; its asked fit is kept")
    assert [n for _, n, _ in sent[3:]] == [3, 2, 4]
    # a neighbour the preview asks for keeps its place and waits with the usual patience
    assert not worker.ready(second, 4) and not worker.ready(second, 4)
