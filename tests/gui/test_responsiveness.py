"""What keeps a drag responsive, driven through the window: the viewport's own native window,
preview frames at reduced resolution, the panel following a drag at most every
`DRAG_REFRESH_MS`, the section view updating only what changed, and all of it showing the
current design once the drag ends."""

import os
import pickle
import time

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QImage, QSurface
from PySide6.QtWidgets import QApplication

pytestmark = pytest.mark.gui


def _screen_pixels(widget) -> np.ndarray:
    """What the X server shows of ``widget``: (H, W, 3) uint8, grabbed from the screen."""
    QApplication.processEvents()
    image = QApplication.primaryScreen().grabWindow(0).toImage()
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    rows = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), -1)
    screen = rows[:, : 3 * image.width()].reshape(image.height(), image.width(), 3)
    corner = widget.mapToGlobal(QPoint(0, 0))
    return screen[
        corner.y() : corner.y() + widget.height(), corner.x() : corner.x() + widget.width()
    ]


def _body_fraction(pixels: np.ndarray) -> float:
    """Fraction of the pixels that are the tool's grey body (the background is near white)."""
    grey = pixels.astype(int)
    level = grey.mean(axis=2)
    spread = grey.max(axis=2) - grey.min(axis=2)
    return float(np.mean((level > 40) & (level < 170) & (spread < 40)))


def _preview(w, qtbot, value):
    """Hold the helix slider and move it to ``value``; wait for that preview frame."""
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(value)
    qtbot.waitUntil(
        lambda: (
            w.viewport.frame.quality == "preview" and w.viewport.frame.design == w.controller.design
        ),
        timeout=20000,
    )
    qtbot.wait(50)  # the blit and the flush of the frame just rendered
    return slider


def _render_size(w):
    return tuple(w.viewport.plotter.render_window.GetSize())


def _widget_size(w):
    widget = w.viewport.plotter.interactor
    dpr = widget.devicePixelRatioF()
    return round(widget.width() * dpr), round(widget.height() * dpr)


def test_the_viewport_has_its_own_window_and_the_screen_shows_the_tool(window, qtbot):
    w = window
    # the main window stays a raster window: its repaints are not composited through OpenGL
    assert w.windowHandle().surfaceType() == QSurface.SurfaceType.RasterSurface
    assert w.viewport.windowHandle() is not None

    def shows_the_tool():  # on the X server: not an unpainted (black) window, the body in it
        # a render swapped before the X server mapped the viewport's own window is lost (no
        # backing store): each look follows a render of its own
        w.viewport.plotter.render()
        pixels = _screen_pixels(w.viewport)
        return np.mean(pixels.sum(axis=2) == 0) < 0.01 and _body_fraction(pixels) > 0.02

    qtbot.waitUntil(shows_the_tool, timeout=60000)


def test_a_drag_renders_at_half_resolution_and_release_restores_it(window, qtbot, settle):
    from endmill_gui.gui.viewport import PREVIEW_SCALE
    from endmill_gui.render.scene import EDGE_WIDTH

    w = window
    full = _widget_size(w)
    assert _render_size(w) == full
    edges = w.viewport.scene._actors["edges"].GetProperty()
    # the first frame on the X server (its composition may follow the frame's arrival)
    qtbot.waitUntil(lambda: _body_fraction(_screen_pixels(w.viewport)) > 0.02, timeout=20000)
    body_full = _body_fraction(_screen_pixels(w.viewport))

    slider = _preview(w, qtbot, 38.0)
    assert _render_size(w) == tuple(round(n * PREVIEW_SCALE) for n in full)
    assert edges.GetLineWidth() == pytest.approx(EDGE_WIDTH * PREVIEW_SCALE)
    # stretched to the whole viewport: the tool covers as much of the screen as before (once on
    # the X server: its composition may take longer than `_preview`'s pause on a busy machine)
    qtbot.waitUntil(
        lambda: _body_fraction(_screen_pixels(w.viewport)) == pytest.approx(body_full, rel=0.25),
        timeout=5000,
    )
    assert _render_size(w) == tuple(round(n * PREVIEW_SCALE) for n in full)  # still the preview

    slider.setSliderDown(False)
    settle(w)
    assert _render_size(w) == full
    assert edges.GetLineWidth() == pytest.approx(EDGE_WIDTH)

    # a click in the viewport (the camera is about to move) goes back to full resolution
    slider = _preview(w, qtbot, 39.0)
    assert _render_size(w) != full
    qtbot.mousePress(w.viewport.plotter.interactor, Qt.MouseButton.LeftButton)
    assert _render_size(w) == full
    qtbot.mouseRelease(w.viewport.plotter.interactor, Qt.MouseButton.LeftButton)
    slider.setSliderDown(False)
    settle(w)

    # a resize during a drag renders at the new full size; the release gives full-width lines
    slider = _preview(w, qtbot, 40.0)
    w.resize(w.width() - 120, w.height() - 60)
    qtbot.waitUntil(lambda: _render_size(w) == _widget_size(w) != full)
    slider.setSliderDown(False)
    settle(w)
    assert _render_size(w) == _widget_size(w)
    assert edges.GetLineWidth() == pytest.approx(EDGE_WIDTH)


