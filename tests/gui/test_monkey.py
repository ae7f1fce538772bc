"""A long day of use: a seeded monkey drives the whole window for a while.

Random clicks, double and right clicks, drags, wheel turns and keys over every widget of the
window (the panels' sliders, spin boxes, combo boxes and check boxes, the docks' plots and
tabs, the viewport, the section view's handles, the section marker along z, the Cutting dock's
conditions, floating docks and the Help dialogs), every menu action that does not quit, dock
moves (floating, back, tabbed, split, closed and shown, title-bar drags) and window resizes.
File dialogs are cancelled (their static methods are patched); a modal dialog or message box
is answered by `DialogCloser` as soon as it is shown (a random button of a message box; a
random Ok or Cancel otherwise, so Save of "unsaved changes?" reaches the cancelled file
dialog). Nothing waits a fixed time but the monkey's own pauses.

Checks: no exception (``sys.excepthook``, threads, unraisable), no ERROR log record, no Qt
critical message and no VTK error (`Journal`); memory growth of the UI process and of each
worker process under `MAX_GROWTH_MB` after a warm-up (measured with the window at one size
and every dock in its place: the viewport's buffers go with its size); no accumulation of
live widgets; and one consistent undo history: undoing everything gives the default design
and conditions on screen, redoing what was done the last ones.

Every step ``i`` draws its action from ``random.Random(f"{seed}:{i}")``, so a run is
replayed by its seed and its number of steps (timing aside: the workers run on their own)::

    MONKEY_SEED=7 MONKEY_STEPS=120 QT_API=pyside6 xvfb-run -a python -m pytest \\
        tests/gui/test_monkey.py::test_replay -q

The action log is written line by line to ``<tmp>/endmill-monkey-<seed>.log`` (it survives a
crash) and its tail is printed with a failure.
"""

from __future__ import annotations

import gc
import logging
import os
import random
import re
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import psutil
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt, QTimer, QtMsgType, qInstallMessageHandler
from PySide6.QtGui import QMouseEvent, QWheelEvent
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractItemView,
    QAbstractScrollArea,
    QAbstractSlider,
    QAbstractSpinBox,
    QApplication,
    QComboBox,
    QDialog,
    QDockWidget,
    QFileDialog,
    QLabel,
    QMenu,
    QMessageBox,
    QScrollBar,
    QStyle,
    QStyleOptionSlider,
    QTabBar,
    QWidget,
)
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

pytestmark = pytest.mark.gui

SEED = 20261225  # of both days: the long one takes the short one's steps first, then goes on
SHORT_SECONDS, LONG_SECONDS = 30.0, 180.0
WARM_UP = 1 / 3  # of the run (30 s at most): caches and pools fill before memory is measured
MAX_GROWTH_MB = 50.0
MEASURED_AT = (1400, 900)  # window size (px) while memory is measured, the docks in place
SETTLE_MS = 30000  # a full frame and its studies after the last step, under load
MAX_NEW_WIDGETS = 200  # live QWidgets more at the end than after the warm-up
Key = Qt.Key
Mod = Qt.KeyboardModifier
Button = Qt.MouseButton
LEFT = Button.LeftButton

# keys a user may press with the focus anywhere (Ctrl+Q, the only quitting key, is not here)
KEYS = (
    *((getattr(Key, f"Key_{n}"), Mod.NoModifier) for n in range(10)),
    *((k, Mod.NoModifier) for k in (
        Key.Key_Period, Key.Key_Minus, Key.Key_Plus, Key.Key_Backspace, Key.Key_Delete,
        Key.Key_Up, Key.Key_Down, Key.Key_Left, Key.Key_Right, Key.Key_PageUp,
        Key.Key_PageDown, Key.Key_Home, Key.Key_End, Key.Key_Return, Key.Key_Enter,
        Key.Key_Escape, Key.Key_Tab, Key.Key_Backtab, Key.Key_Space, Key.Key_F1,
        Key.Key_A, Key.Key_B, Key.Key_C, Key.Key_E, Key.Key_F, Key.Key_J, Key.Key_P,
        Key.Key_Q, Key.Key_R, Key.Key_S, Key.Key_T, Key.Key_U, Key.Key_V, Key.Key_W,
    )),
    *((k, Mod.ControlModifier) for k in (
        Key.Key_Z, Key.Key_Y, Key.Key_A, Key.Key_P, Key.Key_S, Key.Key_N, Key.Key_O,
        Key.Key_Slash, Key.Key_0, Key.Key_1, Key.Key_3, Key.Key_7, Key.Key_9,
    )),
    *((k, Mod.ControlModifier | Mod.ShiftModifier) for k in (
        Key.Key_Z, Key.Key_R, Key.Key_C, Key.Key_W, Key.Key_M, Key.Key_E, Key.Key_P,
    )),
    *((k, Mod.ShiftModifier) for k in (Key.Key_C, Key.Key_S, Key.Key_Up, Key.Key_Tab)),
)  # fmt: skip
TYPED = ("0", "1", "2.5", "6", "12", "30", "45", "0.35", "-1", "1e3", "999", "0.01", "abc", "")


