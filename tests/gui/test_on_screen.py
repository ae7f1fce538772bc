"""Work for what is on screen: a dock closed or behind a tab computes nothing, and when it comes
on screen it shows the current design's numbers (the model's, computed here as reference)."""

import collections

import numpy as np
import pytest
from PySide6.QtWidgets import QTabBar

from endmill_gui.gui import jobs
from endmill_gui.gui.files import export
from endmill_gui.gui.window import dock_layout as docks
from endmill_gui.mechanics import analyse
from endmill_gui.model import ToolDesign
from endmill_gui.work import studies

pytestmark = pytest.mark.gui


def _raise_tab(qtbot, w, key):
    """Click-free raise of a tabbed dock through its window's `QTabBar` (as a user's click)."""
    title = w.docks[key].windowTitle()
    for bar in w.findChildren(QTabBar):
        titles = [bar.tabText(i) for i in range(bar.count())]
        if bar.parent() is w and title in titles:
            bar.setCurrentIndex(titles.index(title))
            break
    else:
        raise AssertionError(f"{title} is not a tab")
    qtbot.waitUntil(lambda: docks.on_screen(w.docks[key]), timeout=5000)


@pytest.fixture
def lanes(monkeypatch):
    """Every job submitted: lane -> list of (function name, args)."""
    submitted = collections.defaultdict(list)
    submit = jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        submitted[lane].append((fn.__name__, args))
        return submit(lane, callback, fn, *args, **kwargs)

    monkeypatch.setattr(jobs, "submit", recorded)
    return submitted


def _studies(lanes):
    """(function name, args) of each study submitted (not the panel's range refinements, in that
    lane too)."""
    return [(name, args) for name, args in lanes["studies"] if name in ("versus", "splines")]


def _release(w, name, value):
    slider = w.panel.editors[name].slider
    slider.setSliderDown(True)
    slider.setValue(value)
    slider.setSliderDown(False)
    return w.controller.design


def _analysed(qtbot, w, d):
    """Wait for the dock to show ``d``'s analysis, torsion included; check it is the model's."""
    dock, op = w.cutting, w.cutting.controller.operation
    qtbot.waitUntil(lambda: dock.shown == (d, op) and not dock.busy, timeout=120000)
    expected = analyse(d, op)
    a = dock.plot.analysis
    assert a.peak_force == pytest.approx(expected.peak_force, rel=1e-12)
    assert a.twist == pytest.approx(expected.twist, rel=1e-9)
    np.testing.assert_allclose(dock.plot.curves["fy"].getData()[1], expected.forces.fy, rtol=1e-12)
    return a


def test_the_cutting_tab_behind_computes_nothing_and_raising_it_shows_the_design(
    window, qtbot, settle, lanes
):
    w = window
    settle(w)
    assert not docks.on_screen(w.cutting)  # the default layout: a tab behind the versus plot
    d = _release(w, "helix_angle", 33.0)
    settle(w)
    qtbot.wait(300)
    assert {name for name, _ in lanes["frames"]} == {"body_part"}  # a preview and the full
    assert {name for name, _ in lanes["outlines"]} == {"outline_part"}
    assert [args[1] for _, args in lanes["frames"]][-1] == "full"
    assert lanes["cutting"] == []
    assert w.cutting.shown is None  # nothing was ever analysed
    _raise_tab(qtbot, w, "cutting")
    _analysed(qtbot, w, d)
    # the analysis and its torsion; the versus study waits for its own tab
    assert [name for name, _ in lanes["cutting"]] == ["analyse", "with_torsion"]
    assert all(args[0] == d for _, args in lanes["cutting"])
    w.cutting.plot.tabs.setCurrentWidget(w.cutting.plot.versus)
    qtbot.waitUntil(lambda: w.cutting.plot.versus.points is not None, timeout=60000)
    assert {name for name, _ in lanes["cutting"][2:]} == {"versus"}


def test_a_design_changed_while_hidden_is_the_one_shown_on_raising(window, qtbot, settle, lanes):
    w = window
    _raise_tab(qtbot, w, "cutting")
    _analysed(qtbot, w, ToolDesign())
    _raise_tab(qtbot, w, "versus")
    w.controller.set_field("diameter", 10.0)
    new = settle(w).design
    shown = []
    w.cutting.analysed.connect(lambda a: shown.append(a.diameter))
    lanes.clear()
    _raise_tab(qtbot, w, "cutting")
    _analysed(qtbot, w, new)
    assert shown == [10.0, 10.0]  # both steps of the new design, nothing of the old one
    assert [args[0].diameter for _, args in lanes["cutting"]] == [10.0, 10.0]


