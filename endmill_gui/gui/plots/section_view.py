"""Section view: the section at the chosen z with its flute's control points.

Shown: the outline, points A-F of one gap, the flute NURBS control polygon with draggable
P1-P6, the principal axes, and area / i1 / i2 in the legend.

P1, P4, P5, P6 slide along their constraint lines (`flute.FluteProfile.constraint`), P2 and P3
move freely; a drag edits the design through `flute.control_point_fields`, like a slider.
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPointF
from PySide6.QtGui import QBrush, QColor, QPolygonF
from PySide6.QtWidgets import QGraphicsPolygonItem, QVBoxLayout, QWidget

from ...model import flute
from ..controller import DesignController
from ..rebuild import Frame, reference_profile_at, to_reference
from . import style

POINT_NAMES = ("A", "B", "C", "D", "E", "F")
CONTROL_NAMES = ("P1", "P2", "P3", "P4", "P5", "P6")
_POLYGON_ORDER = ("B", "P6", "P3", "P5", "C", "P4", "P2", "P1", "D")


def _circle(radius: float, n: int = 181) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 2 * math.pi, n)
    return radius * np.cos(t), radius * np.sin(t)


class SectionView(QWidget):
    """The section plot; `show_frame` updates every item in place."""

    def __init__(self, controller: DesignController, parent: QWidget | None = None):
        super().__init__(parent)
        self.controller = controller
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.plot = style.plot_widget("Section at z", "x [mm]", "y [mm]")
        self.plot.setAspectLocked(True)
        layout.addWidget(self.plot)
        item = self.plot.getPlotItem()
        self.fill = QGraphicsPolygonItem()
        self.fill.setBrush(QBrush(QColor(0, 114, 178, 45)))
        self.fill.setPen(pg.mkPen(None))
        item.addItem(self.fill)
        self.envelope = item.plot(pen=style.pen("envelope", 1, dashed=True), name="envelope r(z)")
        self.outline = item.plot(pen=style.pen("section", 2), name="section")
        self.major = item.plot(pen=style.pen("i1", 1.5), name="major axis")
        self.minor = item.plot(pen=style.pen("i2", 1.5), name="minor axis")
        self.control_polygon = item.plot(
            pen=style.pen("control", 1, dashed=True), name="NURBS control polygon"
        )
        self.points = pg.ScatterPlotItem(size=7, brush=pg.mkBrush(style.COLORS["points"]))
        item.addItem(self.points)
        self.point_labels = {}
        for name in POINT_NAMES:
            label = pg.TextItem(name, color=style.COLORS["points"], anchor=(0.5, 1.2))
            item.addItem(label)
            self.point_labels[name] = label
        self.handles: dict[str, pg.TargetItem] = {}
        for name in CONTROL_NAMES:
            handle = pg.TargetItem(
                size=11,
                symbol="o" if name in ("P2", "P3") else "s",
                pen=style.pen("control", 1.5),
                brush=pg.mkBrush("#ffffffd0"),
                hoverBrush=pg.mkBrush(style.COLORS["control"]),
                label=name,
                labelOpts={"color": style.COLORS["control"], "offset": (8, -8)},
            )
            handle.sigPositionChanged.connect(lambda h, n=name: self._handle_moved(n, h))
            handle.sigPositionChangeFinished.connect(self._handle_released)
            item.addItem(handle)
            self.handles[name] = handle
        self._frame: Frame | None = None
        self._dragging = False
        self._radius: float | None = None

    # --- drawing -------------------------------------------------------------------------
    def show_frame(self, frame: Frame) -> None:
        """Draw ``frame``'s section, points, control polygon and principal axes."""
        self._frame = frame
        poly, props = frame.section, frame.properties
        closed = np.vstack([poly, poly[:1]])
        self.outline.setData(closed[:, 0], closed[:, 1])
        self.fill.setPolygon(QPolygonF([QPointF(x, y) for x, y in poly]))
        radius = float(np.max(np.hypot(poly[:, 0], poly[:, 1])))
        self.envelope.setData(*_circle(radius))
        length = 1.1 * radius
        for curve, angle in ((self.major, props.angle), (self.minor, props.angle + math.pi / 2)):
            c, s = math.cos(angle), math.sin(angle)
            curve.setData(
                [props.cx - length * c, props.cx + length * c],
                [props.cy - length * s, props.cy + length * s],
            )
        item = self.plot.getPlotItem()
        item.setTitle(f"Section at z = {frame.z:.2f} mm", size="10pt")
        legend = item.legend
        legend.getLabel(self.outline).setText(f"section, area {props.area:.2f} mm²")
        legend.getLabel(self.major).setText(f"major axis, i1 = {props.i1:.1f} mm⁴")
        legend.getLabel(self.minor).setText(f"minor axis, i2 = {props.i2:.1f} mm⁴")
        self._show_profile(frame)
        if self._radius is None or not math.isclose(radius, self._radius, rel_tol=0.05):
            self._radius = radius  # re-frame only when the tool size changes: keep user zoom
            span = (-1.08 * radius, 1.08 * radius)
            item.getViewBox().setRange(xRange=span, yRange=span, padding=0.02)

    def _show_profile(self, frame: Frame) -> None:
        visible = frame.placement is not None
        for thing in (self.points, self.control_polygon, *self.point_labels.values()):
            thing.setVisible(visible)
        for handle in self.handles.values():
            handle.setVisible(visible)
        if not visible:
            return
        at = reference_profile_at(frame.design, frame.placement)
        pts = np.array([at[n] for n in POINT_NAMES])
        self.points.setData(pts[:, 0], pts[:, 1])
        for name in POINT_NAMES:
            self.point_labels[name].setPos(*at[name])
        polygon = np.array([at[n] for n in _POLYGON_ORDER])
        self.control_polygon.setData(polygon[:, 0], polygon[:, 1])
        for name, handle in self.handles.items():
            handle.blockSignals(True)
            handle.setPos(*at[name])
            handle.blockSignals(False)

    # --- dragging ------------------------------------------------------------------------
    def _handle_moved(self, name: str, handle: pg.TargetItem) -> None:
        frame = self._frame
        if frame is None or frame.placement is None:
            return
        if not self._dragging:
            self._dragging = True
            self.controller.begin_drag()
        pos = handle.pos()
        xy = to_reference(frame.placement, (pos.x(), pos.y()))
        self.controller.set_fields(flute.control_point_fields(self.controller.design, name, xy))

    def _handle_released(self, *_args) -> None:
        if self._dragging:
            self._dragging = False
            self.controller.end_drag()

    def move_handle(self, name: str, xy) -> None:
        """Drag control point ``name`` to section coordinates ``xy`` (mm) as one undo step."""
        handle = self.handles[name]
        self.controller.begin_drag()
        self._dragging = True
        handle.setPos(*xy)
        self._handle_released()