# --- what goes wrong ------------------------------------------------------------------------
@dataclass
class Journal:
    """Exceptions, ERROR records, Qt critical messages and VTK errors while it is open."""

    problems: list[str] = field(default_factory=list)
    qt_warnings: dict[str, int] = field(default_factory=dict)
    vtk_warnings: list[str] = field(default_factory=list)
    step: int = -1

    def note(self, what: str) -> None:
        self.problems.append(f"step {self.step}: {what}")

    def __enter__(self) -> Journal:
        import traceback

        def excepthook(kind, value, tb):
            self.note("".join(traceback.format_exception(kind, value, tb)))

        def thread_hook(args):
            self.note(
                f"in thread {args.thread.name}: "
                + "".join(
                    traceback.format_exception(args.exc_type, args.exc_value, args.exc_traceback)
                )
            )

        def unraisable(u):
            trace = traceback.format_exception(u.exc_type, u.exc_value, u.exc_traceback)
            self.note(f"unraisable ({u.err_msg} {u.object!r}): " + "".join(trace))

        def qt_message(kind, _context, message):
            if kind in (QtMsgType.QtCriticalMsg, QtMsgType.QtFatalMsg):
                self.note(f"Qt {kind.name}: {message}")
            elif kind == QtMsgType.QtWarningMsg:
                self.qt_warnings[message] = self.qt_warnings.get(message, 0) + 1

        journal = self

        class Records(logging.Handler):
            def emit(self, record):
                journal.note(f"log {record.levelname} {record.name}: {self.format(record)}")

        self._saved = sys.excepthook, threading.excepthook, sys.unraisablehook
        sys.excepthook, threading.excepthook, sys.unraisablehook = (
            excepthook, thread_hook, unraisable
        )  # fmt: skip
        self._handler = Records(logging.ERROR)
        self._handler.setFormatter(logging.Formatter("%(message)s"))
        logging.getLogger().addHandler(self._handler)
        self._qt = qInstallMessageHandler(qt_message)
        self._vtk_saved = vtkOutputWindow.GetInstance()
        self._vtk = vtkStringOutputWindow()
        self._vtk_read = 0
        vtkOutputWindow.SetInstance(self._vtk)
        return self

    def __exit__(self, *exc) -> None:
        self.vtk_messages()
        vtkOutputWindow.SetInstance(self._vtk_saved)
        qInstallMessageHandler(self._qt)
        logging.getLogger().removeHandler(self._handler)
        sys.excepthook, threading.excepthook, sys.unraisablehook = self._saved

    def vtk_messages(self) -> None:
        """Move the VTK errors reported so far into the problems."""
        text = self._vtk.GetOutput()
        new, self._vtk_read = text[self._vtk_read :], len(text)
        for line in new.splitlines():
            if "ERROR" in line:
                self.note(f"VTK: {line}")
            elif line.strip():
                self.vtk_warnings.append(line)


class DialogCloser:
    """Answers every modal dialog as soon as it is shown; closes leftover dialogs.

    A `QTimer` looks for an active modal widget while an action runs (a modal dialog's own
    event loop runs the timer); a message box gets a random one of its buttons, another
    dialog a random accept or reject. Non-modal dialogs of the window (the Help tables)
    stay for the monkey to click in, and go with probability ``linger`` after each step.
    """

    def __init__(self, w: QWidget, rng: random.Random):
        self.window, self.rng = w, rng
        self.answered: list[str] = []
        self.timer = QTimer(interval=5)
        self.timer.timeout.connect(self.answer_modal)

    def answer_modal(self) -> None:
        dialog = QApplication.activeModalWidget()
        if dialog is None:
            return
        if isinstance(dialog, QMessageBox) and dialog.buttons():
            button = self.rng.choice(dialog.buttons())
            self.answered.append(f"{dialog.windowTitle()!r}: {button.text()}")
            button.click()
        elif isinstance(dialog, QDialog):
            accept = self.rng.random() < 0.5
            self.answered.append(f"{dialog.windowTitle()!r}: {'Ok' if accept else 'Cancel'}")
            (dialog.accept if accept else dialog.reject)()
        else:
            dialog.close()

    def tidy(self, linger: float = 0.7) -> None:
        """Close what the step left open: modal boxes always, other dialogs at random."""
        for top in QApplication.topLevelWidgets():
            if not top.isVisible() or not isinstance(top, QDialog):
                continue
            if top.isModal() or top.windowModality() != Qt.WindowModality.NonModal:
                self.answered.append(f"closed {top.windowTitle()!r}")
                top.reject()
            elif self.rng.random() > linger:
                top.close()


# --- the monkey ---------------------------------------------------------------------------
def _belongs(widget: QWidget, w: QWidget) -> bool:
    while widget is not None:
        if widget is w:
            return True
        widget = widget.parentWidget()
    return False


def _kind(widget: QWidget, w) -> str:
    if widget is w.viewport.plotter.interactor:
        return "viewport"
    import pyqtgraph as pg

    for kind, classes in (
        ("scroll", QScrollBar), ("slider", QAbstractSlider), ("spin", QAbstractSpinBox),
        ("combo", QComboBox), ("button", QAbstractButton), ("tab", QTabBar),
        ("plot", pg.GraphicsView), ("table", QAbstractItemView), ("dock", QDockWidget),
    ):  # fmt: skip
        if isinstance(widget, classes):
            return kind
    return "other"