def test_the_panel_follows_a_drag_in_few_refreshes_and_catches_up(window, qtbot, settle):
    from endmill_gui.gui.panels.parameter_panel import DRAG_REFRESH_MS, field_tooltip
    from endmill_gui.model.ranges import field_range

    w = window
    refreshes = []  # the drag's refreshes of the panel
    w.panel._drag_refresh.triggered.connect(lambda *_a: refreshes.append(1))
    slider = w.panel.editors["diameter"].slider
    slider.setSliderDown(True)
    start = time.perf_counter()
    for k in range(20):  # a step every 10 ms or more, like the mouse
        slider.setValue(12.0 + 0.2 * (k + 1))
        qtbot.wait(10)
    elapsed_ms = 1000 * (time.perf_counter() - start)
    slider.setSliderDown(False)
    d = settle(w).design
    qtbot.wait(3 * DRAG_REFRESH_MS)
    assert d.diameter == pytest.approx(16.0)
    # at most one refresh per interval of the drag, and one after it
    assert 1 <= len(refreshes) <= elapsed_ms / DRAG_REFRESH_MS + 1
    core = w.panel.editors["core_ratio"]
    assert core.label.text().endswith(f"= {d.core_ratio * d.diameter:.3f} mm")
    # the tooltip's range is the final design's (refined a moment after the drag)
    qtbot.waitUntil(lambda: not w.panel.refining, timeout=20000)
    valid = field_range(d, "core_ratio", refine=True)
    assert core.toolTip() == field_tooltip("core_ratio", core.info, d, valid)
    assert f"({valid[0] * 16:.3f} .. {valid[1] * 16:.3f} mm)" in core.toolTip()


def test_an_error_message_comes_and_goes_in_the_tooltip(window):
    editor = window.panel.editors["core_ratio"]
    plain = editor.toolTip()
    editor.set_error("the core runs into the flute")
    assert editor.toolTip().startswith(plain)
    assert "the core runs into the flute" in editor.toolTip()
    editor.set_error(None)
    assert editor.toolTip() == plain


def test_the_section_view_shows_each_preview_frames_numbers_and_fill(window, qtbot, settle):
    w = window
    view = w.section_view
    for value in (36.0, 44.0):
        slider = _preview(w, qtbot, value)
        qtbot.waitUntil(lambda: w.frame is w.viewport.frame, timeout=20000)
        frame, legend = w.frame, view.plot.legend
        props = frame.properties
        assert legend.getLabel(view.outline).text == f"A = {props.area:.2f} mm²"
        assert legend.getLabel(view.major).text == f"i1 = {props.i1:.1f} mm⁴"
        assert legend.getLabel(view.minor).text == f"i2 = {props.i2:.1f} mm⁴"
        (polygon,) = view.fill.path().toSubpathPolygons()  # above the gash: one ring, closed
        fill = np.array([(polygon[k].x(), polygon[k].y()) for k in range(polygon.size())])
        assert len(fill) == len(frame.section) + 1
        np.testing.assert_allclose(fill[:-1], frame.section)
        np.testing.assert_allclose(fill[-1], frame.section[0])
        slider.setSliderDown(False)
        settle(w)


# --- where the slow work runs: worker processes (`gui.jobs`) -------------------------------


def _parent_pid(pid: int) -> int:
    with open(f"/proc/{pid}/stat") as stat:
        return int(stat.read().rsplit(")", 1)[1].split()[1])


