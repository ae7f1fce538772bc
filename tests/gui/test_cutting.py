"""The Cutting dock: conditions panel, undo on the window's stack, plots with model numbers."""

import json
import math

import numpy as np
import pytest
from PySide6.QtCore import Qt

from endmill_gui.gui.docks.cutting_dock import CuttingDock
from endmill_gui.gui.plots.cutting import (
    ANALYSIS_TEXT,
    NO_EDGE_TEXT,
    STALE_COLOR,
    STALE_TEXT,
    key_numbers,
)
from endmill_gui.gui.window.dock_layout import on_screen
from endmill_gui.gui.window.main_window import MainWindow
from endmill_gui.mechanics import Operation, analyse
from endmill_gui.mechanics.document import Document
from endmill_gui.mechanics.units import power_text, three_digits
from endmill_gui.model import ToolDesign
from endmill_gui.model.design.migrations import SCHEMA_VERSION

pytestmark = pytest.mark.gui

CUTTING_IN_FRONT = True  # the window fixture raises the Cutting dock's tab


def _analysed(qtbot, w, d, op, final=False):
    """Wait until the dock shows the analysis of ``d`` with ``op`` (with torsion if final).

    The torsion of a new section shape solves its fluted and neck sections by finite
    elements: seconds each on a busy machine.
    """
    dock = w.cutting

    def shown():
        return dock.shown == (d, op) and not (final and dock.busy)

    qtbot.waitUntil(shown, timeout=120000 if final else 30000)
    a = dock.plot.analysis
    assert a.peak_force == pytest.approx(analyse(d, op, torsion=False).peak_force, rel=1e-12)
    return a


def test_dock_shows_the_model_numbers_of_the_current_design(window, qtbot):
    w = window
    a = _analysed(qtbot, w, ToolDesign(), Operation(), final=True)
    expected = analyse(ToolDesign(), Operation())
    x, fy = w.cutting.plot.curves["fy"].getData()
    assert len(x) == 360
    np.testing.assert_allclose(fy, expected.forces.fy, rtol=1e-12)
    z, delta = w.cutting.plot.curves["tool"].getData()
    np.testing.assert_allclose(delta, 1e3 * np.hypot(*expected.deflection.T), rtol=1e-12)
    _, cylinder = w.cutting.plot.curves["cylinder"].getData()
    assert cylinder[0] > delta[0]  # the 0.8·D rule is softer than the real sections here
    zf, form = w.cutting.plot.curves["form"].getData()
    np.testing.assert_allclose(form, 1e3 * expected.form_error, rtol=1e-12)
    assert w.cutting.plot.curves["cylinder"].opts["pen"].style() == Qt.PenStyle.DashLine
    text = w.cutting.plot.numbers.text()
    assert f"peak force {expected.peak_force:.1f} N" in text
    assert f"D_eq/D = {expected.equivalent_ratio:.3f}" in text
    assert "mean power 1.87 kW" in text  # the default cut: P = 1873 W, in kW, no exponent
    assert "e+" not in text
    assert a.twist == pytest.approx(expected.twist, rel=1e-9)
    assert not w.cutting.plot.busy


def test_the_dock_says_its_first_analysis_is_coming(qtbot, monkeypatch):
    """On screen with no analysis in yet (here its job is held back), the bar under the plots
    is busy analysing the cut."""
    monkeypatch.setattr(CuttingDock, "_start", lambda *args, **kwargs: None)
    w = MainWindow()
    qtbot.addWidget(w)
    w.show()
    qtbot.waitUntil(lambda: w.frame is not None, timeout=20000)  # the first start's layout
    w.docks["cutting"].raise_()
    qtbot.waitUntil(lambda: on_screen(w.cutting) and w.cutting.busy, timeout=5000)
    assert w.cutting.shown is None
    assert w.cutting.plot.busy
    assert w.cutting.plot.progress.format() == ANALYSIS_TEXT
    w.close()


