"""One history of edits for the design and the cutting conditions, driven as a user does.

An invalid condition is a draft the banner explains in the panel's labels; Esc and Ctrl+Z
drop it before anything else; Undo and Redo walk the steps of both in order and the Edit
menu names each; the shank diameter follows D unless told not to.
"""

import numpy as np
import pytest
from PySide6.QtCore import Qt

from endmill_gui.mechanics import Operation
from endmill_gui.model import ToolDesign

pytestmark = pytest.mark.gui

CUTTING_IN_FRONT = True  # the window fixture raises the Cutting dock's tab


def _type(w, qtbot, spin, text):
    """Type ``text`` into a spin box and press Return, the focus in the window."""
    w.activateWindow()
    qtbot.waitUntil(w.isActiveWindow)
    spin.lineEdit().setFocus()
    qtbot.waitUntil(spin.lineEdit().hasFocus)
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), text)
    qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Return)


def _edit_menu(w):
    menu = next(a.menu() for a in w.menuBar().actions() if a.text() == "&Edit")
    menu.aboutToShow.emit()
    return menu


def _too_wide_cut(w, qtbot):
    """A design step (helix 40°), then a radial depth of 14 mm typed on the Ø12 tool."""
    w.controller.set_field("helix_angle", 40.0)
    spin = w.cutting.panel.editors["radial_depth"].spin
    _type(w, qtbot, spin, "14")
    op = w.cutting.controller
    assert op.operation == Operation()
    assert op.draft == {"radial_depth": 14.0}
    return spin


def test_the_banner_says_what_is_wrong_and_what_to_change_in_the_panel_s_labels(window, qtbot):
    w = window
    _too_wide_cut(w, qtbot)
    banner = w.cutting.panel.error
    assert banner.isVisible()  # over the editors, not scrolled away below them
    assert banner.geometry().bottom() < w.cutting.panel.editors["radial_depth"].geometry().top()
    text = banner.text()
    assert "Radial depth of cut a_e = 14 mm is larger than the tool diameter D = 12 mm" in text
    assert "at most D" in text  # what to change
    assert "Esc" in text
    assert "radial_depth" not in text
    assert "radial_depth" not in w.cutting.panel.editors["radial_depth"].toolTip().split("<br>")[-1]