def _everything_on_screen(qtbot, w):
    """The window at 1920 x 1080 in its default layout, the Cutting dock floated beside it and
    its versus study's tab in front: every plot and study on screen, so all of it is computed."""
    from endmill_gui.gui.window import dock_layout as docks
    from endmill_gui.gui.window import menus

    w.resize(1920, 1080)
    menus.default_layout(w)  # the versus plot and the spline table side by side
    w.docks["cutting"].setFloating(True)
    w.cutting.plot.tabs.setCurrentWidget(w.cutting.plot.versus)
    views = (w.versus, w.spline, w.cutting, w.cutting.plot.versus)
    qtbot.waitUntil(lambda: all(docks.on_screen(v) for v in views), timeout=5000)


def _outcome(qtbot, lane, fn, *args, **kwargs):
    from endmill_gui.gui import jobs

    outcomes = []
    jobs.submit(lane, outcomes.append, fn, *args, **kwargs)
    qtbot.waitUntil(lambda: bool(outcomes), timeout=60000)
    return outcomes[0]


def test_frames_studies_and_the_cutting_analysis_run_in_three_child_processes(
    window, qtbot, settle
):
    from endmill_gui.work import frame_parts, studies

    w = window
    _everything_on_screen(qtbot, w)
    d = settle(w).design
    qtbot.waitUntil(lambda: w.frame.splines is not None and not w.rebuilder.busy, timeout=60000)
    qtbot.waitUntil(lambda: "study" in w.cutting.pids and not w.cutting.study_busy, timeout=90000)
    me = os.getpid()
    pids = {w.frame.pid, w.frame.studies_pid, *w.cutting.pids.values()}
    assert me not in pids
    assert None not in pids
    assert {_parent_pid(pid) for pid in pids} == {me}  # our own children
    # one process for the frames, one for the studies, one for the cutting steps (their caches)
    assert len(pids) == 3
    assert w.cutting.pids["analysis"] == w.cutting.pids["torsion"] == w.cutting.pids["study"]
    spec = w.versus.sweep(d)
    expected = studies.versus(d, spec.field, spec.values)
    np.testing.assert_allclose(w.frame.sweep["i1"], expected["i1"], rtol=1e-12)
    assert w.frame.splines == studies.splines(d)
    # what the process sent is what the model gives here; the drawn arrays as float32
    parts = frame_parts.frame_parts(d, "full", w.frame.z)
    np.testing.assert_array_equal(w.frame.body.points, parts.scene.mesh.points)
    np.testing.assert_array_equal(w.frame.body.triangles, parts.scene.mesh.triangles)
    np.testing.assert_array_equal(w.frame.along_z["i1"], parts.along_z["i1"])
    assert w.frame.properties == parts.properties
    body = w.frame.scene.body
    np.testing.assert_array_equal(body.points, parts.scene.mesh.points[parts.scene.body_vertices])
    assert body.point_data["Normals"].dtype == np.float32


def test_a_large_result_comes_through_shared_memory_which_is_then_freed():
    from endmill_gui.work import process as worker_process

    value = {"points": np.random.default_rng(1).random((100_000, 3)), "n": 3, "small": np.ones(4)}
    pid, _, _, parcel = worker_process.call(dict, (value,), {})
    assert pid == os.getpid()
    assert parcel.name is not None
    assert os.path.exists(f"/dev/shm/{parcel.name}")
    assert len(pickle.dumps(parcel)) < 1000  # what goes through the pipe
    opened = parcel.open()
    assert not os.path.exists(f"/dev/shm/{parcel.name}")
    np.testing.assert_array_equal(opened["points"], value["points"])
    np.testing.assert_array_equal(opened["small"], value["small"])
    assert opened["n"] == 3
    small = worker_process.call(dict, ({"a": np.arange(5)},), {})[3]
    assert small.name is None
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(small)).open()["a"], np.arange(5))


def _slept(seconds: float, fail: bool = False) -> tuple:
    """(pid, start, end) of a pause in a worker process (module level: it pickles)."""
    start = time.perf_counter()  # CLOCK_MONOTONIC: comparable across the processes
    time.sleep(seconds)
    if fail:
        raise ValueError("this half failed")
    return os.getpid(), start, time.perf_counter()