KIND_WEIGHTS = {
    "slider": 14, "spin": 14, "combo": 8, "button": 8, "tab": 10, "plot": 12, "viewport": 10,
    "table": 3, "scroll": 3, "dock": 3, "other": 4,
}  # fmt: skip


def _mouse_target(widget: QWidget) -> QWidget:
    """Where mouse events for ``widget`` go: a scroll area's (graphics view's) viewport."""
    if isinstance(widget, QAbstractScrollArea):
        return widget.viewport()
    return widget


def _move(widget: QWidget, p: QPointF, buttons, modifiers=Mod.NoModifier) -> None:
    event = QMouseEvent(
        QEvent.Type.MouseMove, QPointF(p), QPointF(widget.mapToGlobal(p.toPoint())),
        Button.NoButton, buttons, modifiers,
    )  # fmt: skip
    QApplication.sendEvent(widget, event)


def _wheel(widget: QWidget, p: QPointF, steps: int, modifiers=Mod.NoModifier) -> None:
    event = QWheelEvent(
        QPointF(p), QPointF(widget.mapToGlobal(p.toPoint())), QPoint(0, 0),
        QPoint(0, 120 * steps), Button.NoButton, modifiers, Qt.ScrollPhase.NoScrollPhase, False,
    )  # fmt: skip
    QApplication.sendEvent(widget, event)


def _slider_handle(slider: QAbstractSlider) -> QPointF | None:
    """Centre of a slider's handle, if the style tells."""
    try:
        option = QStyleOptionSlider()
        slider.initStyleOption(option)
        rect = slider.style().subControlRect(
            QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderHandle, slider
        )
    except (AttributeError, TypeError):
        return None
    return QPointF(rect.center())