@pytest.mark.parametrize("key", ["esc", "ctrl+z"])
def test_esc_and_undo_discard_the_invalid_condition_first(window, qtbot, key):
    w = window
    spin = _too_wide_cut(w, qtbot)
    assert w.actions.edit._discard.isEnabled()
    _edit_menu(w)
    assert "Discard the invalid edit of Radial depth of cut" in w.actions.undo.text()
    steps = w.controller.undo_stack.index()
    if key == "esc":
        qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Escape)
    else:
        qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    op = w.cutting.controller
    assert op.draft == {}
    assert op.error is None
    assert spin.value() == pytest.approx(Operation().radial_depth)
    assert spin.styleSheet() == ""
    assert not w.cutting.panel.error.isVisible()
    assert w.controller.design.helix_angle == 40.0, "the design step before the draft went"
    assert w.controller.undo_stack.index() == steps
    _edit_menu(w)
    assert w.actions.undo.text() == "&Undo Helix angle"
    qtbot.keyClick(spin.lineEdit(), Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert w.controller.design == ToolDesign()


def test_undo_and_redo_walk_one_history_and_say_which_step(window, qtbot):
    w = window
    _type(w, qtbot, w.panel.editors["flutes"].spin, "3")
    _type(w, qtbot, w.cutting.panel.editors["radial_depth"].spin, "2")
    _type(w, qtbot, w.panel.editors["helix_angle"].spin, "40")
    d3 = ToolDesign(flutes=3, helix_angle=40.0)
    assert (w.controller.design, w.cutting.controller.operation) == (
        d3, Operation(radial_depth=2.0)
    )  # fmt: skip
    seen = []
    for _ in range(3):
        _edit_menu(w)
        seen.append(w.actions.undo.text())
        qtbot.keyClick(w.focusWidget(), Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert seen == ["&Undo Helix angle", "&Undo Radial depth of cut", "&Undo Flutes"]
    assert (w.controller.design, w.cutting.controller.operation) == (ToolDesign(), Operation())
    assert not w.actions.undo.isEnabled()
    redone = []
    for _ in range(3):
        _edit_menu(w)
        redone.append(w.actions.redo.text())
        qtbot.keyClick(
            w.focusWidget(), Qt.Key.Key_Z,
            Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier,
        )  # fmt: skip
    assert redone == ["&Redo Flutes", "&Redo Radial depth of cut", "&Redo Helix angle"]
    assert w.cutting.controller.operation == Operation(radial_depth=2.0)
    assert w.controller.design == d3
    assert not w.actions.redo.isEnabled()


def test_redo_drops_an_invalid_draft_first(window, qtbot):
    w = window
    w.controller.set_field("helix_angle", 40.0)
    w.controller.undo()
    spin = _too_wide_cut(w, qtbot)  # a new step: nothing left to redo
    w.controller.undo()
    w.controller.undo()
    assert w.controller.design == ToolDesign()
    w.cutting.controller.set_field("radial_depth", 14.0)
    w.actions.redo.trigger()
    assert w.cutting.controller.draft == {}
    assert spin.value() == pytest.approx(Operation().radial_depth)
    assert w.controller.design.helix_angle == 40.0


def test_a_condition_slider_drag_is_one_undo_step(window, qtbot):
    w = window
    slider = w.cutting.panel.editors["axial_depth"].slider
    slider.setSliderDown(True)
    for v in np.linspace(slider.value(), 6.0, 5)[1:]:
        slider.setValue(v)
    slider.setSliderDown(False)
    stack = w.controller.undo_stack
    assert w.cutting.controller.operation.axial_depth == pytest.approx(6.0, abs=0.01)  # a step
    assert [stack.text(i) for i in range(stack.count())] == ["Axial depth of cut"]
    w.controller.undo()
    assert w.cutting.controller.operation == Operation()


def test_the_shank_follows_d_by_default_and_stays_when_told(window, qtbot):
    w = window
    follows = w.panel.shank_follows
    shank = w.panel.editors["shank_diameter"]
    assert follows.isChecked()
    assert follows.parentWidget() is shank  # beside the shank diameter's editor
    _type(w, qtbot, w.panel.editors["diameter"].spin, "16")
    assert w.controller.design.shank_diameter == pytest.approx(16.0)
    assert shank.spin.value() == pytest.approx(16.0)
    _edit_menu(w)
    assert w.actions.undo.text() == "&Undo Cutting diameter, Shank diameter"
    w.controller.undo()  # one step takes both back
    assert (w.controller.design.diameter, w.controller.design.shank_diameter) == (12.0, 12.0)
    follows.click()
    assert not follows.isChecked()
    _type(w, qtbot, w.panel.editors["diameter"].spin, "10")
    assert (w.controller.design.diameter, w.controller.design.shank_diameter) == (10.0, 12.0)


def test_a_refused_condition_is_checked_again_when_the_tool_changes(window, qtbot):
    w = window
    op = w.cutting.controller
    _too_wide_cut(w, qtbot)
    w.controller.set_field("diameter", 13.0)  # still narrower than the cut: said anew
    qtbot.waitUntil(lambda: "D = 13 mm" in w.cutting.panel.error.text(), timeout=5000)
    assert op.draft == {"radial_depth": 14.0}
    _type(w, qtbot, w.panel.editors["diameter"].spin, "16")
    qtbot.waitUntil(lambda: op.draft == {}, timeout=5000)
    assert op.operation == Operation(radial_depth=14.0)
    assert not w.cutting.panel.error.isVisible()
    stack = w.controller.undo_stack
    assert [stack.text(i) for i in range(stack.count())] == [
        "Helix angle", "Cutting diameter, Shank diameter", "Cutting diameter, Shank diameter",
        "Radial depth of cut",
    ]  # fmt: skip
    w.controller.undo()
    assert op.operation == Operation()
    assert w.controller.design.diameter == 16.0
