"""Export dialogs and writers: viewport and window images, mesh, edges, plots and their data.

Every file is written atomically (a temporary file renamed into place), so an interrupted
export never leaves half a file.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QBuffer, QByteArray, QIODevice
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QFormLayout,
    QSpinBox,
)

from ..model.files import atomic_write_bytes, atomic_write_text
from . import files

if TYPE_CHECKING:
    from .main_window import MainWindow

IMAGE_FILTER = "PNG image (*.png);;JPEG image (*.jpg *.jpeg)"


def image_from_array(img: np.ndarray) -> QImage:
    """A deep-copied QImage of an (H, W, 3 or 4) uint8 array."""
    img = np.ascontiguousarray(img, dtype=np.uint8)
    h, w, channels = img.shape
    fmt = QImage.Format.Format_RGBA8888 if channels == 4 else QImage.Format.Format_RGB888
    return QImage(img.data, w, h, channels * w, fmt).copy()


def save_image(image: QImage, path: str | os.PathLike) -> Path:
    """Write ``image`` as PNG or JPEG (by suffix) atomically; returns the path."""
    path = Path(path)
    fmt = "JPG" if path.suffix.lower() in (".jpg", ".jpeg") else "PNG"
    if fmt == "JPG" and image.hasAlphaChannel():
        image = image.convertToFormat(QImage.Format.Format_RGB888)
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    if not image.save(buffer, fmt, 95):
        raise OSError(f"could not encode {path.name} as {fmt}")
    buffer.close()
    return atomic_write_bytes(path, bytes(data))


def window_image(w: MainWindow) -> QImage:
    """The whole window as an image, with the VTK viewport painted in (grab misses GL)."""
    image = w.grab().toImage()
    view = w.viewport.plotter.interactor
    shot = image_from_array(w.viewport.image())
    corner = view.mapTo(w, view.rect().topLeft())
    ratio = image.devicePixelRatio()
    painter = QPainter(image)
    target = view.rect().translated(corner)
    painter.drawImage(
        target, shot.scaled(int(target.width() * ratio), int(target.height() * ratio))
    )
    painter.end()
    return image


class ScreenshotOptions(QDialog):
    """Scale (x1-x4) and transparent-background options of the viewport screenshot."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Viewport screenshot")
        form = QFormLayout(self)
        self.scale = QSpinBox()
        self.scale.setRange(1, 4)
        self.scale.setPrefix("x")
        form.addRow("Scale", self.scale)
        self.transparent = QCheckBox("Transparent background (PNG)")
        form.addRow(self.transparent)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)


def viewport_dialog(w: MainWindow) -> None:
    """Export > Viewport screenshot: options, then a file name."""
    options = ScreenshotOptions(w)
    if not options.exec():
        return
    start = os.path.join(files.last_folder(), "viewport.png")
    path, _ = QFileDialog.getSaveFileName(w, "Viewport screenshot", start, IMAGE_FILTER)
    if path:
        w.export_viewport(path, options.scale.value(), options.transparent.isChecked())
        w.statusBar().showMessage(f"Saved {path}", 5000)


def _ask(w: MainWindow, title: str, name: str, filters: str) -> str:
    start = os.path.join(files.last_folder(), name)
    path, _ = QFileDialog.getSaveFileName(w, title, start, filters)
    if path:
        files.set_last_folder(path)
    return path


def mesh_dialog(w: MainWindow) -> None:
    """Export > Mesh: STL, PLY, OBJ, VTP or glTF of the full-quality body."""
    from ..render import export as render_export

    filters = "STL (*.stl);;PLY (*.ply);;OBJ (*.obj);;VTK PolyData (*.vtp);;glTF (*.gltf *.glb)"
    path = _ask(w, "Export mesh", "endmill.stl", filters)
    if path:
        render_export.mesh(w.controller.design, path)
        w.statusBar().showMessage(f"Saved {path}", 5000)


def edges_dialog(w: MainWindow) -> None:
    """Export > Cutting edges: CSV or JSON of the edge points."""
    from ..render import export as render_export

    path = _ask(w, "Export cutting edges", "edges.csv", "CSV (*.csv);;JSON (*.json)")
    if path:
        render_export.edges(w.controller.design, path)
        w.statusBar().showMessage(f"Saved {path}", 5000)


PLOTS = {"section": "section_view", "along_z": "along_z", "versus": "versus"}


def save_plot(w: MainWindow, key: str, path: str | os.PathLike) -> Path:
    """Save one plot (``section``, ``along_z``, ``versus``) as PNG/SVG, or its data as CSV."""
    import pyqtgraph.exporters as pgx

    path = Path(path)
    plot_item = getattr(w, PLOTS[key]).plot.getPlotItem()
    suffix = path.suffix.lower()
    if suffix == ".csv":
        rows = []
        for curve in plot_item.listDataItems():
            x, y = curve.getData()
            if x is None or not curve.isVisible():
                continue
            name = curve.name() or "curve"
            rows += [f"{name},{a!r},{b!r}" for a, b in zip(x, y, strict=True)]
        return atomic_write_text(path, "series,x,y\n" + "\n".join(rows) + "\n")
    exporter = pgx.SVGExporter(plot_item) if suffix == ".svg" else pgx.ImageExporter(plot_item)
    if suffix == ".svg":
        return atomic_write_text(path, exporter.export(toBytes=True).decode("utf-8"))
    exporter.parameters()["width"] = 1600
    return save_image(exporter.export(toBytes=True), path)


def plots_dialog(w: MainWindow) -> None:
    """Export > Plots: one plot as PNG/SVG or its data as CSV."""
    dialog = QDialog(w)
    dialog.setWindowTitle("Export plot")
    form = QFormLayout(dialog)
    which = QComboBox()
    for key, label in (("section", "Section"), ("along_z", "Inertia along z"),
                       ("versus", "Inertia versus a parameter")):  # fmt: skip
        which.addItem(label, key)
    form.addRow("Plot", which)
    buttons = QDialogButtonBox(
        QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
    )
    buttons.accepted.connect(dialog.accept)
    buttons.rejected.connect(dialog.reject)
    form.addRow(buttons)
    if not dialog.exec():
        return
    key = which.currentData()
    path = _ask(w, "Export plot", f"{key}.png", "PNG (*.png);;SVG (*.svg);;CSV data (*.csv)")
    if path:
        save_plot(w, key, path)
        w.statusBar().showMessage(f"Saved {path}", 5000)
