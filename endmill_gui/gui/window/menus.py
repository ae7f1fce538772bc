"""Menus, shortcuts and toolbar of the main window."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

from PySide6.QtCore import QEvent, QObject, QSettings, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QApplication, QMenu, QWidget

from ...model import ToolDesign
from ...model.design import presets
from ..files import cad_export, export
from ..files import documents as files
from ..viewport import CAMERA_PRESETS
from . import dialogs
from . import dock_layout as docks

if TYPE_CHECKING:
    from .main_window import MainWindow

REFRAME_KEY = "view/reframe_on_size_change"
_CAMERA_KEYS = {"iso": "0", "front": "1", "side": "3", "top": "7", "tip": "9"}


@dataclass
class WindowActions:
    """The window's actions that other code refers to."""

    window: MainWindow
    recent_menu: QMenu
    undo: QAction
    redo: QAction
    viewport_shot: QAction
    parallel: QAction
    envelope: QAction
    edit: EditState

    def refresh_recent(self) -> None:
        """Rebuild the Open Recent menu from QSettings."""
        self.recent_menu.clear()
        recent = files.recent_files()
        for path in recent:
            action = self.recent_menu.addAction(os.path.basename(path))
            action.setToolTip(path)
            action.triggered.connect(lambda _c=False, p=path: self._open_recent(p))
        self.recent_menu.setEnabled(bool(recent))

    def _open_recent(self, path: str) -> None:
        if self.window.confirm_discard():
            self.window.open_path(path)


def _action(menu: QMenu, text: str, slot, shortcut=None, tip: str = "") -> QAction:
    action = menu.addAction(text)
    action.triggered.connect(lambda _checked=False: slot())
    if shortcut is not None:
        action.setShortcut(QKeySequence(shortcut))
    if tip:
        action.setStatusTip(tip)
    return action


def build_menus(w: MainWindow) -> WindowActions:
    """Create File, Edit, View, Presets, Export and Help menus; returns the key actions."""
    bar = w.menuBar()
    c = w.controller
    std = QKeySequence.StandardKey

    m = bar.addMenu("&File")
    _action(m, "&New", w.new, std.New)
    _action(m, "&Open…", w.open_dialog, std.Open)
    recent = m.addMenu("Open &Recent")
    m.addSeparator()
    _action(m, "&Save", w.save, std.Save)
    _action(m, "Save &As…", w.save_as, std.SaveAs)
    m.addSeparator()
    _action(m, "&Quit", w.close, std.Quit)

    m = bar.addMenu("&Edit")
    undo = _action(m, "&Undo", c.undo, std.Undo,
                   "Undo the last step of the design or the cutting conditions, or discard an "
                   "invalid edit")  # fmt: skip
    redo = _action(m, "&Redo", c.redo, None, "Redo the step undone last")
    redo.setShortcuts([QKeySequence(std.Redo), QKeySequence("Ctrl+Y")])
    discard = _action(m, "&Discard invalid edit", c.undo_stack.discard_drafts, "Esc",
                      "Back to the last valid design and cutting conditions")  # fmt: skip
    m.addSeparator()
    reset = _action(m, "Reset &field", lambda: _reset_focused(w), "Ctrl+Shift+R")
    _action(m, "Reset &all fields", c.reset_all, None, "Back to the default design")

    edit = EditState(w, undo, redo, discard, reset)

    m = bar.addMenu("&Presets")
    for name in ToolDesign.preset_names():
        _action(m, presets.title(name), lambda n=name: w.load_preset(n), None,
                f"{name} (endmill --preset {name})")  # fmt: skip

    m = bar.addMenu("&View")
    for dock in w.docks.values():
        m.addAction(dock.toggleViewAction())
    _action(m, "Reset &layout", lambda: default_layout(w), None, "Every dock back in its place")
    m.addSeparator()
    cam = m.addMenu("&Camera")
    for preset in CAMERA_PRESETS:
        _action(cam, preset.capitalize(), lambda p=preset: w.viewport.camera(p),
                f"Ctrl+{_CAMERA_KEYS[preset]}")  # fmt: skip
    _action(cam, "&Reset", lambda: w.viewport.camera("iso"), "R")
    reframe = cam.addAction("Re-&frame on size changes")
    reframe.setCheckable(True)
    reframe.setStatusTip("Frame the tool again when its size changes a lot (same direction)")
    reframe.toggled.connect(lambda on: _set_reframe(w, on))
    reframe.setChecked(QSettings().value(REFRAME_KEY, True, type=bool))
    _set_reframe(w, reframe.isChecked())
    parallel = m.addAction("&Parallel projection")
    parallel.setCheckable(True)
    parallel.setShortcut(QKeySequence("Ctrl+P"))
    parallel.toggled.connect(w.viewport.set_parallel)
    envelope = m.addAction("Show &envelope")
    envelope.setCheckable(True)
    envelope.toggled.connect(lambda on: w.viewport.set_visible("envelope", on))
    edges_action = m.addAction("Show cutting &edges")
    edges_action.setCheckable(True)
    edges_action.setChecked(True)
    edges_action.toggled.connect(lambda on: w.viewport.set_visible("edges", on))
    plane = m.addAction("Show &section plane")
    plane.setCheckable(True)
    plane.setChecked(True)
    plane.toggled.connect(lambda on: w.viewport.set_visible("section", on))

    m = bar.addMenu("E&xport")
    shot = _action(m, "&Viewport screenshot…", lambda: export.viewport_dialog(w), "Ctrl+Shift+C")
    _action(m, "&Window screenshot…", lambda: export.window_dialog(w), "Ctrl+Shift+W")
    _action(m, "&Mesh…", lambda: export.mesh_dialog(w), "Ctrl+Shift+M")
    _action(m, "Cutting &edges…", lambda: export.edges_dialog(w), "Ctrl+Shift+E")
    _action(m, "&Plots…", lambda: export.plots_dialog(w), "Ctrl+Shift+P")
    _action(m, "CAD &solid…", lambda: cad_export.cad_solid_dialog(w), None, "STEP or IGES B-rep")

    m = bar.addMenu("&Help")
    _action(m, "&Parameter reference", w.parameter_reference, "F1")
    _action(m, "&Keyboard shortcuts", lambda: dialogs.ShortcutList(bar, w).show(), "Ctrl+/")
    _action(m, "&About", lambda: dialogs.about(w))

    actions = WindowActions(w, recent, undo, redo, shot, parallel, envelope, edit)
    actions.refresh_recent()
    if QSettings().value("window/state") is None:  # first start: size the docks once shown
        QTimer.singleShot(0, w, lambda: default_layout(w))
    return actions


