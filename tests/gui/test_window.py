"""The designer's window: opening, sliders per group, drags, invalid designs, files, exports."""

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QImage

from endmill_gui.gui.files import export
from endmill_gui.model import DesignError, ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.edges import envelope
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.section import cut as model_section

pytestmark = pytest.mark.gui
SHARED_WINDOW = True  # the window fixture: one window for the tests of this module


def _tooth_tips(view) -> int:
    x, y = view.outline.getData()
    r = np.hypot(x[:-1], y[:-1])
    on_circle = r > r.max() * (1 - 1e-9)
    return int((on_circle & ~np.roll(on_circle, 1)).sum())


def _slide(settle, w, name, value):
    """Drag a field's slider to ``value`` in a few steps, as the mouse would."""
    editor = w.panel.editors[name]
    slider = editor.slider
    start = slider.value()
    slider.setSliderDown(True)
    for v in np.linspace(start, value, 4)[1:]:
        slider.setValue(v)
    slider.setSliderDown(False)
    return settle(w)


def test_window_opens_with_everything_populated(window, qtbot):
    w = window
    w.docks["spline"].setFloating(True)  # at 1400 px a tab behind the versus plot: both shown
    # the studies (versus plot, spline table) follow the first full frame
    qtbot.waitUntil(lambda: w.versus.data is not None and w.frame.splines is not None)
    f = w.frame
    assert f.design == ToolDesign()
    assert len(f.body.triangles) > 1000
    assert w.viewport.body.n_cells == len(f.body.triangles)
    ends = cutting_edges.end_edges(f.design)  # drawn after the side edges
    assert w.viewport.edges.n_points == 4 * len(f.edges[0]) + sum(len(e) for e in ends)
    assert _tooth_tips(w.section_view) == 4
    x, y = w.along_z.curves["ix"].getData()
    assert len(x) > 100
    assert np.all(np.isfinite(y))
    assert w.versus.data["values"].tolist() == [2, 3, 4, 5, 6, 7, 8]
    assert w.spline.table.item(2, 1).text().isdigit()
    img = w.viewport.image()
    assert img.reshape(-1, img.shape[-1]).std(axis=0).max() > 10  # not all one colour


def test_window_screenshot_shows_pixels(window, tmp_path):
    path = window.export_window(tmp_path / "window.png")
    image = QImage(str(path))
    assert image.width() == window.width()
    ptr = image.convertToFormat(QImage.Format.Format_RGB888)
    arr = np.frombuffer(ptr.constBits(), np.uint8).reshape(ptr.height(), ptr.bytesPerLine())
    assert len(np.unique(arr[:, : 3 * ptr.width()])) > 50


def test_flutes_slider_changes_tooth_tips_and_highlighted_bar(window, qtbot, settle):
    f = _slide(settle, window, "flutes", 6)
    assert f.design.flutes == 6
    assert _tooth_tips(window.section_view) == 6
    pens = window.versus.bars_i1.opts["pens"]
    highlighted = [
        x
        for x, p in zip(window.versus.data["values"], pens, strict=True)
        if p.style() != Qt.PenStyle.NoPen
    ]
    assert highlighted == [6]


def test_helix_slider_changes_end_of_flute_lag(window, qtbot, settle):
    d0 = window.frame.design
    f = _slide(settle, window, "helix_angle", 45.0)
    assert f.design.helix_angle == pytest.approx(45.0)
    end = f.edges[0][-1]
    lag = math.atan2(end[1], end[0])
    # cylinder part: psi grows by tan(theta) * L / R_K from the torus; compare to the model
    expected = float(edges.lag_angle(f.design, f.design.flute_end))
    assert math.remainder(lag - expected, 2 * math.pi) == pytest.approx(0, abs=1e-9)
    before = float(edges.lag_angle(d0, d0.flute_end))
    assert expected - before > 0.3  # tan 45 - tan 35 = 0.30 over L / R_K = 4.3


def test_core_ratio_slider_changes_ix_along_z(window, qtbot, settle):
    ix0 = window.along_z.curves["ix"].getData()[1].copy()
    f = _slide(settle, window, "core_ratio", 0.7)
    assert f.design.core_radius == pytest.approx(4.2)
    z, ix = window.along_z.curves["ix"].getData()
    fluted = z < f.design.flute_end
    assert np.all(ix[fluted][5:] > ix0[fluted][5:])
    # independent check at one height: Green's theorem on the model's section polygon
    k = int(np.argmax(fluted & (z > 5)))
    poly = model_section.polygon_at(f.design, z[k])
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    ix_green = np.sum((y**2 + y * yn + yn**2) * (x * yn - xn * y)) / 12
    assert ix[k] == pytest.approx(ix_green, rel=1e-6)