def _key_lines(d, op, a) -> list[str]:
    """Every key-number line, each from the analysis's arrays by its own formula.

    The torque is the slices' sum (N·mm → N·m), the power |T|·ω averaged over the revolution,
    the peak force the largest |(Fx, Fy, Fz)|; each figure as the dock rounds it.
    """
    f = a.forces
    torque = f.slice_torque.sum(axis=1) / 1000.0
    omega = 2 * math.pi * op.rpm / 60
    top, shear = int(np.argmax(a.stress)), int(np.argmax(a.shear_stress))
    return [
        f"peak force {np.sqrt(f.fx**2 + f.fy**2 + f.fz**2).max():.1f} N",
        f"max tip deflection {1e3 * np.hypot(*a.tip_deflection.T).max():.2f} µm",
        f"wall form error up to {1e3 * np.abs(a.form_error).max():.2f} µm",
        f"max bending stress {a.stress[top]:.1f} MPa at z = {a.z[top]:.1f} mm",
        f"D_eq/D = {a.equivalent_diameter / d.diameter:.3f} (rule 0.8)",
        f"peak torque {three_digits(np.abs(torque).max())} N·m",
        f"mean power {power_text((np.abs(torque) * omega).mean())}",
        f"max shear stress {a.shear_stress[shear]:.2f} MPa at z = {a.z[shear]:.1f} mm",
        f"tip twist {1e3 * abs(a.twist):.3f} mrad",
    ]


def test_every_key_number_line_is_the_mechanics_own(window, qtbot):
    """A tapered ball in a partial cut: each line the dock shows, and no other."""
    w = window
    d = ToolDesign.preset("tapered-ball")
    op = Operation(rpm=6000.0, radial_depth=1.5, axial_depth=4.0, stickout=36.0)
    w.load_preset("tapered-ball")
    w.cutting.controller.load(op)
    _analysed(qtbot, w, d, op, final=True)
    shown = w.cutting.plot.numbers.text().split("\n")
    expected = _key_lines(d, op, analyse(d, op))
    assert sorted(shown) == sorted(expected)


def test_a_cut_that_reaches_no_edge_says_so_and_shows_no_infinity():
    """A ball's tip 0.1 mm deep, 3 mm in from the outer radius: its edges there are 1 mm from
    the axis, inside the cut's 2 mm, so no edge cuts; the numbers say it, with no NaN or inf
    in the dock or the CLI's JSON."""
    d = ToolDesign.preset("ball")
    a = analyse(d, Operation(axial_depth=0.1, radial_depth=3.0), torsion=False)
    assert a.peak_force == 0.0
    lines = key_numbers(a).split("\n")
    assert lines[0] == NO_EDGE_TEXT
    assert not any(word in line for line in lines for word in ("inf", "nan"))
    assert "D_eq/D: none" in key_numbers(a)
    summary = json.loads(json.dumps(a.summary(), allow_nan=False))
    assert summary["equivalent_ratio"] is None
    reached = analyse(d, Operation(axial_depth=2.0, radial_depth=3.0), torsion=False)
    assert NO_EDGE_TEXT not in key_numbers(reached)
    assert f"D_eq/D = {reached.equivalent_ratio:.3f}" in key_numbers(reached)


def test_typing_a_condition_is_one_undo_step_on_the_window_stack(window, qtbot):
    w = window
    _analysed(qtbot, w, ToolDesign(), Operation())
    spin = w.cutting.panel.editors["rpm"].spin
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, "4000")
    qtbot.keyClick(spin, Qt.Key.Key_Return)
    op = Operation(rpm=4000.0)
    assert w.cutting.controller.operation == op
    a = _analysed(qtbot, w, ToolDesign(), op)
    # forces do not depend on the speed, power does: P = T·2π·n/60
    assert a.forces.power.mean() == pytest.approx(
        abs(a.forces.torque).mean() * 2 * math.pi * 4000 / 60, rel=1e-12
    )
    assert w.controller.undo_stack.undoText() == Operation.field_info("rpm").label
    w.actions.undo.trigger()
    assert w.cutting.controller.operation == Operation()
    assert spin.value() == pytest.approx(8000.0)
    w.actions.redo.trigger()
    assert w.cutting.controller.operation.rpm == 4000.0