def test_closing_reopening_and_floating_the_dock(window, qtbot, settle, lanes):
    w = window
    dock = w.docks["cutting"]
    _raise_tab(qtbot, w, "cutting")
    _analysed(qtbot, w, ToolDesign())
    dock.toggleViewAction().trigger()  # View ▸ Cutting: closed
    qtbot.waitUntil(lambda: not docks.on_screen(w.cutting), timeout=5000)
    lanes.clear()
    d = _release(w, "rake_angle", 12.0)
    settle(w)
    qtbot.wait(300)
    assert lanes["cutting"] == []
    dock.toggleViewAction().trigger()  # back as a tab, behind: still nothing to compute
    qtbot.wait(300)
    if not docks.on_screen(w.cutting):
        assert lanes["cutting"] == []
        dock.setFloating(True)
    _analysed(qtbot, w, d)


def test_switching_tabs_quickly_and_during_a_drag_ends_with_the_released_design(
    window, qtbot, settle, lanes
):
    w = window
    settle(w)
    shown = []  # the helix angle of each analysis the dock shows
    w.cutting.analysed.connect(lambda _a: shown.append(w.cutting.shown[0].helix_angle))
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    for value, key in ((31.0, "cutting"), (32.0, "versus"), (33.0, "cutting"), (34.0, "spline")):
        slider.setValue(value)
        _raise_tab(qtbot, w, key)
    _raise_tab(qtbot, w, "cutting")  # during the drag: the last released design, not a step
    _analysed(qtbot, w, ToolDesign())
    slider.setValue(35.0)
    slider.setSliderDown(False)
    d = w.controller.design
    for key in ("versus", "cutting", "spline", "cutting"):
        _raise_tab(qtbot, w, key)
    _analysed(qtbot, w, d)
    # never a design of the drag's steps (a step's analysis at a rest is only kept)
    assert set(shown) == {ToolDesign().helix_angle, 35.0}


def test_the_studies_ask_for_what_is_on_screen_and_the_rest_when_it_comes(
    window, qtbot, settle, lanes
):
    w = window
    settle(w)
    assert not docks.on_screen(w.spline)  # at 1400 px the spline table is a tab behind
    lanes.clear()
    d = _release(w, "helix_angle", 33.0)
    frame = settle(w)
    spec = w.versus.sweep(d)
    assert _studies(lanes) == [("versus", (d, spec.field, spec.values))]
    np.testing.assert_allclose(
        frame.sweep["i1"], studies.versus(d, spec.field, spec.values)["i1"], rtol=1e-12
    )
    assert frame.splines is None
    _raise_tab(qtbot, w, "spline")
    qtbot.waitUntil(lambda: w.frame.splines is not None and not w.rebuilder.busy, timeout=60000)
    assert _studies(lanes)[1:] == [("splines", (d,))]
    assert w.frame.splines == studies.splines(d)
    assert w.spline.rows == studies.splines(d)
    assert w.frame.sweep is frame.sweep  # kept: not computed again
    # both studies' docks closed: a release computes no study at all
    for key in ("versus", "spline"):
        w.docks[key].toggleViewAction().trigger()
    qtbot.waitUntil(lambda: not docks.on_screen(w.versus), timeout=5000)
    lanes.clear()
    _release(w, "helix_angle", 34.0)
    settle(w)
    qtbot.wait(300)
    assert _studies(lanes) == []


def test_exporting_the_versus_plot_with_its_dock_closed_writes_the_current_design(
    window, qtbot, settle, tmp_path
):
    w = window
    w.docks["versus"].toggleViewAction().trigger()
    qtbot.waitUntil(lambda: not docks.on_screen(w.versus), timeout=5000)
    w.controller.set_field("rake_angle", 12.0)  # the versus plot sweeps the flute count
    d = settle(w).design
    assert w.frame.sweep is None  # not computed: its dock is closed
    header, rows = export.plot_table(w, "versus")
    spec = w.versus.sweep(d)
    expected = studies.versus(d, spec.field, spec.values)
    assert [row[0] for row in rows] == list(spec.values)
    i1 = [np.nan if row[1] == "" else row[1] for row in rows]  # empty where invalid
    np.testing.assert_allclose(i1, expected["i1"], rtol=1e-12)
    before = studies.versus(ToolDesign(), spec.field, spec.values)["i1"]
    assert not np.allclose(i1, before, equal_nan=True)  # the new design's, not the one shown
    path = export.save_plot(w, "versus", tmp_path / "versus.csv")
    assert path.read_text().count("\n") == len(spec.values) + 1
