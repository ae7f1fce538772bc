"""File and Help menus: recent files, the unsaved-changes prompt, Reset field/all, shortcuts."""

import pytest
from PySide6.QtWidgets import QFileDialog, QMessageBox

from endmill_gui.gui import dialogs
from endmill_gui.gui.main_window import MainWindow
from endmill_gui.mechanics.document import Document
from endmill_gui.model import ToolDesign

pytestmark = pytest.mark.gui

ASK = MainWindow.confirm_discard  # the real prompt (the window fixture answers "discard")
Button = QMessageBox.StandardButton


def _menu(w, title):
    return next(a.menu() for a in w.menuBar().actions() if a.text().replace("&", "") == title)


def _action(w, title, text):
    menu = _menu(w, title)
    return next(a for a in menu.actions() if a.text().replace("&", "").rstrip("…") == text)


def test_parameter_reference_lists_every_field(window):
    window.parameter_reference()
    ref = window.findChildren(dialogs.ParameterReference)[-1]
    assert ref.isVisible()
    table = ref.table
    headers = [table.horizontalHeaderItem(c).text() for c in range(table.columnCount())]
    for column in ("Field", "Symbol", "Unit", "Range", "Group", "Meaning"):
        assert column in headers
    assert table.rowCount() == len(ToolDesign.field_names())
    field = headers.index("Field")
    row = [table.item(r, field).text() for r in range(table.rowCount())].index("helix_angle")
    info = ToolDesign.field_info("helix_angle")
    assert table.item(row, headers.index("Symbol")).text() == info.symbol
    assert table.item(row, headers.index("Unit")).text() == "°"
    assert f"{info.minimum:g} .. {info.maximum:g}" == table.item(row, headers.index("Range")).text()
    ref.close()


def test_about_shows_name_version_and_thesis(window):
    from endmill_gui import __version__

    box = dialogs.about(window)
    assert box.isVisible()
    assert __version__ in box.text()
    assert "Du" in box.text()
    box.close()


def test_shortcuts_are_unique_and_listed(window):
    rows = dialogs.shortcut_rows(window.menuBar())
    keys = [key for _menu_name, _text, key in rows]
    assert len(keys) == len(set(keys)), "two actions share a shortcut"
    listed = {(m.split(" › ")[0], text) for m, text, _ in rows}
    for needed in [("Export", "Viewport screenshot"), ("File", "Save"), ("Edit", "Undo"),
                   ("Edit", "Reset field"), ("Help", "Parameter reference")]:  # fmt: skip
        assert needed in listed
    box = dialogs.ShortcutList(window.menuBar(), window)
    assert box.table.rowCount() == len(rows)


def test_recent_files_newest_first_and_reopen(window, tmp_path, settle):
    w = window
    w.controller.set_field("flutes", 3)
    assert w.save_path(tmp_path / "three")
    w.controller.set_field("flutes", 5)
    assert w.save_path(tmp_path / "five")
    recent = w.actions.recent_menu.actions()
    assert [a.text() for a in recent[:2]] == ["five.endmill.json", "three.endmill.json"]
    recent[1].trigger()
    assert w.controller.design.flutes == 3
    assert w.path.name == "three.endmill.json"
    assert w.actions.recent_menu.actions()[0].text() == "three.endmill.json"


@pytest.mark.parametrize(
    ("answer", "kept"), [(Button.Cancel, True), (Button.Discard, False), (Button.Save, False)]
)
def test_unsaved_changes_prompt_on_new(window, monkeypatch, tmp_path, answer, kept):
    w = window
    monkeypatch.setattr(MainWindow, "confirm_discard", ASK)
    asked = []
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: asked.append(a) or answer)
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(tmp_path / "s"), ""))
    w.controller.set_field("helix_angle", 41.0)
    _action(w, "File", "New").trigger()
    assert len(asked) == 1
    assert (w.controller.design.helix_angle == 41.0) is kept
    assert (tmp_path / "s.endmill.json").exists() is (answer == Button.Save)
    if answer == Button.Save:
        saved = Document.load(tmp_path / "s.endmill.json")  # design file version 2
        assert saved.design.helix_angle == 41.0
    w.controller.undo_stack.setClean()


def test_no_prompt_when_clean_and_close_cancel_keeps_window(window, monkeypatch):
    w = window
    monkeypatch.setattr(MainWindow, "confirm_discard", ASK)
    asked = []
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: asked.append(a) or Button.Cancel)
    _action(w, "File", "New").trigger()
    assert asked == []  # nothing to lose
    w.controller.set_field("flutes", 6)
    w.close()
    assert len(asked) == 1
    assert w.isVisible()
    assert w.controller.design.flutes == 6
    w.controller.undo_stack.setClean()


def test_reset_field_and_reset_all(window, qtbot):
    w = window
    c = w.controller
    c.set_field("helix_angle", 44.0)
    c.set_field("flutes", 6)
    spin = w.panel.editors["helix_angle"].spin
    spin.setFocus()
    qtbot.waitUntil(lambda: w.focusWidget() is not None)
    w.panel.editors["helix_angle"].spin.lineEdit().setFocus()
    _action(w, "Edit", "Reset field").trigger()
    assert c.design.helix_angle == ToolDesign().helix_angle
    assert c.design.flutes == 6
    assert spin.value() == pytest.approx(ToolDesign().helix_angle)
    _action(w, "Edit", "Reset all fields").trigger()
    assert c.design == ToolDesign()
    c.undo_stack.undo()
    assert c.design.flutes == 6