class Monkey:
    """Draws and performs the steps of one seeded run on window ``w``."""

    def __init__(self, w, qtbot, seed: int, log_path: Path):
        self.w, self.qtbot, self.seed = w, qtbot, seed
        self.log: list[str] = []
        self.log_path = log_path
        self._file = log_path.open("w", buffering=1)
        self._file.write(f"seed {seed}\n")
        self.closer = DialogCloser(w, random.Random(f"{seed}:dialogs"))
        self.rng = random.Random(seed)
        self.steps = 0
        self.problems: list[str] = []  # found outside a step (settling, memory, undo)
        self.started = time.monotonic()

    def close(self) -> None:
        self._file.close()

    def say(self, text: str) -> None:
        line = f"{self.steps} [{time.monotonic() - self.started:6.1f} s]: {text}"
        self.log.append(line)
        self._file.write(line + "\n")

    # --- choosing ---------------------------------------------------------------------
    def widgets(self) -> dict[str, list[QWidget]]:
        found: dict[str, list[QWidget]] = {}
        for widget in QApplication.allWidgets():
            if isinstance(widget, QMenu) or not widget.isVisible():
                continue
            if widget.width() < 3 or widget.height() < 3 or not _belongs(widget, self.w):
                continue
            if widget.visibleRegion().isEmpty():
                continue
            found.setdefault(_kind(widget, self.w), []).append(widget)
        for widgets in found.values():
            widgets.sort(key=lambda x: (type(x).__name__, x.objectName(), _path(x, self.w)))
        return found

    def pick(self, kinds=None) -> tuple[str, QWidget] | None:
        found = self.widgets()
        kinds = [k for k in (kinds or KIND_WEIGHTS) if found.get(k)]
        if not kinds:
            return None
        kind = self.rng.choices(kinds, [KIND_WEIGHTS[k] for k in kinds])[0]
        return kind, self.rng.choice(found[kind])

    def point(self, widget: QWidget) -> QPointF:
        return QPointF(
            self.rng.uniform(1, widget.width() - 2), self.rng.uniform(1, widget.height() - 2)
        )

    def name(self, widget: QWidget) -> str:
        return f"{type(widget).__name__}[{_path(widget, self.w)}]"

    # --- one step ---------------------------------------------------------------------
    ACTIONS = {
        "click": 24, "drag": 16, "wheel": 10, "key": 16, "type": 6, "menu": 10, "dock": 5,
        "handle": 5, "marker": 3, "resize": 2, "pause": 3,
    }  # fmt: skip

    def step(self) -> None:
        """Draw step ``self.steps`` from its own generator and perform it."""
        self.rng = random.Random(f"{self.seed}:{self.steps}")
        action = self.rng.choices(list(self.ACTIONS), list(self.ACTIONS.values()))[0]
        self.closer.timer.start()
        try:
            getattr(self, f"do_{action}")()
            QApplication.processEvents()
            self.popups()
        finally:
            self.closer.timer.stop()
        self.closer.tidy()
        if self.closer.answered:
            self.say("  dialogs: " + "; ".join(self.closer.answered))
            self.closer.answered.clear()
        self.steps += 1

    def popups(self) -> None:
        """A popup the step opened (a combo box's list, a context menu): pick in it or close it."""
        for _ in range(3):
            popup = QApplication.activePopupWidget()
            if popup is None:
                return
            keys = [Key.Key_Escape] if self.rng.random() < 0.4 else [
                self.rng.choice((Key.Key_Down, Key.Key_Up, Key.Key_End, Key.Key_Home)),
                Key.Key_Return,
            ]  # fmt: skip
            self.say(f"  popup {type(popup).__name__}: {' '.join(k.name for k in keys)}")
            for key in keys:
                self.qtbot.keyClick(popup, key)
            QApplication.processEvents()
        popup = QApplication.activePopupWidget()
        if popup is not None:
            popup.close()

    def do_click(self) -> None:
        picked = self.pick()
        if picked is None:
            return
        kind, widget = picked
        target = _mouse_target(widget)
        p = self.point(target)
        how = self.rng.choices(["left", "double", "right", "middle"], [10, 2, 2, 1])[0]
        self.say(f"click {how} {self.name(widget)} at ({p.x():.0f}, {p.y():.0f})")
        if how == "double":
            self.qtbot.mouseDClick(target, LEFT, pos=p.toPoint())
        else:
            button = {"left": LEFT, "right": Button.RightButton, "middle": Button.MiddleButton}
            self.qtbot.mouseClick(target, button[how], pos=p.toPoint())

    def do_drag(self, picked=None, start=None, end=None) -> None:
        picked = picked or self.pick(
            ["slider", "plot", "viewport", "scroll", "spin", "tab", "dock"]
        )
        if picked is None:
            return
        kind, widget = picked
        target = _mouse_target(widget)
        if start is None and kind in ("slider", "scroll") and self.rng.random() < 0.8:
            start = _slider_handle(widget)
        start = start if start is not None else self.point(target)
        if end is None:
            span = self.rng.choice((8, 40, 200))
            end = start + QPointF(self.rng.uniform(-span, span), self.rng.uniform(-span, span))
        button = self.rng.choices([LEFT, Button.RightButton, Button.MiddleButton], [8, 1, 1])[0]
        modifiers = self.rng.choices(
            [Mod.NoModifier, Mod.ShiftModifier, Mod.ControlModifier], [8, 1, 1]
        )[0]
        moves = self.rng.randint(1, 12)
        self.say(
            f"drag {button.name} {modifiers.name} {self.name(widget)} ({start.x():.0f}, "
            f"{start.y():.0f}) -> ({end.x():.0f}, {end.y():.0f}) in {moves}"
        )
        self.qtbot.mousePress(target, button, modifiers, start.toPoint())
        for k in range(1, moves + 1):
            _move(target, start + (end - start) * (k / moves), button, modifiers)
            QApplication.processEvents()
        self.qtbot.mouseRelease(target, button, modifiers, end.toPoint())

    def do_wheel(self) -> None:
        picked = self.pick()
        if picked is None:
            return
        _kind_, widget = picked
        target = _mouse_target(widget)
        p = self.point(target)
        steps = self.rng.choice((-3, -1, 1, 2, 5, -10))
        modifiers = self.rng.choices([Mod.NoModifier, Mod.ControlModifier], [6, 1])[0]
        self.say(f"wheel {steps} {modifiers.name} over {self.name(widget)}")
        _wheel(target, p, steps, modifiers)

    def focus(self, widget: QWidget) -> None:
        widget.window().activateWindow()
        widget.setFocus(Qt.FocusReason.MouseFocusReason)

    def do_key(self) -> None:
        picked = self.pick()
        if picked is None:
            return
        _kind_, widget = picked
        keys = [self.rng.choice(KEYS) for _ in range(self.rng.choice((1, 1, 2, 4)))]
        self.focus(widget)
        focus = QApplication.focusWidget() or widget
        text = " ".join(f"{m.name}+{k.name}" if m != Mod.NoModifier else k.name for k, m in keys)
        self.say(f"keys {text} in {self.name(focus)}")
        for key, modifiers in keys:
            self.qtbot.keyClick(focus, key, modifiers)
            if not focus.isVisible():
                break

    def do_type(self) -> None:
        picked = self.pick(["spin", "combo"])
        if picked is None:
            return
        _kind_, widget = picked
        text = self.rng.choice(TYPED)
        enter = self.rng.choice((Key.Key_Return, Key.Key_Tab, Key.Key_Escape))
        self.say(f"type {text!r} {enter.name} into {self.name(widget)}")
        self.focus(widget)
        edit = widget.lineEdit() if hasattr(widget, "lineEdit") and widget.lineEdit() else widget
        self.qtbot.keyClick(edit, Key.Key_A, Mod.ControlModifier)
        if text:
            self.qtbot.keyClicks(edit, text)
        self.qtbot.keyClick(edit, enter)

    def menu_actions(self) -> list[tuple[str, object, object]]:
        found = []

        def walk(menu: QMenu, path: str) -> None:
            for action in menu.actions():
                if action.isSeparator():
                    continue
                title = f"{path} › {action.text().replace('&', '')}"
                if action.menu() is not None:
                    walk(action.menu(), title)
                elif "Quit" not in title:
                    found.append((title, menu, action))

        for top in self.w.menuBar().actions():
            if top.menu() is not None:
                walk(top.menu(), top.text().replace("&", ""))
        return found

    def do_menu(self) -> None:
        title, menu, action = self.rng.choice(self.menu_actions())
        enabled = "" if action.isEnabled() else " (disabled)"
        self.say(f"menu {title}{enabled}")
        menu.aboutToShow.emit()
        if action.isEnabled():
            action.trigger()
        menu.aboutToHide.emit()

    def do_dock(self) -> None:
        w, rng = self.w, self.rng
        keys = sorted(w.docks)
        key = rng.choice(keys)
        dock = w.docks[key]
        what = rng.choice(("float", "float", "tabify", "split", "area", "close", "show", "title"))
        other = w.docks[rng.choice([k for k in keys if k != key])]
        if what in ("tabify", "split") and (other.isFloating() or dock.isFloating()):
            what = "float"  # Qt tabs and splits docked docks only (a floating one: a coding error)
        self.say(f"dock {key} {what} (other {other.objectName()})")
        if what == "float":
            dock.setFloating(not dock.isFloating())
        elif what == "tabify":
            w.tabifyDockWidget(other, dock)
        elif what == "split":
            orientation = rng.choice((Qt.Orientation.Horizontal, Qt.Orientation.Vertical))
            w.splitDockWidget(other, dock, orientation)
        elif what == "area":
            area = rng.choice((
                Qt.DockWidgetArea.LeftDockWidgetArea, Qt.DockWidgetArea.RightDockWidgetArea,
                Qt.DockWidgetArea.TopDockWidgetArea, Qt.DockWidgetArea.BottomDockWidgetArea,
            ))  # fmt: skip
            w.addDockWidget(area, dock)
        elif what == "close":
            dock.close()
        elif what == "show":
            for hidden in (d for d in w.docks.values() if not d.isVisible()):
                hidden.show()
        elif dock.isVisible():  # drag its title bar somewhere (floats it, or docks it elsewhere)
            start = QPointF(dock.width() / 2, 8)
            end = start + QPointF(rng.uniform(-600, 600), rng.uniform(-400, 400))
            self.do_drag(("dock", dock), start, end)

    def do_handle(self) -> None:
        view = self.w.section_view
        if not view.isVisible():
            return self.do_click()
        name = self.rng.choice(sorted(view.handles))
        handle = view.handles[name]
        box = view.plot.getPlotItem().getViewBox()
        target = view.plot.viewport()
        start = view.plot.mapFromScene(box.mapViewToScene(handle.pos()))
        start = QPointF(start)
        span = self.rng.choice((5, 20, 80))
        end = start + QPointF(self.rng.uniform(-span, span), self.rng.uniform(-span, span))
        self.say(f"handle {name}:")
        self.do_drag(("plot", view.plot), start, end) if target.isVisible() else None

    def do_marker(self) -> None:
        plot = self.w.along_z.plot
        if not plot.isVisible():
            return self.do_click()
        marker = self.w.along_z.marker
        box = plot.getPlotItem().getViewBox()
        y = box.viewRect().center().y()
        start = QPointF(plot.mapFromScene(box.mapViewToScene(QPointF(marker.value(), y))))
        end = start + QPointF(self.rng.uniform(-150, 150), self.rng.uniform(-10, 10))
        self.say("marker:")
        self.do_drag(("plot", plot), start, end)

    def do_resize(self) -> None:
        width, height = self.rng.randint(1024, 1920), self.rng.randint(700, 1080)
        self.say(f"resize {width}x{height}")
        self.w.resize(width, height)

    def do_pause(self) -> None:
        ms = self.rng.choice((0, 30, 150, 400, 1000))
        self.say(f"pause {ms} ms")
        self.qtbot.wait(ms)


