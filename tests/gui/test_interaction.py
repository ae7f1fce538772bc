"""The panel and the views driven as a designer does: wheel, keys, drags."""

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

pytestmark = pytest.mark.gui


def _wheel(widget, steps=-3):
    """Turn the mouse wheel over the middle of ``widget`` (negative: toward the user)."""
    centre = QPointF(widget.rect().center())
    event = QWheelEvent(
        centre, QPointF(widget.mapToGlobal(centre.toPoint())), QPoint(0, 0),
        QPoint(0, 120 * steps), Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase, False,
    )  # fmt: skip
    QApplication.sendEvent(widget, event)


@pytest.mark.parametrize("name", ["hand", "flutes", "helix_angle"])
def test_wheel_over_the_panel_scrolls_and_changes_nothing(window, qtbot, name):
    w = window
    editor = w.panel.editors[name]
    bar = w.panel.verticalScrollBar()
    before = w.controller.design
    for target in [t for t in (editor.combo, editor.slider, editor.spin) if t is not None]:
        bar.setValue(bar.minimum())
        _wheel(target)
        assert w.controller.design == before, f"the wheel over {name}'s editor changed it"
        assert bar.value() > bar.minimum(), "the panel did not scroll"
    assert w.controller.undo_stack.count() == 0


def test_wheel_changes_a_focused_spin_box(window, qtbot):
    w = window
    spin = w.panel.editors["flutes"].spin
    w.activateWindow()
    qtbot.waitUntil(w.isActiveWindow)
    spin.setFocus()
    qtbot.waitUntil(spin.hasFocus)
    _wheel(spin, steps=1)
    assert w.controller.design.flutes == 5


def _focus(w, qtbot, widget):
    w.activateWindow()
    qtbot.waitUntil(w.isActiveWindow)
    widget.setFocus()
    qtbot.waitUntil(widget.hasFocus)


def _invalid_core(w, qtbot, settle):
    """A valid step (core radius 3.0), then an invalid draft (5.9) typed into the spin box."""
    c = w.controller
    c.set_field("core_radius", 3.0)
    settle(w)
    spin = w.panel.editors["core_radius"].spin
    _focus(w, qtbot, spin.lineEdit())
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), "5.9")
    qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Return)
    assert c.error is not None
    assert "core_radius" in c.draft
    assert w.banner.isVisible()
    return spin


@pytest.mark.parametrize("key", ["ctrl+z", "esc"])
def test_undo_and_esc_from_the_spin_box_discard_only_the_draft(window, qtbot, settle, key):
    w = window
    c = w.controller
    spin = _invalid_core(w, qtbot, settle)
    steps = c.undo_stack.index()
    if key == "esc":
        qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Escape)
    else:
        qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert c.error is None
    assert c.draft == {}
    assert c.design.core_radius == pytest.approx(3.0), "the step before the draft was undone"
    assert c.undo_stack.index() == steps
    assert spin.value() == pytest.approx(3.0)
    assert not w.banner.isVisible()
    assert spin.styleSheet() == ""
    qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert c.design.core_radius == pytest.approx(3.6)  # now the step itself


def test_esc_from_other_widgets_returns_to_the_last_valid_design(window, qtbot, settle):
    w = window
    c = w.controller
    for widget in (w.versus.combo, w.panel.editors["hand"].combo, w.viewport.plotter.interactor):
        _invalid_core(w, qtbot, settle)
        _focus(w, qtbot, widget)
        qtbot.keyClick(widget, Qt.Key.Key_Escape)
        assert c.draft == {}, f"Esc in {type(widget).__name__} kept the draft"
        assert c.design.core_radius == pytest.approx(3.0)


def test_undo_menu_says_it_discards_the_draft(window, qtbot, settle):
    w = window
    _invalid_core(w, qtbot, settle)
    w.menuBar().actions()[1].menu().aboutToShow.emit()
    assert "invalid edit" in w.actions.undo.text()
    w.actions.undo.trigger()
    assert w.controller.design.core_radius == pytest.approx(3.0)
    assert "Undo" in w.actions.undo.text()
    assert "invalid" not in w.actions.undo.text()


def test_reset_field_says_and_goes_to_the_last_valid_value(window, qtbot, settle):
    w = window
    c = w.controller
    spin = _invalid_core(w, qtbot, settle)
    edit = next(a.menu() for a in w.menuBar().actions() if a.text() == "&Edit")
    edit.aboutToShow.emit()
    reset = next(a for a in edit.actions() if a.text().startswith("Reset &field"))
    assert reset.text().endswith("last valid value")
    reset.trigger()
    assert c.draft == {}
    assert c.design.core_radius == pytest.approx(3.0)
    assert spin.value() == pytest.approx(3.0)
    edit.aboutToShow.emit()
    assert reset.text().endswith("default")
    reset.trigger()
    assert c.design.core_radius == pytest.approx(3.6)