def test_the_halves_of_a_frame_run_beside_each_other_and_arrive_as_one(qtbot):
    from endmill_gui.gui import jobs

    for lane in ("frames", "outlines"):
        _outcome(qtbot, lane, int)  # both processes up
    outcomes = []
    jobs.submit_all(outcomes.append, ("frames", _slept, (0.4,)), ("outlines", _slept, (0.2,)))
    qtbot.waitUntil(lambda: bool(outcomes), timeout=20000)
    qtbot.wait(100)
    (outcome,) = outcomes  # one outcome, once both are in
    (pid_a, start_a, end_a), (pid_b, start_b, end_b) = outcome.value
    assert len({pid_a, pid_b, os.getpid()}) == 3  # two processes of their own
    assert start_b < end_a
    assert start_a < end_b
    assert outcome.pid == pid_a
    assert outcome.seconds == pytest.approx(max(end_a - start_a, end_b - start_b), abs=0.05)
    failed = []
    jobs.submit_all(failed.append, ("frames", _slept, (0.1,)), ("outlines", _slept, (0.0, True)))
    qtbot.waitUntil(lambda: bool(failed), timeout=20000)
    qtbot.wait(300)
    (outcome,) = failed
    assert outcome.value is None
    assert isinstance(outcome.error, ValueError)
    assert "this half failed" in str(outcome.error)


def test_a_refused_design_keeps_its_fields_across_the_process(qtbot):
    from endmill_gui.mechanics import Operation
    from endmill_gui.mechanics.errors import OperationError
    from endmill_gui.mechanics.operation import check_fits
    from endmill_gui.model import ToolDesign

    outcome = _outcome(qtbot, "cutting", check_fits, ToolDesign(), Operation(radial_depth=40.0))
    assert isinstance(outcome.error, OperationError)
    assert outcome.error.fields == ("radial_depth",)
    assert "radial_depth (a_e) = 40 mm" in str(outcome.error)
    assert "check_fits" in str(outcome.error.__cause__)  # the worker's traceback comes along


def test_the_ui_thread_keeps_running_while_the_cutting_analysis_computes(window, qtbot, settle):
    """The analysis of a new cut (tenths of a second of work) costs the window's process little."""
    from PySide6.QtCore import QTimer

    from endmill_gui.gui import jobs

    w = window
    _everything_on_screen(qtbot, w)
    settle(w)
    qtbot.waitUntil(lambda: not w.cutting.busy and not w.cutting.study_busy, timeout=90000)
    seconds = []  # the worker's time of each step
    submit = jobs.submit

    def timed(lane, callback, fn, *args, **kwargs):
        def record(outcome):
            seconds.append(outcome.cpu_seconds)
            callback(outcome)

        return submit(lane, record, fn, *args, **kwargs)

    gaps, last = [], [time.perf_counter()]

    def tick():
        now = time.perf_counter()
        gaps.append(now - last[0])
        last[0] = now

    heartbeat = QTimer()
    heartbeat.timeout.connect(tick)
    jobs.submit = timed
    try:
        op = w.cutting.controller.operation
        cpu = time.process_time()
        heartbeat.start(5)
        w.cutting.controller.set_field("feed_per_tooth", op.feed_per_tooth * 1.5)
        qtbot.waitUntil(lambda: len(seconds) >= 3 and not w.cutting.study_busy, timeout=90000)
        cpu = time.process_time() - cpu
        heartbeat.stop()
    finally:
        jobs.submit = submit
    worker_cpu = sum(seconds)  # analysis, torsion (the section's, cached), study
    assert worker_cpu > 0.1
    # the window's share is drawing the results (each study chunk redraws its plot): 0.2-0.3 of
    # the workers' alone, up to 0.37 beside a parallel test; the work done in this process
    # would make it at least 1
    assert cpu < 0.5 * worker_cpu
    assert max(gaps) < 0.5 * worker_cpu


