"""The dock layout, in one table: which docks the window has, where they go, how big.

`DOCKS` lists every dock once; `MainWindow` creates them from it and `apply_default_layout`
(View ▸ Reset layout, and the first start) places and sizes them from it. Adding a dock is one
row: say which window attribute holds its widget, its area, and beside which dock it goes
(split or tabbed). `on_screen`, `Sight` and `when_shown` tell what of a dock can be seen, so
that work is done only for what is (a closed dock, or a tab behind another, computes nothing).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from PySide6.QtCore import QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import QDockWidget, QMainWindow, QTabWidget, QWidget

Area = Qt.DockWidgetArea
Orientation = Qt.Orientation


@dataclass(frozen=True)
class DockSpec:
    """One dock of the main window.

    Attributes
    ----------
    key : str
        Name in ``MainWindow.docks`` and in the saved layout (``dock_<key>``).
    title : str
        Title bar text.
    widget : str
        Attribute of the `MainWindow` that holds the dock's widget.
    area : Qt.DockWidgetArea
        Where it goes.
    beside : str or None
        Key of an earlier dock this one is placed beside (``None``: first in its area).
    orientation : Qt.Orientation or None
        Split from ``beside`` in this direction; ``None``: tabbed with ``beside``.
    share : float
        Its fraction of the split with ``beside``.
    tab_below : int
        Window width (px) below which it is tabbed with ``beside`` instead of split from it.
    """

    key: str
    title: str
    widget: str
    area: Area
    beside: str | None = None
    orientation: Orientation | None = None
    share: float = 0.5
    tab_below: int = 0


DOCKS = (
    DockSpec("parameters", "Parameters", "panel", Area.LeftDockWidgetArea),
    DockSpec("section", "Section", "section_view", Area.RightDockWidgetArea),
    DockSpec(
        "along_z",
        "Inertia along z",
        "along_z",
        Area.RightDockWidgetArea,
        "section",
        Orientation.Vertical,
        0.48,
    ),  # fmt: skip
    DockSpec("versus", "Inertia versus a parameter", "versus", Area.BottomDockWidgetArea),
    DockSpec(
        "spline",
        "Edge spline",
        "spline",
        Area.BottomDockWidgetArea,
        "versus",
        Orientation.Horizontal,
        0.45,
        tab_below=1500,
    ),  # fmt: skip
    DockSpec("cutting", "Cutting", "cutting", Area.BottomDockWidgetArea, "versus"),  # tabbed
)


def panel_width(window_width: int) -> int:
    """Width of the left (parameter) area in pixels."""
    return 340 if window_width >= 1500 else 320


def right_width(window_width: int) -> int:
    """Width of the right (section, inertia along z) area in pixels."""
    return int(0.3 * window_width)


def bottom_height(window_height: int) -> int:
    """Height of the bottom (versus plot, edge spline) area in pixels.

    At least 330: below that its plot's axes, title and legend leave no room for the data.
    """
    return max(int(0.36 * window_height), 330)


def create_docks(w: QMainWindow) -> dict[str, QDockWidget]:
    """One `QDockWidget` per `DOCKS` row around the window's widgets, in their areas."""
    docks = {}
    for spec in DOCKS:
        dock = QDockWidget(spec.title, w)
        dock.setObjectName(f"dock_{spec.key}")
        dock.setWidget(getattr(w, spec.widget))
        w.addDockWidget(spec.area, dock)
        docks[spec.key] = dock
    return docks


def apply_default_layout(w: QMainWindow, docks: dict[str, QDockWidget]) -> None:
    """Place and size every dock of `DOCKS` for the window's current size.

    Parameters on the left; section over inertia along z on the right; the versus plot and
    the edge-spline table below the viewport (tabbed in a narrow window). The viewport gets
    what is left, the largest share.
    """
    width, height = max(w.width(), 1200), max(w.height(), 760)
    for spec in DOCKS:  # 1. every dock in its area, shown
        dock = docks[spec.key]
        dock.setFloating(False)
        w.addDockWidget(spec.area, dock)
        dock.show()
    tabbed = []
    for spec in DOCKS:  # 2. beside its neighbour: split or tabbed
        if spec.beside is None:
            continue
        if spec.orientation is None or width < spec.tab_below:
            w.tabifyDockWidget(docks[spec.beside], docks[spec.key])
            tabbed.append(spec.beside)
        else:
            w.splitDockWidget(docks[spec.beside], docks[spec.key], spec.orientation)
    for key in tabbed:
        docks[key].raise_()
    w.setCorner(Qt.Corner.BottomRightCorner, Area.RightDockWidgetArea)
    w.setCorner(Qt.Corner.BottomLeftCorner, Area.LeftDockWidgetArea)
    # 3. sizes: the areas, then each split
    firsts = {spec.area: docks[spec.key] for spec in reversed(DOCKS) if spec.beside is None}
    horizontal, vertical = Orientation.Horizontal, Orientation.Vertical
    left, right = panel_width(width), right_width(width)
    w.resizeDocks(
        [firsts[Area.LeftDockWidgetArea], firsts[Area.RightDockWidgetArea]],
        [left, right],
        horizontal,
    )
    w.resizeDocks([firsts[Area.BottomDockWidgetArea]], [bottom_height(height)], vertical)
    for spec in DOCKS:
        if spec.orientation is None or width < spec.tab_below:
            continue
        span = width - left - right if spec.orientation == horizontal else height - 60
        mine = int(spec.share * span)
        w.resizeDocks([docks[spec.beside], docks[spec.key]], [span - mine, mine], spec.orientation)


def on_screen(widget: QWidget) -> bool:
    """Whether some of ``widget`` can be seen.

    Its window is shown, its dock neither closed nor a tab behind another, its page of a
    `QTabWidget` the current one.
    """
    return widget.isVisible() and not widget.visibleRegion().isEmpty()


class Sight(QObject):
    """Follows whether ``widget`` is `on_screen`: ``changed(bool)`` when that changes.

    Every change of its docks (``visibilityChanged``, ``topLevelChanged``) and tab widgets
    (``currentChanged``) up to the window is looked at on the next event-loop turn, once the
    layout has placed the widget (the signals' own flags do not say, e.g. when a dock floats).
    """

    changed = Signal(bool)

    def __init__(self, widget: QWidget):
        super().__init__(widget)
        self.widget = widget
        self.shown = on_screen(widget)
        parent = widget
        while parent is not None:
            if isinstance(parent, QDockWidget):
                parent.visibilityChanged.connect(self._later)
                parent.topLevelChanged.connect(self._later)
            elif isinstance(parent, QTabWidget):
                parent.currentChanged.connect(self._later)
            parent = parent.parentWidget()

    def _later(self, *_args) -> None:
        QTimer.singleShot(0, self, self._look)

    def _look(self) -> None:
        shown = on_screen(self.widget)
        if shown != self.shown:
            self.shown = shown
            self.changed.emit(shown)


def when_shown(widget: QWidget, callback: Callable[[], None]) -> Sight:
    """Call ``callback()`` each time ``widget`` comes on screen (`Sight`)."""
    sight = Sight(widget)
    sight.changed.connect(lambda shown: shown and callback())
    return sight
