"""A run that is no longer wanted gives up at its next part (its `worker_process.Stop`, set by
`jobs.Slot`): in the fits and the analysis, and in the window when a newer design's studies are
wanted while a held slider's are still computing, or the slider moves on while the Cutting dock
analyses its rest."""

import time

import pytest

from endmill_gui.gui import jobs
from endmill_gui.gui.window.dock_layout import on_screen
from endmill_gui.mechanics import analyse
from endmill_gui.model import ToolDesign
from endmill_gui.work import process as worker_process
from endmill_gui.work import studies

pytestmark = pytest.mark.gui


def _until_stopped(stop, seconds: float) -> tuple:
    """(whether ``stop()`` turned true, after how many seconds), waiting at most ``seconds``."""
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        if stop():
            return True, time.perf_counter() - start
        time.sleep(0.001)
    return False, seconds


def _slow_splines(d, stop):
    """`studies.splines` after a pause of up to 10 s that ends early if ``stop()`` turns true."""
    _until_stopped(stop, 10.0)
    return studies.splines(d, stop)


def _recorded(monkeypatch, fn, first, events=None) -> tuple:
    """Record the jobs of ``fn`` the window submits; the first one runs ``first`` instead.

    Returns the helix angle of each job's design, their futures and their outcomes by job
    number (0, 1, ...) as they arrive, each arrival also noted in ``events`` as
    ``"<fn> <k> in"`` if given.
    """
    submitted, futures, outcomes, submit = [], [], {}, jobs.submit

    def recorded(lane, callback, f, *args, **kwargs):
        if f is not fn:
            return submit(lane, callback, f, *args, **kwargs)
        k = len(submitted)
        submitted.append(args[0].helix_angle)

        def arrived(outcome):
            outcomes[k] = outcome
            if events is not None:
                events.append(f"{fn.__name__} {k} in")
            callback(outcome)

        future = submit(lane, arrived, first if k == 0 else f, *args, **kwargs)
        futures.append(future)
        return future

    monkeypatch.setattr(jobs, "submit", recorded)
    return submitted, futures, outcomes


def _stops(monkeypatch, w) -> list:
    """The helix angle of the design the viewport shows at each stop token's first `set`."""
    stops, tokens, set_ = [], set(), worker_process.Stop.set

    def recorded(token):
        if token not in tokens:
            tokens.add(token)
            stops.append(w.rebuilder.last.design.helix_angle)
        set_(token)

    monkeypatch.setattr(worker_process.Stop, "set", recorded)
    return stops


def _fits_raised(qtbot, w, settle) -> None:
    """Raise the spline table's tab (its fits, the study that stops, are computed) and settle."""
    w.docks["spline"].raise_()
    qtbot.waitUntil(lambda: on_screen(w.spline), timeout=5000)
    qtbot.waitUntil(lambda: not w.rebuilder.busy and w.frame.splines is not None, timeout=60000)
    settle(w)


def _cutting_raised(qtbot, w) -> None:
    """Raise the Cutting dock's tab and wait until it shows an analysis and computes nothing."""
    w.docks["cutting"].raise_()
    qtbot.waitUntil(lambda: on_screen(w.cutting) and w.cutting.shown is not None, timeout=30000)
    qtbot.waitUntil(lambda: not w.cutting.busy, timeout=120000)


def test_stopped_fits_give_up_before_their_next_method():
    d = ToolDesign()
    assert studies.splines(d, stop=lambda: True) is None
    asked = []

    def after_the_first():  # false for the first method, true at the second
        asked.append(True)
        return len(asked) > 1

    assert studies.splines(d, stop=after_the_first) is None
    assert len(asked) == 2
    assert set(studies.splines(d)) == set(studies.SPLINE_METHODS)  # never stopped: whole


