"""Menus, shortcuts and toolbar of the main window."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

from PySide6.QtCore import QSettings, Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QMenu

from ..model import ToolDesign
from . import cad_export, dialogs, export, files
from .viewport import CAMERA_PRESETS

if TYPE_CHECKING:
    from .main_window import MainWindow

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
    undo = c.undo_stack.createUndoAction(w, "&Undo")
    undo.setShortcut(QKeySequence(std.Undo))
    redo = c.undo_stack.createRedoAction(w, "&Redo")
    redo.setShortcuts([QKeySequence(std.Redo), QKeySequence("Ctrl+Y")])
    m.addAction(undo)
    m.addAction(redo)
    m.addSeparator()
    _action(m, "Reset &field", lambda: _reset_focused(w), "Ctrl+Shift+R",
            "Reset the field whose editor has the focus to its default")  # fmt: skip
    _action(m, "Reset &all fields", c.reset_all, None, "Back to the default design")

    m = bar.addMenu("&Presets")
    for name in ToolDesign.preset_names():
        _action(m, name, lambda n=name: w.load_preset(n))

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

    actions = WindowActions(w, recent, undo, redo, shot, parallel, envelope)
    actions.refresh_recent()
    if QSettings().value("window/state") is None:  # first start: size the docks once shown
        QTimer.singleShot(0, w, lambda: default_layout(w))
    return actions


def default_layout(w: MainWindow) -> None:
    """Dock layout a designer starts from: every dock shown, the viewport the largest.

    Parameters on the left; section over inertia along z on the right; the versus plot and
    the edge-spline table below the viewport. Sizes follow the window size.
    """
    area = Qt.DockWidgetArea
    places = {
        "parameters": area.LeftDockWidgetArea,
        "section": area.RightDockWidgetArea,
        "along_z": area.RightDockWidgetArea,
        "versus": area.BottomDockWidgetArea,
        "spline": area.BottomDockWidgetArea,
    }
    docks = w.docks
    for key, place in places.items():
        docks[key].setFloating(False)
        w.addDockWidget(place, docks[key])
        docks[key].show()
    w.splitDockWidget(docks["section"], docks["along_z"], Qt.Orientation.Vertical)
    w.splitDockWidget(docks["versus"], docks["spline"], Qt.Orientation.Horizontal)
    w.setCorner(Qt.Corner.BottomRightCorner, area.RightDockWidgetArea)
    w.setCorner(Qt.Corner.BottomLeftCorner, area.LeftDockWidgetArea)
    width, height = max(w.width(), 1200), max(w.height(), 800)
    side, right = (340 if width >= 1500 else 320), int(0.3 * width)
    middle = width - side - right
    horizontal = Qt.Orientation.Horizontal
    w.resizeDocks([docks["parameters"], docks["section"]], [side, right], horizontal)
    w.resizeDocks(
        [docks["versus"], docks["spline"]], [middle // 2, middle - middle // 2], horizontal
    )
    w.resizeDocks([docks["versus"]], [int(0.36 * height)], Qt.Orientation.Vertical)
    w.resizeDocks(
        [docks["section"], docks["along_z"]],
        [int(0.52 * height), int(0.48 * height)],
        Qt.Orientation.Vertical,
    )


def _reset_focused(w: MainWindow) -> None:
    focus = w.focusWidget()
    for name, editor in w.panel.editors.items():
        if focus is not None and editor.isAncestorOf(focus):
            w.controller.reset_field(name)
            return
    w.statusBar().showMessage("Click into a field's editor first, then Reset field", 5000)