def test_a_newer_design_replaces_an_older_ones_results(window, qtbot, settle):
    from endmill_gui.model import ToolDesign
    from endmill_gui.work import studies

    w = window
    _everything_on_screen(qtbot, w)
    settle(w)
    old, new = ToolDesign(diameter=10.0), ToolDesign(diameter=11.0)
    w.controller.load(old)
    # old's full frame is shown, its studies (usually) still running when new comes
    qtbot.waitUntil(lambda: w.frame.design == old and w.frame.quality == "full", timeout=60000)
    w.controller.load(new)
    d = settle(w).design
    qtbot.waitUntil(lambda: w.frame.splines is not None and not w.rebuilder.busy, timeout=60000)
    spec = w.versus.sweep(d)
    assert d == new
    expected = studies.versus(d, spec.field, spec.values)
    np.testing.assert_allclose(w.frame.sweep["i2"], expected["i2"], rtol=1e-12)
    assert w.frame.splines == studies.splines(new) != studies.splines(old)
    qtbot.waitUntil(lambda: w.cutting.shown == (new, w.cutting.controller.operation), timeout=90000)
    qtbot.waitUntil(lambda: not w.cutting.busy, timeout=90000)
    shown = []
    w.cutting.analysed.connect(lambda a: shown.append(a.diameter))
    # a design never analysed (the old one's analysis may have been kept: it ran on to its end),
    # then at once the new one again: the other's analysis is dropped
    w.cutting.request(ToolDesign(diameter=10.5))
    w.cutting.request(new)
    qtbot.waitUntil(lambda: not w.cutting.busy, timeout=90000)
    assert shown == [11.0]  # kept from before: shown at once, with its torsion
    assert w.cutting.plot.analysis.twist is not None


def test_closing_the_window_while_jobs_run_returns_at_once(qtbot, monkeypatch):
    from endmill_gui.gui import jobs
    from endmill_gui.gui.window.main_window import MainWindow

    monkeypatch.setattr(MainWindow, "confirm_discard", lambda self: True)
    w = MainWindow()
    qtbot.addWidget(w)
    w.show()
    qtbot.waitUntil(lambda: w.frame is not None and w.frame.quality == "full", timeout=60000)
    outcomes = []
    slow = [jobs.submit(lane, outcomes.append, time.sleep, 3.0) for lane in ("frames", "cutting")]
    w.controller.set_field("helix_angle", 33.0)  # a frame, its studies, an analysis: waiting
    qtbot.waitUntil(lambda: all(f.running() for f in slow), timeout=60000)
    w.close()
    assert all(f.running() for f in slow)  # it did not wait for them, nor for what waits
    qtbot.waitUntil(lambda: len(outcomes) == 2, timeout=90000)
    for lane in ("frames", "studies", "cutting"):  # what waited behind them has run too
        assert _outcome(qtbot, lane, int).value == 0
    qtbot.wait(50)  # their results reached a closed window: dropped without a trace


def test_a_dead_worker_process_is_reported_and_replaced(qtbot):
    from concurrent.futures.process import BrokenProcessPool

    from endmill_gui.gui import jobs

    first = _outcome(qtbot, "studies", os.getpid)
    died = _outcome(qtbot, "studies", os._exit, 3)
    assert isinstance(died.error, BrokenProcessPool)
    second = _outcome(qtbot, "studies", os.getpid)
    assert second.value != first.value
    assert _parent_pid(second.value) == os.getpid()
    jobs.shutdown()  # the application quits: no process is left behind
    assert not os.path.exists(f"/proc/{second.value}")


def _release_events(w, qtbot, settle, monkeypatch, rest: bool):
    """Hold the helix slider at a new value and release it, at once or once its studies are in.

    Returns (the design released, the jobs submitted and frames painted before the release,
    those after it, for each chunk of the Cutting study whether all else was shown by then).
    """
    from endmill_gui.gui import jobs
    from endmill_gui.work import studies

    _everything_on_screen(qtbot, w)
    settle(w)
    qtbot.waitUntil(lambda: not w.cutting.busy and not w.cutting.study_busy, timeout=90000)
    before, after = [], []
    events = before
    submit = jobs.submit

    def all_else_shown():
        frame, dock = w.frame, w.cutting
        studied = frame.quality == "full" and frame.splines is not None
        analysed = not dock.busy and dock.shown == (frame.design, dock.controller.operation)
        return studied and analysed and w.viewport.frame.scene is frame.scene

    def recorded(lane, callback, fn, *args, **kwargs):
        name = "inertia versus" if fn is studies.versus else fn.__name__
        if name != "field_range":  # the panel's range refinements, a moment later
            events.append(name)
        if name == "versus":  # the Cutting study's chunks
            shown_before.append(all_else_shown())
        return submit(lane, callback, fn, *args, **kwargs)

    def painted(frame):
        studied = frame.splines is not None and frame.sweep is not None
        events.append(f"painted {frame.quality}{' studied' if studied else ''}")

    shown_before = []  # at each chunk of the Cutting study: was all else of the design shown?
    monkeypatch.setattr(jobs, "submit", recorded)
    w.viewport.frameShown.connect(painted)
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(37.0)
    d = w.controller.design
    if rest:  # the preview painted, then the studies of the design held computed and kept
        fits = w.rebuilder._studies[1]  # noqa: SLF001 -- what the rest computed, before the release
        qtbot.waitUntil(lambda: fits.result(studies.spline_key(d)) is not None, timeout=20000)
        assert not w.rebuilder.busy  # a rest's studies are not waited for
    events = after
    slider.setSliderDown(False)
    assert settle(w).design == d
    qtbot.waitUntil(lambda: not w.rebuilder.busy, timeout=90000)
    qtbot.waitUntil(lambda: not w.cutting.busy and not w.cutting.study_busy, timeout=90000)
    return d, before, after, shown_before


