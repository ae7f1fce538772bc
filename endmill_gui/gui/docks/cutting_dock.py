"""The "Cutting" dock: cutting conditions beside the forces, deflection and stress they cause.

`CuttingDock` holds the `OperationController` (on the window's undo stack), the
`OperationPanel` and the `CuttingPlot`. It analyses the design of every full frame asked for
(`rebuild.Rebuilder.fullRequested`, while the frame and the studies compute in their own
lanes) with the current conditions in the "cutting" worker process (`jobs`), off the UI
thread's interpreter lock: first everything but torsion (`mechanics.analyse` without it), then,
with a busy bar, the finite-element torsion of the section (`with_torsion`, cached per section
shape in that process). The versus study (`mechanics.study.versus`, the slowest) starts only
once everything else of the design is shown, and runs `STUDY_CHUNK` values per job: when the
design or the conditions change, the chunks not yet run are dropped, so the next design's work
waits for one chunk at most. Each is one `jobs.Slot` in the "cutting" lane (latest wins): the
analysis and its torsion kept by (design, conditions), a superseded step stopped at its next
part (the torsion's between two finite-element sections, those solved staying cached in the
worker); a study chunk runs to its end, its outcome dropped when the study is.

A held slider at rest (`rebuild.Rebuilder.resting`, once its studies are in) has its design
analysed too, and kept (`ahead`): its release finds the analysis in, or computing. During a
drag the dock keeps showing the design released last, greyed and marked "for the released
design" until the new numbers are in (`CuttingPlot.set_stale`); an analysis from a rest that
the slider has moved on from is stopped.

Work is done for what can be seen (`docks.on_screen`): while the dock is closed or a tab behind
another, a request only remembers its design and conditions, and the analysis starts when the
dock comes on screen (`follow_sight`); the versus study runs while its tab is on screen and
stops (its chunks dropped) when it is not.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QScrollArea, QSplitter, QWidget

from ...mechanics import analyse, study
from ...mechanics.analysis import with_torsion
from ...model import DesignError, ToolDesign
from ...work import sweeps
from .. import jobs
from ..editing.operation_controller import OperationController
from ..panels.operation_panel import OperationPanel
from ..plots.cutting import ANALYSIS_TEXT, CuttingPlot
from ..window import dock_layout as docks

STUDY_CHUNK = 2  # values of the versus study per job (~0.1 s of work)
ANALYSES_KEPT = 8  # analyses kept by (design, operation), for a release after a rest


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
        bar, frame = scroll.verticalScrollBar().sizeHint().width(), 2 * scroll.frameWidth()
        scroll.setMinimumWidth(self.panel.minimumSizeHint().width() + bar + frame)  # labels whole
        self.plot = CuttingPlot()
        self.addWidget(scroll)
        self.addWidget(self.plot)
        self.setStretchFactor(1, 1)
        self.setSizes([160, 10_000])  # the plots take what the panel leaves
        self._design: ToolDesign | None = None
        self._current: ToolDesign | None = None  # the window's design now (a held slider's too)
        self._asked: tuple | None = None  # (design, operation) the window shows
        # the analysis, then its torsion: keyed by (step, design, operation)
        self._steps = jobs.Slot("cutting", self._step_done, kept=2 * ANALYSES_KEPT, stops=True)
        self.busy = False
        self.shown: tuple | None = None  # (design, operation) of the analysis on screen
        self.pids: dict[str, int] = {}  # the worker process each kind of step last ran in
        self._study_asked: tuple | None = None
        self._study = jobs.Slot("cutting", self._chunk_done)
        self._study_left: list[tuple] = []  # the chunks of values not yet submitted
        self._study_points: list = []  # the `study.CutPoint` of the chunks run
        self.study_busy = False
        self.others_shown: Callable[[ToolDesign], bool] = lambda _d: True
        controller.operationChanged.connect(lambda _op: self.request())
        controller.operationChanged.connect(lambda _op: self._mark_stale())
        self.plot.versus.fieldChosen.connect(lambda _field: self.request_study())

    def follow_sight(self) -> None:
        """Work while on screen: analyse when the dock comes on screen, study while its tab is.

        Call once the dock is in the window (its `QDockWidget` and tabs are watched).
        """
        docks.when_shown(self, self.request)
        docks.Sight(self.plot.versus).changed.connect(self._study_sighted)

    def _study_sighted(self, shown: bool) -> None:
        """The versus study's tab came on screen (start it) or went off (stop it if running)."""
        if shown:
            self.study_when_shown()
        elif self.study_busy:
            self.drop_study()

    def request(self, d: ToolDesign | None = None) -> None:
        """Analyse ``d`` (default: the last design asked for) with the current conditions.

        Off screen, only remembered: the dock analyses it when it comes on screen. Kept from a
        rest (`ahead`), shown at once; still computing since then, shown as it comes in.
        """
        if d is not None:
            self._design = self._current = d
            self.panel.show_design(d)
            self._mark_stale()
        if self._design is None or not docks.on_screen(self):
            return
        job = (self._design, self.controller.operation)
        if job == self._asked:  # its study may have been dropped meanwhile (a drag and back)
            self.study_when_shown()
            return
        self._asked = job
        self.drop_study()
        if self._computing not in (None, job):
            self._steps.cancel()
        kept = self._steps.result(("torsion", *job))
        if kept is not None:
            self._show(job, kept, final=True)
            return
        self.busy = True
        self.plot.set_busy(True, ANALYSIS_TEXT)
        if not self._steps.busy:  # else computing it since a rest: shown as it comes
            self._start(job)

    def ahead(self, d: ToolDesign) -> None:
        """Analyse ``d``, a held slider's design at rest, and keep it: shown once asked for.

        Only on screen, and never in place of the analysis the window shows.
        """
        job = (d, self.controller.operation)
        if not docks.on_screen(self) or self._steps.result(("torsion", *job)) or job == self._asked:
            return
        computing = self._computing
        if computing is not None and computing in (job, self._asked):
            return  # computing it, or the window's own first
        self._start(job)

    @property
    def _computing(self) -> tuple | None:
        """(design, operation) of the step computing or waiting (its key less the step)."""
        key = self._steps.key
        return None if key is None else key[1:]

    def _start(self, job: tuple) -> None:
        """Submit ``job``'s analysis (first without torsion): it supersedes any other step."""
        self._steps.submit(analyse, *job, torsion=False, key=("analysis", *job))

    def _step_done(self, outcome: jobs.Outcome) -> None:
        step, *job = outcome.key
        job = tuple(job)
        if outcome.error is not None:
            if job == self._asked:
                self._failed(outcome.error)
            return
        self.pids[step] = outcome.pid
        final = step == "torsion"
        if not final:  # the torsion step starts before the UI thread draws the first numbers
            self._steps.submit(with_torsion, *job, outcome.value, key=("torsion", *job))
        if job == self._asked:
            self._show(job, outcome.value, final)

    def _show(self, job: tuple, analysis, final: bool) -> None:
        """Show ``job``'s analysis; ``final``: with its torsion, so the versus study may start."""
        self.shown = job
        self.plot.show_analysis(analysis)
        self._mark_stale()
        self.plot.set_busy(not final)
        self.busy = not final
        self.analysed.emit(analysis)
        if final:
            self.study_when_shown()

    def study_when_shown(self) -> None:
        """Start the versus study once the analysis and all else of the design is shown.

        Only while the study's tab is on screen.
        """
        job = (self._design, self.controller.operation)
        if not self.busy and self.shown == job and self.others_shown(self._design):
            if docks.on_screen(self.plot.versus):
                self.request_study()

    def design_changed(self, d: ToolDesign) -> None:
        """The window's design is now ``d``: work on another one stops.

        A running versus study is dropped; an analysis started at a rest (`ahead`) gives up at
        its next part. The analysis of the design released last goes on: the dock shows it.
        """
        self._current = d
        self._mark_stale()
        if self.study_busy and self._study_asked[0] != d:
            self.drop_study()
        computing = self._computing
        if computing not in (None, self._asked) and computing[0] != d:
            self._steps.cancel()

    def _mark_stale(self) -> None:
        """Grey what is shown while it is not the window's design and conditions (`set_stale`)."""
        now = (self._current, self.controller.operation)
        self.plot.set_stale(self.shown is not None and self.shown != now)

    def drop_study(self) -> None:
        """Stop the versus study: its chunks not yet run are dropped, a running one's result."""
        self._study_asked = None
        self._study_left = []
        self._study.cancel()
        self.study_busy = False

    def request_study(self) -> None:
        """Sweep the versus tab's field around the last design, with the current conditions.

        The values are those of the inertia versus plot (`sweeps.default_range`, the current
        value among them), `STUDY_CHUNK` per job; a newer request drops an older one.
        """
        if self._design is None:
            return
        d, field = self._design, self.plot.versus.field
        values = sweeps.sweep(d, field, *sweeps.default_range(d, field)).values
        job = (d, self.controller.operation, field, values)
        if job == self._study_asked:
            return
        self.drop_study()
        self._study_asked = job
        self._study_left = [values[i : i + STUDY_CHUNK] for i in range(0, len(values), STUDY_CHUNK)]
        self._study_points = []
        self.study_busy = True
        self._next_chunk()

    def _next_chunk(self) -> None:
        d, op, field, _ = self._study_asked
        self._study.submit(study.versus, d, op, field, self._study_left.pop(0))

    def _chunk_done(self, outcome: jobs.Outcome) -> None:
        if outcome.error is not None:  # `study.versus` reports refusals; this is a failure
            self.study_busy = False
            self.plot.show_error(_message(outcome.error))
            return
        self.pids["study"] = outcome.pid
        self._study_points += outcome.value
        if self._study_left:
            self._next_chunk()
            return
        self.study_busy = False
        d, op, field, _ = self._study_asked
        self.plot.versus.show_points(d, field, self._study_points)
        self.plot.versus.setToolTip(study.note(op, field) or "")

    def _failed(self, exc: BaseException) -> None:
        self.busy = False
        self.plot.set_busy(False)
        self.plot.show_error(_message(exc))

    def shutdown(self) -> None:
        """Drop the analysis (window closing): later results ignored.

        A step computing gives up at its next part (a torsion step would solve its sections
        for seconds more).
        """
        self._asked = None
        self._steps.cancel()
        self.drop_study()
        self.plot.close()


