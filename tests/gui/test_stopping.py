"""A job that is no longer wanted gives up at its next part (`jobs.stop`, `worker_process.Stop`):
across the process boundary, in the studies and the analysis, and in the window when a newer
design's studies are wanted while a held slider's are still computing, or the slider moves on
while the Cutting dock analyses its rest."""

import time

import numpy as np
import pytest

from endmill_gui.gui import jobs, studies
from endmill_gui.gui.docks import on_screen
from endmill_gui.mechanics import analyse
from endmill_gui.model import ToolDesign

pytestmark = pytest.mark.gui


def _until_stopped(stop, seconds: float) -> tuple:
    """(whether ``stop()`` turned true, after how many seconds), waiting at most ``seconds``."""
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        if stop():
            return True, time.perf_counter() - start
        time.sleep(0.001)
    return False, seconds


def _slow_studies(d, sweep, fits, stop):
    """`studies.studies` after a pause of up to 10 s that ends early if ``stop()`` turns true."""
    _until_stopped(stop, 10.0)
    return studies.studies(d, sweep, fits, stop)


def _outcome(qtbot, outcomes):
    qtbot.waitUntil(lambda: bool(outcomes), timeout=60000)
    assert outcomes[0].error is None
    return outcomes[0].value


def test_a_job_stops_when_its_lane_is_stopped_and_a_later_job_does_not(qtbot):
    first, second = [], []
    jobs.submit("studies", first.append, _until_stopped, jobs.stop_token("studies"), 30.0)
    qtbot.wait(300)  # it is running in the studies process
    jobs.stop("studies")
    jobs.submit("studies", second.append, _until_stopped, jobs.stop_token("studies"), 0.5)
    stopped, seconds = _outcome(qtbot, first)
    assert stopped
    assert seconds < 20.0
    assert _outcome(qtbot, second) == (False, 0.5)  # its token was made after the stop


def test_stopped_studies_give_up_before_their_next_part():
    d = ToolDesign()
    sweep = ("flutes", (3.0, 4.0))
    assert studies.studies(d, sweep, True, stop=lambda: True) == (None, None)
    asked = []

    def after_the_sweep():  # false for the sweep, true at the first fit method
        asked.append(True)
        return len(asked) > 1

    versus, fits = studies.studies(d, sweep, True, stop=after_the_sweep)
    assert fits is None
    assert list(versus["i1"]) == list(studies.versus(d, *sweep)["i1"])
    assert studies.studies(d, None, True)[1] == studies.splines(d)  # never stopped: whole


def test_a_held_designs_studies_give_up_when_another_designs_are_wanted(
    window, qtbot, settle, monkeypatch
):
    w = window
    settle(w)
    submitted, stops = [], []
    submit, stop = jobs.submit, jobs.stop

    def recorded(lane, callback, fn, *args, **kwargs):
        if fn is studies.studies:

            def arrived(outcome):
                outcomes[args[0].helix_angle] = outcome
                callback(outcome)

            submitted.append(args[0].helix_angle)
            slow = len(submitted) == 1  # the held design's, still running when 39's are wanted
            future = submit(lane, arrived, _slow_studies if slow else fn, *args, **kwargs)
            futures.append(future)
            return future
        return submit(lane, callback, fn, *args, **kwargs)

    outcomes, futures = {}, []
    monkeypatch.setattr(jobs, "submit", recorded)
    monkeypatch.setattr(jobs, "stop", lambda lane: (stops.append(lane), stop(lane)))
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
    assert stops == ["studies"]
    qtbot.waitUntil(lambda: 37.0 in outcomes, timeout=20000)
    assert outcomes[37.0].value == (None, None)  # given up before its parts
    assert outcomes[37.0].seconds < 5.0  # not after its pause of 10 s
    spec = w.versus.sweep(frame.design)  # the study on screen, the released design's
    np.testing.assert_allclose(
        frame.sweep["i1"], studies.versus(frame.design, spec.field, spec.values)["i1"], rtol=1e-12
    )


def _slow_analyse(d, op, torsion, stop):
    """`mechanics.analyse` after a pause of up to 10 s that ends early if ``stop()`` turns true."""
    _until_stopped(stop, 10.0)
    return analyse(d, op, torsion=torsion, stop=stop)


