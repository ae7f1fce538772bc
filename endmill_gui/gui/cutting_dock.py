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

from ..mechanics import Operation, analyse, study
from ..mechanics.analysis import with_torsion
from ..model import DesignError, ToolDesign
from . import rebuild
from .operation_controller import OperationController
from .operation_panel import OperationPanel
from .plots.cutting import CuttingPlot


@thread_worker(start_thread=False, ignore_errors=True)  # errors go to `_failed`
def _analysis_steps(d: ToolDesign, op: Operation):
    """Yield the analysis without torsion, then return it with torsion."""
    fast = analyse(d, op, torsion=False)
    yield fast
    return with_torsion(d, op, fast)


@thread_worker(start_thread=False, ignore_errors=True)  # `study.versus` reports, never raises
def _study(d: ToolDesign, op: Operation, field: str, values: tuple[float, ...]):
    """Peak force and tip deflection at each value of ``field`` (`mechanics.study.versus`)."""
    return study.versus(d, op, field, values)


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
        self._study_asked: tuple | None = None
        self._study_serial = 0
        self._study_worker = None
        self.study_busy = False
        controller.operationChanged.connect(lambda _op: self.request())
        self.plot.versus.fieldChosen.connect(lambda _field: self.request_study())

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
        if final:  # the sweep after the numbers of the tool itself
            self.request_study()

    def request_study(self) -> None:
        """Sweep the versus tab's field around the last design, with the current conditions.

        The values are those of the inertia versus plot (`rebuild.default_range`, the current
        value among them); a newer request drops the result of an older one.
        """
        if self._design is None:
            return
        d, field = self._design, self.plot.versus.field
        values = rebuild.sweep(d, field, *rebuild.default_range(d, field)).values
        job = (d, self.controller.operation, field, values)
        if job == self._study_asked:
            return
        self._study_asked = job
        self._study_serial += 1
        serial = self._study_serial
        worker = _study(*job)
        worker.returned.connect(lambda points: self._show_study(points, job, serial))
        self._study_worker = worker
        self.study_busy = True
        worker.start()

    def _show_study(self, points: list, job: tuple, serial: int) -> None:
        if serial != self._study_serial:
            return
        self.study_busy = False
        d, _, field, _ = job
        self.plot.versus.show_points(d, field, points)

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
        self._study_serial += 1
        self._asked = self._study_asked = None
        if self._worker is not None:
            self._worker.quit()
        WorkerBase.await_workers()
        self.plot.close()


def install(window) -> CuttingDock:
    """The Cutting dock's widget for ``window``, wired (`docks.DOCKS` places it by the versus plot).

    Its controller pushes onto the design controller's undo stack; every full frame of the
    current design is analysed.
    """
    design = window.controller
    controller = OperationController(design.undo_stack, lambda: design.design, parent=window)
    dock = CuttingDock(controller)

    def frame_applied(frame) -> None:
        if frame.quality == "full" and frame.design == design.design:
            dock.request(frame.design)

    window.frameApplied.connect(frame_applied)
    return dock
