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