def test_an_analysis_started_at_a_rest_gives_up_when_the_slider_moves_on(
    window, qtbot, settle, monkeypatch
):
    w = window
    w.docks["cutting"].raise_()
    qtbot.waitUntil(lambda: on_screen(w.cutting) and w.cutting.shown is not None, timeout=30000)
    qtbot.waitUntil(lambda: not w.cutting.busy, timeout=30000)
    submitted, outcomes, futures, submit = [], {}, [], jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        if fn is analyse:
            angle = args[0].helix_angle

            def arrived(outcome):
                outcomes[angle] = outcome
                callback(outcome)

            submitted.append(angle)
            slow = len(submitted) == 1  # the held design's, still running when the slider moves
            future = submit(lane, arrived, _slow_analyse if slow else fn, *args, **kwargs)
            futures.append(future)
            return future
        return submit(lane, callback, fn, *args, **kwargs)

    def stopped(lane):  # with the design the viewport shows at the time
        stops.append((lane, w.rebuilder.last.design.helix_angle))
        stop(lane)

    stops, stop = [], jobs.stop
    monkeypatch.setattr(jobs, "submit", recorded)
    monkeypatch.setattr(jobs, "stop", stopped)
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(37.0)
    qtbot.waitUntil(lambda: submitted == [37.0], timeout=20000)  # held still: analysed
    qtbot.waitUntil(lambda: futures[0].running(), timeout=20000)  # in the cutting process
    slider.setValue(39.0)  # moved on: the held design's analysis is stale
    qtbot.waitUntil(lambda: 37.0 in outcomes, timeout=20000)
    assert outcomes[37.0].error is None
    assert outcomes[37.0].value is None  # given up before its parts
    assert outcomes[37.0].seconds < 5.0  # not after its pause of 10 s
    assert stops[0] == ("cutting", 37.0)  # at the step, before 39's frame (or rest) came
    slider.setSliderDown(False)
    d = settle(w).design
    assert d.helix_angle == 39.0
    qtbot.waitUntil(lambda: w.cutting.shown == (d, w.cutting.controller.operation), timeout=30000)
    assert submitted == [37.0, 39.0]  # 39's once: at its rest or at the release
    assert w.cutting.plot.analysis.peak_force == pytest.approx(
        analyse(d, w.cutting.controller.operation, torsion=False).peak_force, rel=1e-12
    )


def _stubborn_studies(d, sweep, fits, stop):
    """`studies.studies` after a pause of 1 s that does not end early (a part that runs on)."""
    time.sleep(1.0)
    return studies.studies(d, sweep, fits, stop)


def test_a_rest_on_a_design_whose_given_up_studies_still_run_waits_for_its_own(
    window, qtbot, settle, monkeypatch
):
    w = window
    settle(w)
    events, submitted, futures, submit = [], [], [], jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        if fn is studies.studies:
            k = len(submitted)
            submitted.append(args[0].helix_angle)

            def arrived(outcome):
                events.append(f"studies {k} in")
                callback(outcome)

            future = submit(lane, arrived, _stubborn_studies if k == 0 else fn, *args, **kwargs)
            futures.append(future)
            return future
        return submit(lane, callback, fn, *args, **kwargs)

    monkeypatch.setattr(jobs, "submit", recorded)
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
    assert events == ["studies 0 in", "studies 1 in", "resting 37.0"]
    slider.setSliderDown(False)
    assert settle(w).design.helix_angle == 37.0
    assert submitted == [37.0, 37.0]  # the release found them kept


def test_an_analysis_stopped_by_other_work_in_its_lane_starts_again(
    window, qtbot, settle, monkeypatch
):
    w = window
    w.docks["cutting"].raise_()
    qtbot.waitUntil(lambda: on_screen(w.cutting) and w.cutting.shown is not None, timeout=30000)
    qtbot.waitUntil(lambda: not w.cutting.busy, timeout=30000)
    submitted, futures, submit = [], [], jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        if fn is analyse:
            submitted.append(args[0].helix_angle)
            slow = len(submitted) == 1
            future = submit(lane, callback, _slow_analyse if slow else fn, *args, **kwargs)
            futures.append(future)
            return future
        return submit(lane, callback, fn, *args, **kwargs)

    monkeypatch.setattr(jobs, "submit", recorded)
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(39.0)
    slider.setSliderDown(False)  # released at once: the analysis the window shows next
    qtbot.waitUntil(lambda: len(futures) == 1 and futures[0].running(), timeout=20000)
    jobs.stop("cutting")  # as another window's dock would, giving up its own (the lane is shared)
    d, op = settle(w).design, w.cutting.controller.operation
    qtbot.waitUntil(lambda: w.cutting.shown == (d, op) and not w.cutting.busy, timeout=30000)
    assert submitted == [39.0, 39.0]  # started again
    assert w.cutting.plot.analysis.peak_force == pytest.approx(
        analyse(d, op, torsion=False).peak_force, rel=1e-12
    )