def _check_everything_shown(w, d, shown_before):
    """What is shown is the released design's, every part of it (the model's numbers)."""
    from endmill_gui.mechanics import analyse
    from endmill_gui.work import studies

    assert shown_before  # the study ran, each chunk after all else was shown
    assert shown_before == [True] * len(shown_before)
    assert len(shown_before) == -(-len(w.cutting.plot.versus.points) // 2)
    assert w.frame.design == d == w.controller.design
    assert w.frame.quality == "full"
    assert w.frame.splines == studies.splines(d)
    spec = w.versus.sweep(d)
    np.testing.assert_allclose(
        w.frame.sweep["i1"], studies.versus(d, spec.field, spec.values)["i1"], rtol=1e-12
    )
    assert w.cutting.shown == (d, w.cutting.controller.operation)
    expected = analyse(d, w.cutting.controller.operation, torsion=False).peak_force
    assert w.cutting.plot.analysis.peak_force == pytest.approx(expected, rel=1e-12)


def test_a_release_at_once_starts_its_frame_and_analysis_the_studies_next_the_study_last(
    window, qtbot, settle, monkeypatch
):
    d, before, after, shown_before = _release_events(window, qtbot, settle, monkeypatch, False)
    # the step's preview was still computing: it is painted (with the last studies) as the
    # release's full frame starts; the analysis starts at the release, the studies once the full
    # frame's compute returned (beside it they took CPU from it); the torsion follows the
    # analysis whenever that returns, before or after the frame's compute
    assert before == ["body_part", "outline_part"]
    assert after.index("with_torsion") > after.index("analyse")
    order = [e for e in after if e != "with_torsion"]
    assert order[:7] == [
        "analyse", "body_part", "outline_part", "painted preview studied",
        "inertia versus", "splines", "painted full"
    ]  # fmt: skip
    assert after.index("versus") > after.index("painted full")
    _check_everything_shown(window, d, shown_before)


def test_a_release_after_a_rest_finds_its_studies_computed_and_shows_them_with_the_frame(
    window, qtbot, settle, monkeypatch
):
    d, before, after, shown_before = _release_events(window, qtbot, settle, monkeypatch, True)
    # held still, the design's studies started once its preview was painted (with the last
    # full frame's studies), its analysis once they were in
    order = [e for e in before if e != "with_torsion"]
    assert order == [
        "body_part", "outline_part", "painted preview studied", "inertia versus", "splines",
        "analyse"
    ]  # fmt: skip
    # the release computes its frame, neither the studies nor the analysis again: the full
    # frame is painted once, with the studies
    assert "inertia versus" not in after
    assert "splines" not in after
    assert "analyse" not in after
    order = [e for e in after if e != "with_torsion"]
    assert order[:3] == ["body_part", "outline_part", "painted full studied"]
    assert after.count("painted full studied") + after.count("painted full") == 1
    assert after.index("versus") > after.index("painted full studied")
    _check_everything_shown(window, d, shown_before)


def test_a_drag_computes_the_latest_step_only_when_the_lane_is_busy(
    window, qtbot, settle, monkeypatch
):
    from endmill_gui.gui import jobs

    w = window
    settle(w)
    qtbot.waitUntil(lambda: not w.cutting.busy and not w.cutting.study_busy, timeout=90000)
    asked = []
    submit = jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        if lane == "frames":
            asked.append(args[0].helix_angle)
        return submit(lane, callback, fn, *args, **kwargs)

    monkeypatch.setattr(jobs, "submit", recorded)
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    for value in range(31, 41):  # ten steps before any frame can come back
        slider.setValue(float(value))
    qtbot.waitUntil(
        lambda: w.viewport.frame.design == w.controller.design and not w.rebuilder.busy,
        timeout=60000,
    )
    assert asked == [31.0, 40.0]  # the first at once, the latest when the lane was free
    assert w.viewport.frame.design.helix_angle == 40.0
    assert w.viewport.frame.quality == "preview"
    slider.setSliderDown(False)
    settle(w)


def test_a_dead_frames_process_is_replaced_for_the_next_frame(window, qtbot, settle):
    import signal

    w = window
    dead = settle(w).pid
    os.kill(dead, signal.SIGKILL)
    qtbot.waitUntil(lambda: not os.path.exists(f"/proc/{dead}"), timeout=20000)  # reaped
    w.controller.set_field("helix_angle", 33.0)
    frame = settle(w)
    assert frame.design.helix_angle == 33.0
    assert frame.pid not in (dead, os.getpid())
    assert _parent_pid(frame.pid) == os.getpid()


def test_the_cutting_study_stops_when_the_design_changes(window, qtbot, settle, monkeypatch):
    from endmill_gui.gui import jobs
    from endmill_gui.gui.docks.cutting_dock import STUDY_CHUNK
    from endmill_gui.mechanics import study

    w = window
    _everything_on_screen(qtbot, w)
    dock = w.cutting
    settle(w)
    qtbot.waitUntil(lambda: not dock.busy and not dock.study_busy, timeout=90000)
    chunks = []  # (helix angle of the design, values) of each chunk run
    submit = jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        if fn is study.versus:
            chunks.append((args[0].helix_angle, args[3]))
        return submit(lane, callback, fn, *args, **kwargs)

    monkeypatch.setattr(jobs, "submit", recorded)
    show_points = dock.plot.versus.show_points
    shown = []  # (helix angle, number of points) of each study drawn
    monkeypatch.setattr(
        dock.plot.versus,
        "show_points",
        lambda d, field, points: (
            shown.append((d.helix_angle, len(points))) or show_points(d, field, points)
        ),
    )
    w.controller.set_field("helix_angle", 33.0)
    qtbot.waitUntil(lambda: bool(chunks), timeout=90000)  # its first chunk is running
    w.controller.set_field("helix_angle", 34.0)
    qtbot.waitUntil(lambda: chunks[-1][0] == 34.0 and not dock.study_busy, timeout=90000)
    old = [values for helix, values in chunks if helix == 33.0]
    new = [values for helix, values in chunks if helix == 34.0]
    values = [v for chunk in new for v in chunk]
    assert len(old) <= 2 < len(new) == -(-len(values) // STUDY_CHUNK)  # the rest dropped
    assert all(len(chunk) <= STUDY_CHUNK for chunk in new)
    assert shown == [(34.0, len(values))]  # nothing of the dropped study was drawn
    d = w.controller.design
    expected = study.versus(d, dock.controller.operation, dock.plot.versus.field, values)
    _, force = dock.plot.versus.curves["force"].getData()
    np.testing.assert_allclose(force, [p.peak_force for p in expected], rtol=1e-12)


def test_the_plots_follow_the_viewport_a_turn_later_and_studies_after_them(window, qtbot, settle):
    import dataclasses

    from endmill_gui.gui.rebuild import Frame
    from endmill_gui.work import frame_parts

    w = window
    _everything_on_screen(qtbot, w)
    w.controller.set_field("helix_angle", 33.0)  # a full frame with its studies on screen
    settle(w)
    qtbot.waitUntil(lambda: w.frame.splines is not None and not w.rebuilder.busy, timeout=60000)
    studied_before = w.frame

    def frame_of(helix):
        d = w.controller.design.with_changes(helix_angle=helix)
        return Frame.from_parts(frame_parts.frame_parts(d, "full", w.frame.z))

    frame = frame_of(34.0)
    w._apply_frame(frame)
    assert w.viewport.frame is frame
    assert w.frame is studied_before  # the plots wait for a later turn of the event loop
    qtbot.waitUntil(lambda: w.frame is frame, timeout=5000)
    # a frame's studies delivered while its plots still wait: drawn after them, not under them
    bare = frame_of(35.0)
    studied = dataclasses.replace(bare, sweep=studied_before.sweep, splines=studied_before.splines)
    w._apply_frame(bare)
    w._apply_frame(studied)
    qtbot.wait(100)
    assert w.frame is studied
    assert w.viewport.frame is bare  # the same scene: drawn once
