"""Export ▸ CAD solid… on the real window: worker thread, progress, cancel, the file read back."""

import os

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFileDialog, QPushButton

from endmill_gui.cad import body, exchange
from endmill_gui.gui import cad_export
from endmill_gui.model import ToolDesign

pytestmark = pytest.mark.gui


def _trigger(w, monkeypatch, path):
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(path), ""))
    started = []
    real = cad_export.CadExport
    monkeypatch.setattr(cad_export, "CadExport", lambda *a: started.append(real(*a)) or started[-1])
    menu = next(a.menu() for a in w.menuBar().actions() if a.text() == "E&xport")
    action = next(a for a in menu.actions() if a.text() == "CAD &solid…")
    action.trigger()
    assert len(started) == 1
    return started[0]


def test_cad_solid_export_runs_on_a_worker_while_the_window_edits(window, qtbot, tmp_path,
                                                                  monkeypatch):  # fmt: skip
    w = window
    path = tmp_path / "tool.step"
    snapshot = w.controller.design
    seen = []  # every progress step the dialog gets, recorded from its first
    progress = cad_export.CadExport._progress
    monkeypatch.setattr(
        cad_export.CadExport,
        "_progress",
        lambda job, step: (seen.append(step[0]), progress(job, step)),
    )
    job = _trigger(w, monkeypatch, path)
    assert not path.exists()  # the menu returned at once, long before the solid is built
    assert job.dialog.isVisible()
    assert job.dialog.windowModality() == Qt.WindowModality.NonModal
    # the window stays live: a typed value changes the design while the solid is built (OCC
    # holds the GIL within each of its calls, so an edit can wait for the current step)
    w.panel.editors["flutes"].spin.stepUp()  # as its up arrow does
    assert w.controller.design.flutes == snapshot.flutes + 1
    qtbot.waitUntil(lambda: job.result is not None, timeout=60000)
    assert job.result == "saved"
    assert seen == sorted(seen)
    assert seen[-1] >= 0.9
    assert str(path) in w.statusBar().currentMessage()
    shape, names = exchange.read_step(path)
    body.check(shape)
    # the file holds the design as it was when the export started (4 flutes), not the edit
    assert names.count("rake face 1") == 1
    assert sum(n.startswith("rake face") for n in names) == snapshot.flutes
    assert body.volume(shape) == pytest.approx(body.tool_solid(snapshot).volume, rel=1e-6)
    qtbot.waitUntil(lambda: job not in cad_export._RUNNING)


def _folder(tmp_path):
    """An empty folder for the export (``tmp_path`` also holds the test's settings)."""
    folder = tmp_path / "export"
    folder.mkdir()
    return folder


def test_cancel_stops_the_export_and_writes_nothing(window, qtbot, tmp_path, monkeypatch):
    w = window
    folder = _folder(tmp_path)
    job = _trigger(w, monkeypatch, folder / "tool.igs")
    button = job.dialog.findChild(QPushButton)
    assert button.text() == "Cancel"
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: job.result is not None, timeout=60000)
    assert job.result == "cancelled"
    assert os.listdir(folder) == []
    assert "cancelled" in w.statusBar().currentMessage()


def test_a_bad_suffix_is_reported_and_writes_nothing(window, qtbot, tmp_path, monkeypatch):
    w = window
    folder = _folder(tmp_path)
    job = _trigger(w, monkeypatch, folder / "tool.stl")
    qtbot.waitUntil(lambda: job.result is not None, timeout=20000)
    assert job.result == "failed"
    assert "must end in" in w.statusBar().currentMessage()
    assert os.listdir(folder) == []
    assert ToolDesign() == w.controller.design