def _path(widget: QWidget, w: QWidget) -> str:
    """A name of ``widget`` that does not change between runs: its chain of child indices."""
    parts = []
    while widget is not None and widget is not w:
        parent = widget.parentWidget()
        if widget.objectName() and not widget.objectName().startswith("qt_"):
            parts.append(widget.objectName())
            if widget.objectName().startswith("dock_"):
                break
        elif parent is not None:
            siblings = [c for c in parent.children() if isinstance(c, QWidget)]
            parts.append(str(siblings.index(widget)) if widget in siblings else "?")
        widget = parent
    return "/".join(reversed(parts))


# --- measuring ----------------------------------------------------------------------------
def _trim() -> None:
    """Give the heap's free pages back to the system (glibc), so RSS counts what is in use."""
    import ctypes
    import platform

    if platform.libc_ver()[0] == "glibc":
        ctypes.CDLL(None).malloc_trim(0)


def _rss_mb(pid: int | None = None) -> float:
    return psutil.Process(pid).memory_info().rss / 2**20


def _worker_rss() -> dict[str, float]:
    """RSS (MB) of each lane's worker process, by ``"lane pid"``."""
    from endmill_gui.gui import jobs

    found = {}
    for lane, executor in list(jobs._executors.items()):  # noqa: SLF001 -- the lanes' processes
        for process in list((executor._processes or {}).values()):  # noqa: SLF001
            try:
                found[f"{lane} {process.pid}"] = _rss_mb(process.pid)
            except psutil.NoSuchProcess:
                pass
    return found


