"""The "Cutting" dock: cutting conditions beside the forces, deflection and stress they cause.

`CuttingDock` holds the `OperationController` (on the window's undo stack), the
`OperationPanel` and the `CuttingPlot`. It analyses every full frame's design with the
current conditions off the UI thread (superqt ``thread_worker``): first everything but
torsion (tens of ms), then, with a busy bar, the finite-element torsion constant of the
section, which is cached per section shape. A newer request makes an older worker stop at
its next step; results of stale requests are dropped.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QScrollArea, QSplitter, QWidget
from superqt.utils import WorkerBase, thread_worker

from ..mechanics import Operation, analyse
from ..mechanics.analysis import with_torsion
from ..model import DesignError, ToolDesign
from .operation_controller import OperationController
from .operation_panel import OperationPanel
from .plots.cutting import CuttingPlot


@thread_worker(start_thread=False, ignore_errors=True)  # errors go to `_failed`
def _analysis_steps(d: ToolDesign, op: Operation):
    """Yield the analysis without torsion, then return it with torsion."""
    fast = analyse(d, op, torsion=False)
    yield fast
    return with_torsion(d, op, fast)


class CuttingDock(QSplitter):
    """Conditions panel (left) and plots (right); ``analysed(CutAnalysis)`` after each step."""

    analysed = Signal(object)

    def __init__(self, controller: OperationController, parent: QWidget | None = None):
        super().__init__(Qt.Orientation.Horizontal, parent)
        self.controller = controller
        self.panel = OperationPanel(controller)
        scroll = QScrollArea()
        scroll.setWidgetResizable(True)
        scroll.setWidget(self.panel)
        scroll.setMinimumWidth(140)
        self.plot = CuttingPlot()
        self.addWidget(scroll)
        self.addWidget(self.plot)
        self.setStretchFactor(1, 1)
        self.setSizes([160, 10_000])  # the plots take what the panel leaves
        self._design: ToolDesign | None = None
        self._asked: tuple | None = None
        self._serial = 0
        self._worker = None
        self.busy = False
        self.shown: tuple | None = None  # (design, operation) of the analysis on screen
        controller.operationChanged.connect(lambda _op: self.request())

    def request(self, d: ToolDesign | None = None) -> None:
        """Analyse ``d`` (default: the last design asked for) with the current conditions."""
        if d is not None:
            self._design = d
        if self._design is None:
            return
        job = (self._design, self.controller.operation)
        if job == self._asked:
            return
        self._asked = job
        if self._worker is not None:
            self._worker.quit()
        self._serial += 1
        serial = self._serial
        worker = _analysis_steps(*job)
        worker.yielded.connect(lambda a: self._show(a, job, serial, final=False))
        worker.returned.connect(lambda a: self._show(a, job, serial, final=True))
        worker.errored.connect(lambda exc: self._failed(exc, serial))
        self._worker = worker
        self.busy = True
        worker.start()

    def _show(self, a, job: tuple, serial: int, final: bool) -> None:
        if serial != self._serial:
            return
        self.shown = job
        self.plot.show_analysis(a)
        self.plot.set_busy(not final)
        self.busy = not final
        self.analysed.emit(a)

    def _failed(self, exc: Exception, serial: int) -> None:
        if serial != self._serial:
            return
        self.busy = False
        self.plot.set_busy(False)
        message = str(exc) if isinstance(exc, DesignError) else f"{type(exc).__name__}: {exc}"
        self.plot.show_error(message)

    def shutdown(self) -> None:
        """Stop the analysis and wait for the workers (window closing); later results drop."""
        self._serial += 1
        self._asked = None
        if self._worker is not None:
            self._worker.quit()
        WorkerBase.await_workers()
        self.plot.close()


def install(window) -> CuttingDock:
    """Add the Cutting dock to ``window`` (tabified with the versus plot) and wire it.

    Its controller pushes onto the design controller's undo stack; every full frame of the
    current design is analysed.
    """
    design = window.controller
    controller = OperationController(design.undo_stack, lambda: design.design, parent=window)
    dock = CuttingDock(controller)
    window._dock("cutting", "Cutting", dock, Qt.DockWidgetArea.BottomDockWidgetArea)
    window.tabifyDockWidget(window.docks["versus"], window.docks["cutting"])
    window.docks["versus"].raise_()

    def frame_applied(frame) -> None:
        if frame.quality == "full" and frame.design == design.design:
            dock.request(frame.design)

    window.frameApplied.connect(frame_applied)
    return dock