def test_curves_along_z_follow_on_release(window, qtbot, settle):
    ix0 = window.along_z.curves["ix"].getData()[1].copy()
    slider = window.panel.editors["core_ratio"].slider
    slider.setSliderDown(True)
    slider.setValue(0.7)
    qtbot.waitUntil(lambda: window.frame.design.core_radius == pytest.approx(4.2), timeout=10000)
    # a preview frame: the plot (and its CSV) keep the last full frame's curves
    assert window.frame.quality == "preview"
    assert window.frame.along_z is None
    np.testing.assert_array_equal(window.along_z.curves["ix"].getData()[1], ix0)
    header, rows = export.plot_table(window, "along_z")
    ix_column = header.index("ix_mm4")
    np.testing.assert_array_equal(np.array([row[ix_column] for row in rows], dtype=float), ix0)
    slider.setSliderDown(False)
    f = settle(window)
    z, ix = window.along_z.curves["ix"].getData()
    assert len(z) == 400
    fluted = z < f.design.flute_end
    assert np.all(ix[fluted][5:] > ix0[fluted][5:])


def test_envelope_and_profile_and_neck_sliders(window, qtbot, settle):
    window.docks["spline"].raise_()  # its fits are computed while it is on screen
    f = _slide(settle, window, "flute_length", 30.0)
    assert f.design.flute_length == pytest.approx(30.0)
    assert f.body.points[:, 2].max() == pytest.approx(f.design.shank_end)
    f = _slide(settle, window, "rake_angle", 12.0)
    assert f.design.rake_angle == pytest.approx(12.0)
    f = _slide(settle, window, "shank_length", 50.0)
    assert f.body.points[:, 2].max() == pytest.approx(f.design.shank_end)
    f = _slide(settle, window, "w3", 2.0)
    assert f.design.w3 == pytest.approx(2.0)
    window.controller.set_field("spline_tolerance", 0.001)
    f = settle(window)
    assert f.splines["lsq"]["max_error"] <= 0.001 * 1.0001
    assert envelope.z_range(f.design)[1] == f.design.flute_end


def test_drag_is_one_undo_step(window, qtbot, settle):
    _slide(settle, window, "helix_angle", 40.0)
    assert window.controller.undo_stack.count() == 1
    window.controller.undo_stack.undo()
    assert window.controller.design.helix_angle == 35.0


def test_dragging_control_point_changes_flute_and_ix(window, qtbot, settle):
    w = window
    f0 = w.frame
    ix0 = f0.properties.ix
    handle = w.section_view.handles["P3"]
    pos = np.array([handle.pos().x(), handle.pos().y()])
    target = pos * 0.93  # toward the axis: a deeper flute
    w.section_view.move_handle("P3", target)
    f = settle(w)
    assert f.design.p3_radius is not None
    assert f.design.p3_angle is not None
    assert f.properties.ix < ix0
    new = w.section_view.handles["P3"].pos()
    assert np.allclose([new.x(), new.y()], target, atol=1e-6)
    assert w.controller.undo_stack.count() == 1


def test_constrained_control_point_stays_on_its_line(window, qtbot, settle):
    w = window
    handle = w.section_view.handles["P6"]
    pos = np.array([handle.pos().x(), handle.pos().y()])
    w.section_view.move_handle("P6", pos + np.array([0.3, 0.3]))
    f = settle(w)
    assert f.design.p6_distance is not None
    from endmill_gui.model.section import flute

    origin, direction = flute.profile(f.design).constraint("P6")
    p6 = flute.profile(f.design).control["P6"]
    off = p6 - origin
    assert abs(off[0] * direction[1] - off[1] * direction[0]) < 1e-9


def test_invalid_combination_keeps_last_mesh_and_valid_value_clears(window, qtbot, settle):
    w = window
    bounds, n_points = w.viewport.body.bounds, w.viewport.body.n_points
    editor = w.panel.editors["core_ratio"]
    editor.spin.setValue(0.9)  # r0 = 5.4 mm reaches point B: invalid, though in the spin range
    assert w.banner.isVisible()
    assert "Core diameter 2r0/D = 0.9 × D = 10.8 mm" in w.banner.text()  # input, mm
    assert "core_ratio" not in w.banner.text()
    assert "|OB|" not in w.banner.text()
    assert "border" in editor.spin.styleSheet()
    assert editor.spin.value() == pytest.approx(0.9)  # the bad value stays editable
    assert w.controller.design.core_radius == pytest.approx(3.6)
    qtbot.wait(50)
    assert not w.rebuilder.busy
    assert w.viewport.body.bounds == bounds
    assert w.viewport.body.n_points == n_points
    editor.spin.setValue(0.63)
    assert not w.banner.isVisible()
    assert editor.spin.styleSheet() == ""
    f = settle(w)
    assert f.design.core_radius == pytest.approx(3.78)