def default_layout(w: MainWindow) -> None:
    """View > Reset layout: every dock back in its place (`docks.DOCKS`), sized for the window."""
    docks.apply_default_layout(w, w.docks)


def _set_reframe(w: MainWindow, on: bool) -> None:
    """View > Camera > Re-frame on size changes: the viewport's `auto_frame`, persisted."""
    w.viewport.auto_frame = on
    QSettings().setValue(REFRAME_KEY, on)


def _focused_field(w: MainWindow) -> str | None:
    """The field whose editor has the keyboard focus, ``None`` if none has."""
    focus = w.focusWidget()
    for name, editor in w.panel.editors.items():
        if focus is not None and editor.isAncestorOf(focus):
            return name
    return None


def _reset_focused(w: MainWindow) -> None:
    name = _focused_field(w)
    if name is None:
        w.statusBar().showMessage("Click into a field's editor first, then Reset field", 5000)
        return
    target = w.controller.reset_target(name)
    w.panel.reset_field(name)
    w.statusBar().showMessage(f"{ToolDesign.field_info(name).label} reset to its {target}", 5000)


class EditState(QObject):
    """Keeps the Edit menu's Undo, Redo, Discard and Reset field saying what they will do.

    Undo and Redo name the step of the window's one history they walk (the design's or the
    cutting conditions', e.g. "Undo Radial depth of cut"), Undo an invalid draft it discards.
    It is also an application event filter, so that the window's Undo and Esc win over any
    widget's own use of the keys: a spin box's line edit claims Ctrl+Z (its text undo) and a
    combo box Esc; while the focus is anywhere in the window, floating docks included, the
    actions' shortcuts fire instead.
    """

    def __init__(
        self, w: MainWindow, undo: QAction, redo: QAction, discard: QAction, reset: QAction
    ):
        super().__init__(w)
        self._window, self._undo, self._redo = w, undo, redo
        self._discard, self._reset = discard, reset
        history = w.controller.undo_stack
        for signal in (history.indexChanged, history.draftsChanged):
            signal.connect(self.refresh)
        for menu in reset.associatedObjects():
            menu.aboutToShow.connect(self.refresh)
        self.refresh()
        QApplication.instance().installEventFilter(self)  # Qt drops it with this object

    def detach(self) -> None:
        """Stop following the undo stack and filtering the application's events.

        The window closes: its stack may go first, the window itself may live on.
        """
        QApplication.instance().removeEventFilter(self)
        history = self._window.controller.undo_stack
        history.indexChanged.disconnect(self.refresh)
        history.draftsChanged.disconnect(self.refresh)

    def refresh(self, *_args) -> None:
        """Texts and enabled states of the actions for the current drafts and focus."""
        c = self._window.controller
        history = c.undo_stack
        self._undo.setText(f"&Undo {c.undo_text()}".rstrip())
        self._undo.setEnabled(c.can_undo())
        self._redo.setText(f"&Redo {history.redoText()}".rstrip())
        self._redo.setEnabled(history.canRedo())
        self._discard.setEnabled(history.drafted() is not None)
        name = _focused_field(self._window)
        target = c.reset_target(name) if name is not None else "default"
        self._reset.setText(f"Reset &field to its {target}")
        self._reset.setStatusTip(f"Set the field whose editor has the focus to its {target}")

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 -- Qt's name
        """Refuse a ShortcutOverride for Undo's, Redo's and Discard's keys: their shortcuts fire."""
        if event.type() != QEvent.Type.ShortcutOverride or not isinstance(watched, QWidget):
            return False
        pressed = QKeySequence(event.keyCombination())
        if not any(
            a.isEnabled() and pressed.matches(k) == QKeySequence.SequenceMatch.ExactMatch
            for a in (self._undo, self._redo, self._discard)
            for k in a.shortcuts()
        ):
            return False
        widget = watched
        while widget is not None and widget is not self._window:
            widget = widget.parentWidget()
        if widget is None:
            return False
        event.ignore()
        return True
