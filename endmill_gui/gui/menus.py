"""Menus, shortcuts and toolbar of the main window."""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QFileDialog, QMenu

from ..model import ToolDesign
from . import dialogs, export, files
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
    shot = _action(m, "&Viewport screenshot…", lambda: export.viewport_dialog(w), "Ctrl+Shift+S")
    _action(m, "&Window screenshot…", lambda: _save_image(w, "Window screenshot", w.export_window),
            "Ctrl+Shift+W")  # fmt: skip
    _action(m, "&Mesh…", lambda: export.mesh_dialog(w), "Ctrl+Shift+M")
    _action(m, "Cutting &edges…", lambda: export.edges_dialog(w), "Ctrl+Shift+E")
    _action(m, "&Plots…", lambda: export.plots_dialog(w), "Ctrl+Shift+P")

    m = bar.addMenu("&Help")
    _action(m, "&Parameter reference", w.parameter_reference, "F1")
    _action(m, "&About", lambda: dialogs.about(w))

    actions = WindowActions(w, recent, undo, redo, shot, parallel, envelope)
    actions.refresh_recent()
    return actions


def _reset_focused(w: MainWindow) -> None:
    focus = w.focusWidget()
    for name, editor in w.panel.editors.items():
        if focus is not None and editor.isAncestorOf(focus):
            w.controller.reset_field(name)
            return
    w.statusBar().showMessage("Click into a field's editor first, then Reset field", 5000)


def _save_image(w: MainWindow, title: str, save) -> None:
    start = os.path.join(files.last_folder(), "window.png")
    path, _ = QFileDialog.getSaveFileName(w, title, start, "PNG (*.png);;JPEG (*.jpg *.jpeg)")
    if path:
        save(path)