def test_design_and_condition_edits_share_one_history(window, qtbot, settle):
    w = window
    w.controller.set_field("flutes", 3)
    w.cutting.controller.set_field("radial_depth", 2.0)
    w.controller.set_field("helix_angle", 40.0)
    stack = w.controller.undo_stack
    assert [stack.text(i) for i in range(stack.count())] == [
        "Flutes", Operation.field_info("radial_depth").label, "Helix angle"
    ]  # fmt: skip
    w.actions.undo.trigger()
    w.actions.undo.trigger()
    assert w.cutting.controller.operation.radial_depth == Operation().radial_depth
    assert w.controller.design.flutes == 3
    d = ToolDesign().with_changes(flutes=3)
    settle(w)
    _analysed(qtbot, w, d, Operation())


def test_a_new_design_is_analysed_on_its_full_frame(window, qtbot, settle):
    w = window
    _analysed(qtbot, w, ToolDesign(), Operation())
    slider = w.panel.editors["rake_angle"].slider
    slider.setSliderDown(True)
    for v in (10.0, 14.0, 18.0):
        slider.setValue(v)
    slider.setSliderDown(False)
    settle(w)
    d = ToolDesign().with_changes(rake_angle=18.0)
    assert w.controller.design == d
    _analysed(qtbot, w, d, Operation())


def test_a_cut_wider_than_the_tool_is_refused_and_named(window, qtbot):
    w = window
    _analysed(qtbot, w, ToolDesign(), Operation())
    editor = w.cutting.panel.editors["radial_depth"]
    editor.spin.setValue(20.0)  # D = 12 mm
    assert w.cutting.controller.operation == Operation()
    assert "radial_depth" in w.cutting.controller.error.fields
    assert "larger than the tool diameter" in w.cutting.panel.error.text()
    assert "#d32f2f" in editor.spin.styleSheet()
    editor.spin.setValue(6.0)
    assert w.cutting.controller.operation.radial_depth == 6.0
    assert w.cutting.panel.error.isHidden()
    assert editor.spin.styleSheet() == ""


def test_save_and_open_keep_the_conditions(window, qtbot, tmp_path):
    w = window
    w.cutting.controller.set_field("material", "Ti-6Al-4V")
    w.cutting.controller.set_field("stickout", 50.0)
    path = tmp_path / "cut"
    assert w.save_path(path)
    saved = json.loads((tmp_path / "cut.endmill.json").read_text())
    assert saved["version"] == SCHEMA_VERSION
    assert saved["operation"]["material"] == "Ti-6Al-4V"
    w.new()
    assert w.cutting.controller.operation == Operation()
    assert w.open_path(tmp_path / "cut.endmill.json")
    assert w.cutting.controller.operation == Operation(material="Ti-6Al-4V", stickout=50.0)
    assert w.cutting.panel.editors["material"].combo.currentText() == "Ti-6Al-4V"
    old = ToolDesign.preset("flat").to_json(tmp_path / "old.json")  # version 1
    assert w.open_path(old)
    assert w.controller.design == ToolDesign.preset("flat")
    assert w.cutting.controller.operation == Operation()
    assert Document.load(old).operation == Operation()


def test_a_design_the_cut_no_longer_fits_is_reported_in_the_dock(window, qtbot, settle):
    w = window
    w.cutting.controller.set_field("radial_depth", 11.0)  # fits D = 12
    w.load_preset("flat")  # D = 10
    settle(w)
    qtbot.waitUntil(lambda: "radial_depth" in w.cutting.plot.numbers.text(), timeout=20000)
    assert "larger than the tool diameter" in w.cutting.plot.numbers.text()
    assert w.cutting.controller.operation.radial_depth == 11.0  # nothing is lost
    w.cutting.controller.set_field("radial_depth", 4.0)
    _analysed(qtbot, w, ToolDesign.preset("flat"), Operation(radial_depth=4.0))