def test_viewport_screenshot_size_and_scale(window, tmp_path):
    w = window
    size = w.viewport.plotter.window_size
    p1 = w.export_viewport(tmp_path / "shot.png", scale=1)
    p2 = w.export_viewport(tmp_path / "shot2.png", scale=2, transparent=True)
    i1, i2 = QImage(str(p1)), QImage(str(p2))
    assert (i1.width(), i1.height()) == tuple(size)
    assert (i2.width(), i2.height()) == (2 * size[0], 2 * size[1])
    assert i2.hasAlphaChannel()
    # the background is transparent (corner), the tool opaque (it covers the centre row somewhere)
    assert i2.pixelColor(2, 2).alpha() == 0
    row = [i2.pixelColor(x, i2.height() // 2).alpha() for x in range(0, i2.width(), 4)]
    assert max(row) == 255
    arr = np.array(w.viewport.image())
    centre = arr[
        arr.shape[0] // 4 : 3 * arr.shape[0] // 4, arr.shape[1] // 3 : 2 * arr.shape[1] // 3
    ]
    assert len(np.unique(centre.reshape(-1, centre.shape[-1]), axis=0)) > 20  # the tool shows


def test_save_new_open_restores_every_field(window, qtbot, tmp_path, settle):
    w = window
    c = w.controller
    c.set_fields(
        {
            "helix_angle": 41.0,
            "flutes": 3,
            "p2_radius_ratio": 1 / 3,
            "p2_angle": 40.0,
            "hand": "left",
            "spline_method": "taylor",
        }
    )
    edited = c.design
    assert w.save_path(tmp_path / "tool")
    path = tmp_path / "tool.endmill.json"
    assert path.is_file()
    w.new()
    assert c.design == ToolDesign()
    assert w.open_path(path)
    assert c.design.to_dict() == edited.to_dict()
    settle(w)


def test_damaged_file_leaves_design_unchanged(window, tmp_path):
    w = window
    w.controller.set_field("helix_angle", 38.0)
    before = w.controller.design
    bad = tmp_path / "bad.endmill.json"
    bad.write_text('{"schema": "endmill-studio/design", "version": 1, "design": {"flutes": ')
    assert not w.open_path(bad)
    assert w.controller.design == before
    assert "not a readable design file" in w.last_report.text()
    w.last_report.close()


def test_undo_redo_three_edits(window, qtbot, settle):
    c = window.controller
    c.set_field("helix_angle", 40.0)
    c.set_field("flutes", 5)
    c.set_field("rake_angle", 5.0)
    states = [(35.0, 4, 8.0), (40.0, 4, 8.0), (40.0, 5, 8.0), (40.0, 5, 5.0)]

    def state():
        d = c.design
        return (d.helix_angle, d.flutes, d.rake_angle)

    for i in (2, 1, 0):
        c.undo_stack.undo()
        assert state() == states[i]
    for i in (1, 2, 3):
        c.undo_stack.redo()
        assert state() == states[i]
    assert window.panel.editors["rake_angle"].spin.value() == 5.0
    f = settle(window)
    assert f.design.flutes == 5


def test_auto_field_shows_resolved_value(window):
    editor = window.panel.editors["p1_distance_ratio"]
    assert editor.auto.isChecked()
    assert not editor.spin.isEnabled()
    assert editor.spin.value() > 0
    editor.auto.setChecked(False)
    assert window.controller.design.p1_distance_ratio == pytest.approx(editor.spin.value())


def test_section_marker_moves_section(window, qtbot):
    w = window
    w.along_z.marker.setValue(20.0)
    qtbot.waitUntil(lambda: w.frame.z == pytest.approx(20.0) and not w.rebuilder.busy)
    assert w.viewport.section.points[:, 2] == pytest.approx(20.0)


def test_versus_combo_sweeps_rake_angle(window, qtbot):
    w = window
    w.versus.combo.setCurrentIndex(w.versus.combo.findData("rake_angle"))
    qtbot.waitUntil(lambda: w.versus.data is not None and w.versus.data["field"] == "rake_angle")
    values = w.versus.data["values"]
    assert values.min() == pytest.approx(-2.0)
    assert values.max() == pytest.approx(18.0)
    x, _ = w.versus.line_i2.getData()
    assert len(x) == len(values)


def test_spline_table_shows_every_column_at_1400_by_900(window, qtbot):
    table = window.spline.table
    window.docks["spline"].raise_()  # a tab behind the versus plot: filled once in front
    qtbot.waitUntil(lambda: table.item(2, 3) is not None, timeout=20000)
    assert window.size().width() == 1400
    assert table.horizontalHeader().length() <= table.viewport().width()
    assert table.verticalHeader().length() <= table.viewport().height()


@pytest.mark.parametrize(("field", "value"), [("core_ratio", 0.75), ("diameter", 10.0)])
def test_versus_rule_of_thumb_follows_each_swept_design(window, qtbot, settle, field, value):
    """π(0.8 R_K)⁴/4 of every swept design that is valid, NaN where the sweep refused it."""
    w = window
    w.versus.combo.setCurrentIndex(w.versus.combo.findData(field))
    w.controller.set_field(field, value)
    qtbot.waitUntil(lambda: w.versus.data is not None and w.versus.data["field"] == field)
    settle(w)
    d, x = w.controller.design, w.versus.data["values"]
    expected = []
    for v in x:
        try:
            r = d.with_changes(**{field: float(v)}).reference_radius
        except DesignError:
            r = math.nan
        expected.append(math.pi * (0.8 * r) ** 4 / 4)
    shown_x, shown = w.versus.approx.getData()
    np.testing.assert_array_equal(shown_x, x)
    np.testing.assert_allclose(shown, expected, rtol=1e-12)
    assert np.isfinite(shown).any()
    if field == "core_ratio":
        assert np.isnan(shown).any()  # the sweep reaches invalid core radii
    else:
        assert np.ptp(shown[np.isfinite(shown)]) > 0  # R_K follows the swept diameter


def test_tooltips_wait_for_the_drags_end_then_show_the_final_design(window, qtbot, settle):
    """During a drag the panel skips the tooltips; the release brings every one up to date."""
    from endmill_gui.gui.panels.parameter_panel import field_tooltip
    from endmill_gui.model.ranges import REFINED, field_range

    w = window
    panel = w.panel
    core = panel.editors["core_ratio"]
    before = core.toolTip()
    slider = panel.editors["diameter"].slider
    slider.setSliderDown(True)
    for v in (12.5, 13.0, 14.0):
        slider.setValue(v)
    qtbot.wait(3 * 100)  # the drag's throttled refreshes (`DRAG_REFRESH_MS`) run
    assert w.controller.dragging
    assert core.toolTip() == before  # D changed its range in mm, the tooltip waits
    slider.setSliderDown(False)  # no event-loop turn: the release itself refreshes
    d = w.controller.design
    assert d.diameter == 14.0
    for name, editor in panel.editors.items():
        if editor.info.choices or name in REFINED:
            continue
        assert editor.toolTip() == field_tooltip(name, editor.info, d, field_range(d, name))
    assert panel.derived["R_K"].text() == f"{d.reference_radius:.4g} mm"
    settle(w)
    lo, hi = field_range(d, "core_ratio", refine=True)
    qtbot.waitUntil(lambda: core.toolTip() == field_tooltip("core_ratio", core.info, d, (lo, hi)))


def test_a_closed_window_filters_no_more_of_the_applications_events(qtbot, monkeypatch):
    """The Edit menu's application-wide event filter goes with its window: a closed window that
    lives on (a test's, a second window's) must not see every later event of the application."""
    import sys

    from PySide6.QtCore import QCoreApplication, QEvent, Qt
    from PySide6.QtGui import QKeyEvent
    from PySide6.QtWidgets import QWidget

    from endmill_gui.gui.window.menus import EditState

    seen = []

    def calls(frame, event, _arg):
        if event == "call" and frame.f_code is EditState.eventFilter.__code__:
            seen.append(frame.f_locals["self"])

    def filtered() -> bool:
        seen.clear()
        key = QKeyEvent(QEvent.Type.ShortcutOverride, Qt.Key.Key_A, Qt.KeyboardModifier.NoModifier)
        sys.setprofile(calls)
        try:
            QCoreApplication.sendEvent(probe, key)
        finally:
            sys.setprofile(None)
        return window.actions.edit in seen

    from endmill_gui.gui.window.main_window import MainWindow

    monkeypatch.setattr(MainWindow, "confirm_discard", lambda self: True)
    window = MainWindow()  # its own: the module's tests share theirs
    qtbot.addWidget(window)
    probe = QWidget()
    assert filtered()  # while the window is open it sees the application's events
    window.close()
    assert not filtered()


def test_a_closed_window_leaves_no_plot_export_dialog_open(qtbot, monkeypatch):
    """A plot's Export… dialog (its context menu's) is a window of its own: it closes with the
    main window instead of living on over plots that are gone."""
    from endmill_gui.gui.window.main_window import MainWindow

    monkeypatch.setattr(MainWindow, "confirm_discard", lambda self: True)
    window = MainWindow()  # its own: the module's tests share theirs
    qtbot.addWidget(window)
    window.show()
    scenes = [window.along_z.plot.scene(), window.cutting.plot.forces.scene()]
    for scene in scenes:
        scene.contextMenuItem = scene.items()[0]
        scene.showExportDialog()
    dialogs = [scene.exportDialog for scene in scenes]
    assert all(dialog.isVisible() for dialog in dialogs)
    window.close()
    assert not any(dialog.isVisible() for dialog in dialogs)