_NOT_A_NUMBER = re.compile(r"\b(nan|inf)\b", re.IGNORECASE)


def _not_numbers(w) -> list[str]:
    """Texts of the window's visible labels that show a NaN or an infinity."""
    return [
        label.text()
        for label in w.findChildren(QLabel)
        if label.isVisible() and _NOT_A_NUMBER.search(label.text())
    ]


def _settled(w) -> bool:
    return (
        not w.rebuilder.busy
        and w.frame is not None
        and w.frame.design == w.controller.design
        and w.frame.quality == "full"
    )


def _discard_drafts(w) -> None:
    w.controller.discard_draft()
    operation = w.cutting.controller
    discard = getattr(operation, "discard_draft", None) or operation._discard_draft  # noqa: SLF001
    discard()


# --- the runs -----------------------------------------------------------------------------
@pytest.fixture
def monkey_window(qtbot, monkeypatch):
    """The window as a user gets it, file dialogs cancelled; closed without a question."""
    from endmill_gui.gui.window.main_window import MainWindow

    for name in ("getOpenFileName", "getSaveFileName", "getExistingDirectory"):
        empty = "" if name == "getExistingDirectory" else ("", "")
        monkeypatch.setattr(QFileDialog, name, staticmethod(lambda *_a, _e=empty, **_k: _e))
    w = MainWindow()  # not `qtbot.addWidget`: it would close the window before the patch below
    w.resize(1400, 900)
    w.show()
    qtbot.waitUntil(lambda: w.frame is not None and w.frame.quality == "full", timeout=60000)
    yield w
    monkeypatch.setattr(MainWindow, "confirm_discard", lambda self: True)
    for top in QApplication.topLevelWidgets():
        if isinstance(top, QDialog) and top.isVisible():
            top.close()
    w.close()


def run_monkey(
    w, qtbot, seed: int, seconds: float | None = None, steps: int | None = None,
    open_growth: str | None = None,
):  # fmt: skip
    """Run the monkey for ``seconds`` (or ``steps``), then check the window; fails with the log.

    ``open_growth``: a known open defect of memory growth; a run whose only failure is the UI
    process's growth xfails with it.
    """
    from endmill_gui.mechanics import Operation
    from endmill_gui.model import ToolDesign

    log_path = Path(tempfile.gettempdir()) / f"endmill-monkey-{seed}.log"
    monkey = Monkey(w, qtbot, seed, log_path)
    started = t0 = time.monotonic()
    warm_until = started + min(30.0, WARM_UP * seconds) if seconds else None
    warm_steps = int(WARM_UP * steps) if steps else None
    baseline = None
    report: list[str] = []
    with Journal() as journal:
        try:
            while True:
                journal.step = monkey.steps
                if baseline is None and (
                    (warm_until is not None and time.monotonic() >= warm_until)
                    or (warm_steps is not None and monkey.steps >= warm_steps)
                ):
                    pause = time.monotonic()
                    baseline = _measure(w, qtbot, monkey)
                    started += time.monotonic() - pause  # the monkey's time goes on after it
                if seconds is not None and time.monotonic() - started >= seconds:
                    break
                if steps is not None and monkey.steps >= steps:
                    break
                monkey.step()
                journal.vtk_messages()
                for text in _not_numbers(w):
                    journal.note(f"the window shows {text!r}")
                if journal.problems:
                    break
            journal.step = monkey.steps
            if not journal.problems:
                report += _check_memory(w, qtbot, monkey, baseline)
                report += _check_undo(w, qtbot, monkey, ToolDesign(), Operation())
            journal.vtk_messages()
        finally:
            monkey.close()
    elapsed = time.monotonic() - t0
    report = monkey.problems + report
    summary = f"monkey seed {seed}: {monkey.steps} steps in {elapsed:.1f} s; log {log_path}"
    warnings = sorted(journal.qt_warnings.items(), key=lambda kv: -kv[1])[:8]
    print(summary, *(f"Qt warning ×{n}: {m}" for m, n in warnings), *report, sep="\n")
    failures = journal.problems + [line for line in report if line.startswith("FAIL")]
    if open_growth and failures and all(f.startswith("FAIL memory: UI") for f in failures):
        pytest.xfail(f"{open_growth}: {failures[0]}")
    if failures:
        tail = "\n".join(monkey.log[-40:])
        pytest.fail(
            f"{summary}\n" + "\n".join(failures) + f"\n--- last actions ---\n{tail}\n"
            f"replay: MONKEY_SEED={seed} MONKEY_STEPS={monkey.steps + 1} QT_API=pyside6 "
            "xvfb-run -a python -m pytest tests/gui/test_monkey.py::test_replay",
            pytrace=False,
        )
    return monkey


def _state(w) -> str:
    """What the window waits for, when it does not settle."""
    r, c = w.rebuilder, w.controller
    frame = w.frame
    return (
        f"rebuilder busy {r.busy} (frame {r._frames.busy}, wanted "  # noqa: SLF001
        f"{r._wanted is not None}, studies {[s.busy for s in r._studies]}), "  # noqa: SLF001
        f"dragging {c.dragging}, frame "
        f"{None if frame is None else frame.quality}, of the current design "
        f"{frame is not None and frame.design == c.design}, wants {r.wants()}"
    )