def test_a_held_designs_studies_give_up_when_another_designs_are_wanted(
    window, qtbot, settle, monkeypatch
):
    w = window
    _fits_raised(qtbot, w, settle)
    # the held design's studies slowed: still running when 39's are wanted
    submitted, futures, outcomes = _recorded(monkeypatch, studies.splines, _slow_splines)
    stops = _stops(monkeypatch, w)
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(37.0)
    qtbot.waitUntil(lambda: submitted == [37.0], timeout=20000)  # held still: its studies
    # handed to the studies process (a job still waiting in the pool would be cancelled)
    qtbot.waitUntil(lambda: futures[0].running(), timeout=20000)
    slider.setValue(39.0)  # moved on and released at once: the frame first, then its studies
    slider.setSliderDown(False)
    frame = settle(w)
    assert frame.design.helix_angle == 39.0
    assert submitted == [37.0, 39.0]
    assert stops == [37.0]  # at 39's request, before its frame came
    qtbot.waitUntil(lambda: 0 in outcomes, timeout=20000)  # 37's
    assert outcomes[0].value is None  # given up before its parts
    assert outcomes[0].seconds < 5.0  # not after its pause of 10 s
    assert frame.splines == studies.splines(frame.design)  # the released design's


def _slow_analyse(d, op, torsion, stop):
    """`mechanics.analyse` after a pause of up to 10 s that ends early if ``stop()`` turns true."""
    _until_stopped(stop, 10.0)
    return analyse(d, op, torsion=torsion, stop=stop)


def test_an_analysis_started_at_a_rest_gives_up_when_the_slider_moves_on(
    window, qtbot, settle, monkeypatch
):
    w = window
    _cutting_raised(qtbot, w)
    # the held design's analysis slowed: still running when the slider moves
    submitted, futures, outcomes = _recorded(monkeypatch, analyse, _slow_analyse)
    stops = _stops(monkeypatch, w)
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(37.0)
    qtbot.waitUntil(lambda: submitted == [37.0], timeout=20000)  # held still: analysed
    qtbot.waitUntil(lambda: futures[0].running(), timeout=20000)  # in the cutting process
    slider.setValue(39.0)  # moved on: the held design's analysis is stale
    qtbot.waitUntil(lambda: 0 in outcomes, timeout=20000)  # 37's
    assert outcomes[0].error is None
    assert outcomes[0].value is None  # given up before its parts
    assert outcomes[0].seconds < 5.0  # not after its pause of 10 s
    assert stops[0] == 37.0  # at the step, before 39's frame (or rest) came
    slider.setSliderDown(False)
    d = settle(w).design
    assert d.helix_angle == 39.0
    qtbot.waitUntil(lambda: w.cutting.shown == (d, w.cutting.controller.operation), timeout=30000)
    assert submitted == [37.0, 39.0]  # 39's once: at its rest or at the release
    assert w.cutting.plot.analysis.peak_force == pytest.approx(
        analyse(d, w.cutting.controller.operation, torsion=False).peak_force, rel=1e-12
    )


def _stubborn_splines(d, stop):
    """`studies.splines` after a pause of 1 s that does not end early (a part that runs on)."""
    time.sleep(1.0)
    return studies.splines(d, stop)


def test_a_rest_on_a_design_whose_given_up_studies_still_run_waits_for_its_own(
    window, qtbot, settle, monkeypatch
):
    w = window
    _fits_raised(qtbot, w, settle)
    events = []
    submitted, futures, _ = _recorded(monkeypatch, studies.splines, _stubborn_splines, events)
    w.rebuilder.resting.connect(lambda d: events.append(f"resting {d.helix_angle}"))
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(37.0)
    qtbot.waitUntil(lambda: len(futures) == 1 and futures[0].running(), timeout=20000)
    slider.setValue(39.0)  # gives up the rest's studies, still in their pause
    slider.setValue(37.0)  # and back: at its next rest 37's studies again, behind the first
    qtbot.waitUntil(lambda: "resting 37.0" in events, timeout=20000)
    assert submitted == [37.0, 37.0]
    # the first job's outcome is not the second's: the rest is over once its own are in
    assert events == ["splines 0 in", "splines 1 in", "resting 37.0"]
    slider.setSliderDown(False)
    assert settle(w).design.helix_angle == 37.0
    assert submitted == [37.0, 37.0]  # the release found them kept
