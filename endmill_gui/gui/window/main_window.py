"""The designer's window: parameter panel (left), 3D viewport (centre), plot docks, menus."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import pyqtgraph as pg
from PySide6.QtCore import QSettings, Qt, QTimer, Signal
from PySide6.QtGui import QCloseEvent, QGuiApplication
from PySide6.QtWidgets import (
    QDockWidget,
    QFileDialog,
    QLabel,
    QMainWindow,
    QMessageBox,
    QVBoxLayout,
    QWidget,
)

from ...mechanics import Operation
from ...mechanics.document import Document
from ...model import DesignError, ToolDesign
from ...model.design import presets
from .. import jobs
from ..docks import cutting_dock
from ..editing.controller import DesignController
from ..files import documents as files
from ..files import export
from ..panels.parameter_panel import ParameterPanel
from ..plots import AlongZPlot, SectionView, SplinePanel, VersusPlot
from ..plots import style as plot_style
from ..rebuild import Frame, Rebuilder
from ..viewport import Viewport
from . import dialogs
from . import dock_layout as docks
from .busy import BusyIndicator
from .status_text import StatusText

APP_NAME = "EndMill Studio"
_log = logging.getLogger(__name__)
_BANNER_STYLE = (
    "QLabel { background: #fdecea; color: #8b1a1a; border: 1px solid #d32f2f;"
    " border-radius: 4px; padding: 6px 10px; font-weight: bold; }"
)


DEFAULT_SIZE = (1600, 1000)  # pixels, on a screen with room for it (`fit_to_screen`)
PLOTS_AFTER_MS = 1  # the plots follow the viewport's frame a turn of the event loop later


def opening_section_z(d: ToolDesign) -> float:
    """The height (mm) of the section a window opens on: mid-flute."""
    return 0.5 * (d.tip_z + d.flute_end)


class MainWindow(QMainWindow):
    """Main window; ``frameApplied(Frame)`` after every frame reached the views."""

    frameApplied = Signal(object)

    def __init__(self, design: ToolDesign | None = None, parent: QWidget | None = None):
        super().__init__(parent)
        plot_style.configure()
        self.setWindowTitle(APP_NAME)
        self.controller = DesignController(design)
        self.rebuilder = Rebuilder(self)
        self.path: Path | None = None
        self.frame: Frame | None = None
        self._closed = False
        self._fitted = False  # to the screen, once shown (`showEvent`)
        d = self.controller.design
        self.section_z = opening_section_z(d)

        # --- central: error banner over the viewport ---------------------------------------
        central = QWidget()
        column = QVBoxLayout(central)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(0)
        self.banner = QLabel()
        self.banner.setWordWrap(True)
        self.banner.setStyleSheet(_BANNER_STYLE)
        self.banner.hide()
        column.addWidget(self.banner)
        self.viewport = Viewport()
        column.addWidget(self.viewport, 1)
        self.setCentralWidget(central)

        # --- docks ----------------------------------------------------------------------
        self.panel = ParameterPanel(self.controller)
        self.section_view = SectionView(self.controller)
        self.along_z = AlongZPlot()
        self.versus = VersusPlot()
        self.spline = SplinePanel()
        self.cutting = cutting_dock.install(self)  # before the docks: one of them holds it
        self.docks: dict[str, QDockWidget] = docks.create_docks(self)
        self.cutting.follow_sight()
        self.rebuilder.wants = lambda: (docks.on_screen(self.versus), docks.on_screen(self.spline))
        for view in (self.versus, self.spline):
            docks.when_shown(view, self._studies_shown)

        # --- status bar -----------------------------------------------------------------
        self.rebuild_label = StatusText()  # a new text each frame: repaints only itself
        self.busy = BusyIndicator()
        self.statusBar().addPermanentWidget(self.busy)
        self.statusBar().addPermanentWidget(self.rebuild_label)

        # --- wiring ---------------------------------------------------------------------
        c = self.controller
        c.designChanged.connect(self._design_changed)
        c.dragFinished.connect(lambda: self.request("full"))
        c.designRejected.connect(self._rejected)
        c.draftCleared.connect(self.banner.hide)
        c.undo_stack.cleanChanged.connect(lambda _clean: self._update_title())
        self.rebuilder.frameReady.connect(self._apply_frame)
        self.frameApplied.connect(self._start_lanes)
        self._plots_frame: Frame | None = None  # drawn in the viewport, the plots to follow
        self._plots_timer = QTimer(self, singleShot=True, interval=PLOTS_AFTER_MS)
        self._plots_timer.timeout.connect(self._plots_due)
        self.rebuilder.rebuildFailed.connect(self._rebuild_failed)
        self.along_z.zMoved.connect(lambda z: self.set_section_z(z, "preview"))
        self.along_z.zReleased.connect(lambda z: self.set_section_z(z, "full"))
        self.versus.fieldChosen.connect(lambda _name: self.request("full"))
        self.section_view.dragRefused.connect(lambda msg: self.statusBar().showMessage(msg, 15000))

        from .menus import build_menus

        self.actions = build_menus(self)
        self._restore_layout()
        self._update_title()
        self.request("full")

    # --- layout -------------------------------------------------------------------------
    def _restore_layout(self) -> None:
        settings = QSettings()
        geometry = settings.value("window/geometry")
        if geometry is None or not self.restoreGeometry(geometry):
            self.resize(*DEFAULT_SIZE)
        self.fit_to_screen()
        state = settings.value("window/state")
        if state is not None:
            self.restoreState(state)

    def fit_to_screen(self) -> bool:
        """Keep the window, its frame included, within its screen's available geometry.

        Larger than that (the default size on a small screen, a geometry saved on a larger
        one) it shrinks to it; partly off it, it moves onto it. Returns whether it shrank.
        """
        screen = self.screen() or QGuiApplication.primaryScreen()
        if screen is None:
            return False
        room = screen.availableGeometry()
        frame = self.frameGeometry()
        margins = frame.size() - self.geometry().size()  # the window manager's frame
        size = self.size().boundedTo(room.size() - margins)
        shrunk = size != self.size()
        if shrunk:
            self.resize(size)
        frame = self.frameGeometry()
        x = min(max(frame.left(), room.left()), room.right() + 1 - frame.width())
        y = min(max(frame.top(), room.top()), room.bottom() + 1 - frame.height())
        if (x, y) != (frame.left(), frame.top()):
            self.move(x, y)
        return shrunk

    def showEvent(self, event) -> None:  # noqa: N802 -- Qt's name
        """Shown the first time: its frame is known now, fit the window to the screen again."""
        super().showEvent(event)
        if not self._fitted:
            self._fitted = True
            QTimer.singleShot(0, self, self._fit_shown)

    def _fit_shown(self) -> None:
        """`fit_to_screen`; shrunk on a first start, the default layout again for the size."""
        if self.fit_to_screen() and QSettings().value("window/state") is None:
            docks.apply_default_layout(self, self.docks)

    def save_layout(self) -> None:
        """Persist window geometry and dock layout in QSettings."""
        settings = QSettings()
        settings.setValue("window/geometry", self.saveGeometry())
        settings.setValue("window/state", self.saveState())

    def _update_title(self) -> None:
        name = self.path.name if self.path is not None else "untitled"
        dirty = "" if self.controller.undo_stack.isClean() else " *"
        self.setWindowTitle(f"{name}{dirty} — {APP_NAME}")

    # --- regeneration -------------------------------------------------------------------
    def request(self, quality: str | None = None) -> None:
        """Ask for a frame of the current design (preview while dragging, else full)."""
        if quality is None:
            quality = "preview" if self.controller.dragging else "full"
        d = self.controller.design
        self.busy.start("Rebuilding…")
        self.rebuilder.request(d, quality, self.section_z, self.versus.sweep(d))

    def _studies_shown(self) -> None:
        """A study's dock came on screen: its study of the current design, unless dragging."""
        d = self.controller.design
        if not self.controller.dragging and self.rebuilder.request_studies(d, self.versus.sweep(d)):
            self.busy.start("Rebuilding…")

    def _rebuild_failed(self, error: Exception) -> None:
        """Say in the status bar that a rebuild failed; log it with its traceback."""
        if not self.rebuilder.busy:
            self.busy.stop()
        _log.error("rebuild failed", exc_info=error)
        self.statusBar().showMessage(f"Rebuild failed: {type(error).__name__}: {error}", 10000)

    def _design_changed(self, d: ToolDesign) -> None:
        self.banner.hide()
        self.section_z = min(max(self.section_z, d.tip_z), d.shank_end)
        self.request()

    def set_section_z(self, z: float, quality: str = "full") -> None:
        """Move the section plane to height ``z`` (mm), clipped to the tool."""
        d = self.controller.design
        self.section_z = min(max(float(z), d.tip_z), d.shank_end)
        self.request(quality)

    def _apply_frame(self, frame: Frame) -> None:
        """Draw ``frame`` in the viewport now, in the plots `PLOTS_AFTER_MS` later.

        Two turns of the event loop instead of one keep each UI-thread block short during a
        drag: in between, the loop delivers input and timers (a queued signal or a zero timer
        ran in the same pass, one long block).
        Of frames arriving meanwhile the plots draw the latest. A full frame's second delivery
        only adds its studies (versus plot, spline fits): they are shown at once, after any
        plots still to come, so the window is up to date when the rebuilder is no longer busy.
        """
        shown = self.viewport.frame
        if shown is not None and frame.scene is shown.scene:
            self._plots_due()
            self._apply_plots(frame)
            return
        self.viewport.show_frame(frame)
        self._plots_frame = frame
        if not self._plots_timer.isActive():
            self._plots_timer.start()

    def _plots_due(self) -> None:
        """The plots of the last frame the viewport drew, if they are still to come."""
        frame, self._plots_frame = self._plots_frame, None
        if frame is not None:
            self._apply_plots(frame)

    def _start_lanes(self, _frame: Frame) -> None:
        """The first frame is in the views: every worker process starts now (`jobs.start`).

        Until then only the frame lanes run (`jobs.FRAME_LANES`), or those a job needed.
        """
        self.frameApplied.disconnect(self._start_lanes)
        jobs.start()

    def _apply_plots(self, frame: Frame) -> None:
        if self._closed:
            return
        studies_only = self.frame is not None and frame.scene is self.frame.scene
        self.frame = frame
        smooth = frame.quality == "full"  # previews: no antialiasing, no label placement
        for plot in (self.section_view.plot, self.along_z.plot, self.versus.plot):
            plot.set_antialias(smooth)
        if not studies_only:
            self.section_view.show_frame(frame)
        if smooth:  # previews keep the last full frame's curves along z and studies
            if not studies_only:
                self.along_z.show_frame(frame)
            self.versus.show_frame(frame)
            self.spline.show_frame(frame)
        self.rebuild_label.setText(
            f"{frame.quality} rebuild {1000 * frame.seconds:.0f} ms · "
            f"{len(frame.body.points)} points · {len(frame.body.triangles)} triangles"
        )
        if not self.rebuilder.busy:
            self.busy.stop()
        self.frameApplied.emit(frame)

    def _rejected(self, error: DesignError) -> None:
        self.banner.setText(
            f"⚠ This change does not give a valid tool: {error}. The window keeps showing the"
            " last valid design; Esc or Ctrl+Z goes back to it."
        )
        self.banner.show()

    # --- files --------------------------------------------------------------------------
    def confirm_discard(self) -> bool:
        """Ask whether unsaved changes may be discarded (``True`` when there are none)."""
        if self.controller.undo_stack.isClean():
            return True
        answer = QMessageBox.question(
            self, APP_NAME, "The design has unsaved changes. Save them first?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel,
        )  # fmt: skip
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def new(self) -> None:
        """Start a new default design."""
        if not self.confirm_discard():
            return
        self.path = None
        self.controller.load(ToolDesign())
        self.cutting.controller.load(Operation())
        self._update_title()

    def open_path(self, path: str | os.PathLike) -> bool:
        """Open a design file; a damaged file is reported and the current design stays."""
        try:
            doc = files.load_document(path)
        except DesignError as exc:
            self.report(f"Cannot open {os.fspath(path)}", str(exc))
            return False
        self.path = Path(path)
        self.controller.load(doc.design)
        self.cutting.controller.load(doc.operation)
        files.remember(path)
        self.actions.refresh_recent()
        self._update_title()
        return True

    def open_dialog(self) -> None:
        """File > Open."""
        if not self.confirm_discard():
            return
        path, _ = QFileDialog.getOpenFileName(
            self, "Open design", files.last_folder(), files.FILE_FILTER
        )
        if path:
            self.open_path(path)

    def save_path(self, path: str | os.PathLike) -> bool:
        """Save the current design to ``path`` (atomic write)."""
        try:
            doc = Document(self.controller.design, self.cutting.controller.operation)
            written = files.save_document(doc, path)
        except (OSError, DesignError) as exc:
            self.report("Cannot save the design", str(exc))
            return False
        self.path = written
        self.controller.undo_stack.setClean()
        files.remember(written)
        self.actions.refresh_recent()
        self._update_title()
        self.statusBar().showMessage(f"Saved {written}", 5000)
        return True

    def save(self) -> bool:
        """File > Save (Save As when the design has no file yet)."""
        return self.save_path(self.path) if self.path is not None else self.save_as()

    def save_as(self) -> bool:
        """File > Save As."""
        start = os.fspath(Path(files.last_folder()) / f"design{files.SUFFIX}")
        path, _ = QFileDialog.getSaveFileName(self, "Save design", start, files.FILE_FILTER)
        return self.save_path(path) if path else False

    def load_preset(self, name: str) -> None:
        """Presets menu: replace the design by a preset (one undo step)."""
        self.controller.replace(ToolDesign.preset(name), f"Preset {presets.title(name)}")

    def report(self, title: str, message: str) -> None:
        """Show a non-blocking warning box and the message in the status bar."""
        self.statusBar().showMessage(f"{title}: {message}", 15000)
        box = QMessageBox(QMessageBox.Icon.Warning, title, message, parent=self)
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        box.open()
        self.last_report = box

    # --- exports ------------------------------------------------------------------------
    def export_viewport(self, path, scale: int = 1, transparent: bool = False) -> Path:
        """Save the viewport image (PNG/JPEG) at ``scale`` x its size (`export.save_viewport`)."""
        return export.save_viewport(self, path, scale, transparent)

    def export_window(self, path) -> Path:
        """Save an image of the whole window (the viewport composited in)."""
        files.set_last_folder(path)
        return export.save_image(export.window_image(self), path)

    # --- closing ------------------------------------------------------------------------
    def closeEvent(self, event: QCloseEvent) -> None:
        """Ask about unsaved changes, persist the layout, stop the worker, close VTK."""
        if self._closed:
            event.accept()
            return
        if not self.confirm_discard():
            event.ignore()
            return
        self.save_layout()
        self.rebuilder.frameReady.disconnect(self._apply_frame)
        self._plots_timer.stop()
        self.controller.undo_stack.cleanChanged.disconnect()
        self.actions.edit.detach()
        self.rebuilder.shutdown()
        for view in self.findChildren(pg.GraphicsView):  # a plot's Export… is a window of its own
            if view.scene().exportDialog is not None:
                view.scene().exportDialog.close()
        self.cutting.shutdown()
        self.viewport.close()
        for plot in (self.section_view, self.along_z, self.versus):
            plot.plot.close()  # pyqtgraph items go before Python's teardown reaches them
        self._closed = True
        event.accept()

    def parameter_reference(self) -> None:
        """Help > Parameter reference."""
        dialogs.ParameterReference(self).show()

    def about(self) -> None:
        """Help > About."""
        dialogs.about(self)