def test_versus_tab_sweeps_a_design_field_against_peak_force_and_tip_deflection(window, qtbot):
    from endmill_gui.mechanics import study
    from endmill_gui.work import sweeps

    w = window
    versus = w.cutting.plot.versus
    d, op = ToolDesign(), Operation()
    _analysed(qtbot, w, d, op)
    # pick the helix angle (thesis Fig. 5.4) with the keyboard in the tab's combo box
    w.cutting.plot.tabs.setCurrentWidget(versus)
    versus.combo.setFocus()
    target = versus.combo.findData("helix_angle")
    key = Qt.Key.Key_Up if target < versus.combo.currentIndex() else Qt.Key.Key_Down
    for _ in range(versus.combo.count()):
        if versus.field == "helix_angle":
            break
        qtbot.keyClick(versus.combo, key)
    assert versus.field == "helix_angle"
    qtbot.waitUntil(lambda: versus.points is not None and not w.cutting.study_busy, timeout=60000)
    values = sweeps.sweep(d, "helix_angle", *sweeps.default_range(d, "helix_angle")).values
    expected = study.versus(d, op, "helix_angle", values)
    x, force = versus.curves["force"].getData()
    np.testing.assert_allclose(x, values)
    np.testing.assert_allclose(force, [p.peak_force for p in expected], rtol=1e-12)
    _, deflection = versus.curves["deflection"].getData()
    np.testing.assert_allclose(
        deflection, [1e3 * p.max_tip_deflection for p in expected], rtol=1e-12
    )
    # the current design is marked on its own point of both curves
    mx, my = versus.markers["force"].getData()
    assert list(mx) == [d.helix_angle]
    assert my[0] == pytest.approx(analyse(d, op, n_z=20, torsion=False).peak_force, rel=1e-12)


def test_a_held_slider_at_rest_is_analysed_and_kept_and_its_release_shows_it_at_once(
    window, qtbot, settle, monkeypatch
):
    from endmill_gui.gui import jobs

    w = window
    _analysed(qtbot, w, ToolDesign(), Operation(), final=True)
    analysed, submit = [], jobs.submit

    def recorded(lane, callback, fn, *args, **kwargs):
        if fn is analyse:
            analysed.append(args[0])
        return submit(lane, callback, fn, *args, **kwargs)

    monkeypatch.setattr(jobs, "submit", recorded)
    shown = []  # the helix angle of each analysis the dock shows
    w.cutting.analysed.connect(lambda _a: shown.append(w.cutting.shown[0].helix_angle))
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(37.0)
    d = w.controller.design
    # held still: analysed, with its torsion, and kept; the dock still shows the released design
    steps = w.cutting._steps  # noqa: SLF001 -- what the rest computed, before the release
    qtbot.waitUntil(lambda: steps.result(("torsion", d, Operation())) is not None, timeout=30000)
    assert w.viewport.frame.quality == "preview"
    assert analysed == [d]
    assert shown == []
    assert w.cutting.shown == (ToolDesign(), Operation())
    slider.setSliderDown(False)
    assert w.cutting.shown == (d, Operation())  # at the release, at once
    assert not w.cutting.busy
    assert settle(w).design == d
    _analysed(qtbot, w, d, Operation(), final=True)
    assert analysed == [d]  # the release found it
    assert shown == [37.0]


def test_numbers_of_the_released_design_are_marked_while_a_slider_is_held(window, qtbot):
    w = window
    plot = w.cutting.plot
    _analysed(qtbot, w, ToolDesign(), Operation())
    assert not plot.stale
    assert plot.numbers.styleSheet() == ""
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    slider.setValue(slider.value() + 3)  # a held slider: the window shows another design
    qtbot.waitUntil(lambda: w.controller.design != ToolDesign())
    assert w.cutting.shown == (ToolDesign(), Operation())  # the released design's numbers
    assert plot.stale
    assert STALE_COLOR in plot.numbers.styleSheet()
    assert plot.progress.text() == STALE_TEXT
    slider.setSliderDown(False)
    d = w.controller.design
    _analysed(qtbot, w, d, Operation())
    assert not plot.stale
    assert plot.numbers.styleSheet() == ""
    assert plot.progress.text() != STALE_TEXT