def _message(exc: BaseException) -> str:
    """What the plot says of a failure: a `DesignError`'s own words, else its type too."""
    return str(exc) if isinstance(exc, DesignError) else f"{type(exc).__name__}: {exc}"


def install(window) -> CuttingDock:
    """The Cutting dock's widget for ``window``, wired (`docks.DOCKS` places it by the versus plot).

    Its controller pushes onto the design controller's undo stack; the design of every full
    frame asked for is analysed at once if the dock is on screen (else when it comes on screen:
    `CuttingDock.follow_sight`, once the docks exist), its versus study once the window shows
    all else of it.
    """
    design = window.controller
    controller = OperationController(design.undo_stack, lambda: design.design, parent=window)
    dock = CuttingDock(controller)

    def full_requested(d: ToolDesign) -> None:
        if d == design.design:
            dock.request(d)

    def shown(d: ToolDesign) -> bool:
        frame = window.frame
        busy = window.rebuilder.busy
        return not busy and frame is not None and frame.design == d and frame.quality == "full"

    dock.others_shown = shown
    window.rebuilder.fullRequested.connect(full_requested)
    window.rebuilder.resting.connect(dock.ahead)  # what the release will ask for
    design.designChanged.connect(dock.design_changed)
    window.frameApplied.connect(lambda _frame: dock.study_when_shown())
    return dock