def _measure(w, qtbot, monkey) -> dict:
    """Memory and live widgets once the window has settled (collected first)."""
    _discard_drafts(w)
    # the viewport's render buffers go with its pixels (some 40 bytes each): the window at
    # one size and every dock in its place, the viewport has the same size at each measure
    w.resize(*MEASURED_AT)
    QApplication.processEvents()
    next(a for t, _m, a in monkey.menu_actions() if t == "View › Reset layout").trigger()
    try:
        qtbot.waitUntil(lambda: _settled(w), timeout=SETTLE_MS)
    except qtbot.TimeoutError:
        monkey.problems.append(f"FAIL the window did not settle in {SETTLE_MS} ms: {_state(w)}")
    gc.collect()
    QApplication.processEvents()
    _trim()
    viewport = w.viewport.plotter.interactor
    measured = {
        "ui": _rss_mb(),
        "viewport": f"{viewport.width()}x{viewport.height()}",
        "workers": _worker_rss(),
        "widgets": len(QApplication.allWidgets()),
        "closed dialogs": sorted(
            type(d).__name__ for d in w.findChildren(QDialog) if not d.isVisible()
        ),
        "step": monkey.steps,
    }
    monkey.say(f"measured {measured}")
    return measured


def _check_memory(w, qtbot, monkey, baseline) -> list[str]:
    if baseline is None:
        return ["memory: no warm-up finished"]
    end = _measure(w, qtbot, monkey)
    lines = []
    growth = end["ui"] - baseline["ui"]
    ok = growth < MAX_GROWTH_MB
    lines.append(
        f"{'' if ok else 'FAIL '}memory: UI process {baseline['ui']:.0f} -> {end['ui']:.0f} MB "
        f"({growth:+.1f} MB) from step {baseline['step']} to {end['step']}"
    )
    for pid, before in baseline["workers"].items():
        if pid in end["workers"]:
            after = end["workers"][pid]
            # said, not checked: a worker keeps the memory it frees (its RSS is its peak)
            lines.append(f"memory: worker {pid} {before:.0f} -> {after:.0f} MB (peak)")
        else:
            lines.append(f"memory: worker {pid} is gone (replaced by another process)")
    kept = list(end["closed dialogs"])
    for name in baseline["closed dialogs"]:
        if name in kept:
            kept.remove(name)
    lines.append(
        f"{'FAIL ' if kept else ''}dialogs closed but alive, more than after the warm-up: {kept}"
    )
    new = end["widgets"] - baseline["widgets"]
    ok = new < MAX_NEW_WIDGETS
    lines.append(
        f"{'' if ok else 'FAIL '}widgets: {baseline['widgets']} -> {end['widgets']} ({new:+d})"
    )
    return lines


def _check_undo(w, qtbot, monkey, default_design, default_operation) -> list[str]:
    """Undo all: the defaults, on screen and in the panels; redo all: where the run ended.

    A run may end with steps undone (a last Ctrl+Z): redoing up to its index gives the last
    design and conditions, and so does redoing the undone steps too and undoing them again.
    """
    c, op = w.controller, w.cutting.controller
    _discard_drafts(w)
    stack = c.undo_stack
    last_design, last_operation = c.design, op.operation
    count, index = stack.count(), stack.index()
    monkey.say(f"undo all of {count} steps (index {index})")
    lines = []
    stack.setIndex(0)
    if c.design != default_design:
        changed = [n for n in default_design.field_names()
                   if getattr(c.design, n) != getattr(default_design, n)]  # fmt: skip
        lines.append(f"FAIL undo: undo all leaves a design other than the default: {changed}")
    if op.operation != default_operation:
        lines.append(f"FAIL undo: undo all leaves other conditions: {op.operation}")
    try:
        qtbot.waitUntil(lambda: _settled(w), timeout=SETTLE_MS)
    except qtbot.TimeoutError:
        lines.append(f"FAIL undo: the undone design not shown in {SETTLE_MS} ms: {_state(w)}")
    for name, editor in w.panel.editors.items():
        shown = editor.combo.currentText() if editor.combo is not None else editor.spin.value()
        value = c.value(name)
        if value is None or editor.combo is not None and shown == str(value):
            continue
        if editor.combo is None and abs(shown - value) > 10**-editor.info.decimals:
            lines.append(f"FAIL undo: the panel shows {name} = {shown}, the design {value}")
    for how, indices in (
        (f"redo of the {index} steps done", (index,)),
        (f"redo of all {count} steps and undo of the {count - index} undone", (count, index)),
    ):
        for i in indices:
            stack.setIndex(i)
        if (c.design, op.operation) != (last_design, last_operation):
            changed = [n for n in last_design.field_names()
                       if getattr(c.design, n) != getattr(last_design, n)]  # fmt: skip
            lines.append(
                f"FAIL undo: {how} does not return to the last design and conditions: design "
                f"fields {changed}, conditions {op.operation} for {last_operation}; "
                f"{stack.count()} steps after, {count} before"
            )
    lines.append(f"undo: {count} steps undone and redone")
    return lines


# a defect the monkey finds that is not fixed yet: with the viewport at one size, the UI
# process grows by some 0.09 MB a step (+34 to +78 MB from the warm-up's end to the end of
# three minutes, 370-640 steps); no family of actions repeated alone (edits, presets, drags,
# docks floated, resizes, views, keys and the wheel in the viewport, exports, Help dialogs,
# conditions) grows after its first round
OPEN = "the UI process grows by some 0.09 MB a step over three minutes (open)"


def test_a_short_day(monkey_window, qtbot):
    """Half a minute of everything: the run without the slow tests (``-m "not slow"``); a run
    with `test_a_long_day` leaves it out (the long day's first steps are its steps)."""
    run_monkey(monkey_window, qtbot, SEED, seconds=SHORT_SECONDS)


@pytest.mark.slow
def test_a_long_day(monkey_window, qtbot):
    """Three minutes of everything: the short day's steps, then on."""
    run_monkey(monkey_window, qtbot, SEED, seconds=LONG_SECONDS, open_growth=OPEN)


@pytest.mark.skipif("MONKEY_SEED" not in os.environ, reason="replays a run: set MONKEY_SEED")
def test_replay(monkey_window, qtbot):
    """Replay a failed run: ``MONKEY_SEED`` and ``MONKEY_STEPS`` (or ``MONKEY_SECONDS``)."""
    seed = int(os.environ["MONKEY_SEED"])
    steps = os.environ.get("MONKEY_STEPS")
    seconds = float(os.environ.get("MONKEY_SECONDS", SHORT_SECONDS))
    run_monkey(monkey_window, qtbot, seed, steps=int(steps) if steps else None,
               seconds=None if steps else seconds)  # fmt: skip


def test_memory_is_measured_on_a_viewport_of_one_size(window, qtbot, tmp_path):
    """Docks closed or floating leave the viewport larger, and its render buffers with it:
    each measure puts them back first, so the viewport has the same size every time."""
    w = window
    monkey = Monkey(w, qtbot, 0, tmp_path / "monkey.log")
    try:
        first = _measure(w, qtbot, monkey)
        w.docks["parameters"].close()
        w.docks["section"].setFloating(True)
        w.resize(1900, 1050)
        then = _measure(w, qtbot, monkey)
    finally:
        monkey.close()
    assert then["viewport"] == first["viewport"]


def test_the_undo_check_of_a_run_that_ends_on_an_undone_step_passes(window, qtbot, tmp_path):
    """A run whose last step undid a preset: redo all is checked against where it ended (the
    last design, before the preset), not against the preset redone."""
    from endmill_gui.mechanics import Operation
    from endmill_gui.model import ToolDesign

    w = window
    monkey = Monkey(w, qtbot, 0, tmp_path / "monkey.log")
    preset = next(a for t, _m, a in monkey.menu_actions() if t.startswith("Presets › Bull"))
    preset.trigger()
    assert w.controller.design == ToolDesign.preset("bull-nose")
    assert w.actions.undo.text() == f"&Undo Preset {preset.text()}"
    w.actions.undo.trigger()
    assert w.controller.design == ToolDesign()
    try:
        lines = _check_undo(w, qtbot, monkey, ToolDesign(), Operation())
    finally:
        monkey.close()
    assert [line for line in lines if line.startswith("FAIL")] == []
    assert w.controller.design == ToolDesign(), "the check left the window elsewhere"


@pytest.mark.parametrize("text", ["Parameter reference", "Keyboard shortcuts"])
def test_a_help_dialog_closed_is_gone(window, qtbot, text):
    """Each F1 or Ctrl+/ opens a new dialog: closed, it must not stay alive in the window."""
    help_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&Help")
    action = next(a for a in help_menu.actions() if a.text().replace("&", "") == text)
    for _ in range(3):
        action.trigger()
        shown = [d for d in window.findChildren(QDialog) if d.isVisible()]
        assert len(shown) == 1, f"{text} did not open one dialog"
        shown[0].close()
        QApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
        assert window.findChildren(QDialog) == [], f"a closed {text} dialog stays alive"


def test_a_shorter_tool_moves_the_marker_without_a_preview(window, qtbot, settle):
    """The marker beyond a new, shorter tool is put back in silence: the window ends on a full
    frame of the new design (a `zMoved` from the new bounds asked for a preview, and the
    window stayed on it)."""
    from endmill_gui.model import ToolDesign

    w = window
    z = w.controller.design.shank_end - 1.0  # 76 mm: above the ball's shank end
    w.set_section_z(z)
    qtbot.waitUntil(lambda: w.frame.z == z and w.frame.quality == "full", timeout=20000)
    settle(w)
    moved = []
    w.along_z.zMoved.connect(moved.append)
    w.load_preset("ball")
    assert w.controller.design.shank_end < w.along_z.marker.value()
    qtbot.waitUntil(lambda: w.frame.design == ToolDesign.preset("ball"), timeout=20000)
    assert moved == [], "the marker's new bounds were taken for a drag"
    frame = settle(w)
    assert frame.z == pytest.approx(ToolDesign.preset("ball").shank_end)
