"""Section view: the section at the chosen z with its flute's control points.

Shown: the outline, the core circle r0, points A-F of one gap, the flute NURBS control
polygon with draggable P1-P6, the constraint lines, the principal axes, and area / i1 / i2 in
the legend.

P1, P4, P5, P6 slide along their constraint lines (`flute.FluteProfile.constraint`), P2 and P3
move freely; a drag edits the design through `section.flute.control_point_fields`, like a slider.
While a drag makes the design invalid the handle turns red (the curve shows the last valid
design); a drag released there snaps the handle back to the last valid design
(`dragRefused` says why), so the handle, the curve and the plots always agree.
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QPainterPath
from PySide6.QtWidgets import QGraphicsPathItem, QVBoxLayout, QWidget

from ...model.end import sections as end_section
from ...model.section import cut as section
from ...model.section import flute
from ...work.frame_parts import placement_matrix, reference_profile_at, to_reference
from ..editing.controller import DesignController
from ..rebuild import Frame
from . import labels, style

POINT_NAMES = ("A", "B", "C", "D", "E", "F")
CONTROL_NAMES = ("P1", "P2", "P3", "P4", "P5", "P6")
_POLYGON_ORDER = ("B", "P6", "P3", "P5", "C", "P4", "P2", "P1", "D")


def _circle(radius: float, n: int = 181) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 2 * math.pi, n)
    return radius * np.cos(t), radius * np.sin(t)


class SectionView(QWidget):
    """The section plot; `show_frame` updates every item in place.

    ``dragRefused(str)``: a handle was released where the design is invalid and went back.
    """

    dragRefused = Signal(str)

    def __init__(self, controller: DesignController, parent: QWidget | None = None):
        super().__init__(parent)
        self.controller = controller
        self._anchors: dict[str, np.ndarray] = {}
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.plot = style.PlotFrame("Section at z", "x [mm]", "y [mm]", legend_columns=4)
        layout.addWidget(self.plot)
        item = self.plot.getPlotItem()
        item.setAspectLocked(True)
        self.fill = QGraphicsPathItem()
        self.fill.setBrush(QBrush(QColor(0, 114, 178, 45)))
        self.fill.setPen(pg.mkPen(None))
        item.addItem(self.fill)
        self.envelope = item.plot(pen=style.pen("envelope", 1, dashed=True))
        self.outline = item.plot(pen=style.pen("section", 2))
        self.major = item.plot(pen=style.pen("i1", 1.5))
        self.minor = item.plot(pen=style.pen("i2", 1.5))
        self.control_polygon = item.plot(pen=style.pen("control", 1, dashed=True))
        self.core = item.plot(pen=style.pen("core", 1.5, style=Qt.PenStyle.DotLine))
        self.constraints = item.plot(pen=style.pen("control", 1, style=Qt.PenStyle.DotLine))
        for curve, name in (
            (self.outline, "section"), (self.envelope, "envelope r(z)"),
            (self.major, "major axis, i1"), (self.minor, "minor axis, i2"),
            (self.control_polygon, "control polygon"), (self.core, "core r0"),
            (self.constraints, "slide lines"),
        ):  # fmt: skip
            self.plot.add_legend(curve, name)
        self.points = pg.ScatterPlotItem(size=7, brush=pg.mkBrush(style.COLORS["points"]))
        item.addItem(self.points)
        label_font = QFont()
        label_font.setPointSize(style.TICK_POINT_SIZE)
        label_font.setBold(True)
        self.point_labels: dict[str, pg.TextItem] = {}
        for name in POINT_NAMES + CONTROL_NAMES:
            color = style.COLORS["control" if name in CONTROL_NAMES else "points"]
            label = pg.TextItem(name, color=color, anchor=(0.5, 0.5))
            label.setFont(label_font)
            item.addItem(label)
            self.point_labels[name] = label
        # thin lines from a point to a label a reader could pair with another point
        self.leaders = item.plot(pen=style.pen("#9a9a9a", 1))
        self.handles: dict[str, pg.TargetItem] = {}
        self._handle_pen = style.pen("control", 1.5)  # a handle's pen but while it is invalid
        for name in CONTROL_NAMES:
            handle = pg.TargetItem(
                size=11,
                symbol="o" if name in ("P2", "P3") else "s",
                pen=self._handle_pen,
                brush=pg.mkBrush("#ffffffd0"),
                hoverBrush=pg.mkBrush(style.COLORS["control"]),
            )
            movement = "freely" if name in ("P2", "P3") else "along its constraint line"
            handle.setToolTip(f"{name}: drag to move it {movement}")
            handle.sigPositionChanged.connect(lambda h, n=name: self._handle_moved(n, h))
            handle.sigPositionChangeFinished.connect(self._handle_released)
            item.addItem(handle)
            self.handles[name] = handle
        # after a zoom or resize, once the view's transform is final
        self._relabel = QTimer(self, singleShot=True, interval=0, timeout=self.place_labels)
        item.getViewBox().sigRangeChanged.connect(lambda *_a: self._relabel.start())
        self._frame: Frame | None = None
        self._dragging: str | None = None  # name of the handle being dragged
        self._radius: float | None = None
        controller.draftCleared.connect(self._draft_cleared)
        controller.designRejected.connect(self._rejected)

    # --- drawing -------------------------------------------------------------------------
    def show_frame(self, frame: Frame) -> None:
        """Draw ``frame``'s section, points, control polygon and principal axes."""
        self._frame = frame
        rings, props = [frame.section], frame.properties
        if end_section.is_clipped(frame.design, frame.z):  # the gash zone: the cut section
            rings, props = end_section.section_at(frame.design, frame.z)
            props = props or section.SectionProperties(*[0.0] * len(section.PROPERTY_FIELDS))
        gap = np.full((1, 2), np.nan)  # between the outline's rings, each closed
        pieces = [p for i, r in enumerate(rings) for p in ([gap] if i else []) + [r, r[:1]]]
        outline = np.vstack(pieces or [gap])
        self.outline.setData(outline[:, 0], outline[:, 1], connect="finite")
        path = QPainterPath()
        path.setFillRule(Qt.FillRule.OddEvenFill)  # holes stay open
        for ring in rings:
            fill = pg.functions.create_qpolygonf(len(ring))  # filled from the array, not per point
            pg.functions.ndarray_from_qpolygonf(fill)[:] = ring
            path.addPolygon(fill)
            path.closeSubpath()
        self.fill.setPath(path)
        poly = frame.section  # the envelope and the frame follow the uncut section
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
        title = f"Section at z = {frame.z:.2f} mm"
        if item.titleLabel.text != title:
            item.setTitle(title, size=style.TITLE_SIZE)
        legend, resized = self.plot.legend, False
        for curve, text in (
            (self.outline, f"A = {props.area:.2f} mm²"),
            (self.major, f"i1 = {props.i1:.1f} mm⁴"),
            (self.minor, f"i2 = {props.i2:.1f} mm⁴"),
        ):
            label = legend.getLabel(curve)
            if label.text != text:
                size = label.minimumSize()  # the text's box, what the legend's layout uses
                label.setText(text)
                resized |= label.minimumSize() != size
        if resized:  # the same sizes keep the legend's layout: no refit
            self.plot.fit_legend()
        self._show_profile(frame)
        if self._radius is None or not math.isclose(radius, self._radius, rel_tol=0.05):
            self._radius = radius  # re-frame only when the tool size changes: keep user zoom
            span = (-1.12 * radius, 1.12 * radius)
            item.getViewBox().setRange(xRange=span, yRange=span, padding=0.02)

    def _show_profile(self, frame: Frame) -> None:
        visible = frame.placement is not None
        labelled = visible and frame.quality == "full"  # placing labels is slow: not per step
        for thing in (self.points, self.control_polygon, self.core, self.constraints):
            thing.setVisible(visible)
        for label in self.point_labels.values():
            label.setVisible(labelled)
        self.leaders.setVisible(labelled)
        for handle in self.handles.values():
            handle.setVisible(visible)
        if not visible:
            return
        at = reference_profile_at(frame.design, frame.placement)
        pts = np.array([at[n] for n in POINT_NAMES])
        self.points.setData(pts[:, 0], pts[:, 1])
        polygon = np.array([at[n] for n in _POLYGON_ORDER])
        self.control_polygon.setData(polygon[:, 0], polygon[:, 1])
        scale = frame.placement[0]
        self.core.setData(*_circle(scale * frame.design.core_radius))
        lines = constraint_lines(frame.design, frame.placement)
        self.constraints.setData(lines[:, 0], lines[:, 1], connect="pairs")
        self._place_handles(at)
        self._anchors = {name: np.asarray(at[name], dtype=float) for name in self.point_labels}
        if labelled:
            self.place_labels()

    def _place_handles(self, at: dict) -> None:
        """Put every handle on its control point ``at[name]`` (section coordinates)."""
        for name, handle in self.handles.items():
            handle.blockSignals(True)
            handle.setPos(*at[name])
            handle.blockSignals(False)
            if handle.pen != self._handle_pen:  # red while dragged to an invalid design
                handle.setPen(self._handle_pen)

    def place_labels(self) -> None:
        """Put each of the labels A-F, P1-P6 beside its point where it overlaps nothing.

        `labels.place` in screen pixels; a label away from its point or nearer to another is
        joined to its own by a thin leader line (`leaders`, `labels.leader_ends`).
        """
        if not self._anchors:
            return
        view = self.plot.getPlotItem().getViewBox()
        if view is None:  # the plot closed (its window closing) before the labels' turn came
            return
        px, py = view.viewPixelSize()
        if not (px > 0 and py > 0):
            return
        names = list(self._anchors)
        scale = np.array([px, -py])  # pixels have y down
        points = np.array([self._anchors[n] for n in names]) / scale
        sizes = np.array(
            [(b.width(), b.height()) for b in (self.point_labels[n].boundingRect() for n in names)]
        )  # pixels: the text ignores zoom
        r = view.viewRect()
        inside = (r.left() / px, -r.bottom() / py, r.right() / px, -r.top() / py)
        boxes = labels.place(points, sizes, inside)
        for name, box in zip(names, boxes, strict=True):
            x, y = (box[:2] + box[2:]) / 2 * scale
            self.point_labels[name].setPos(x, y)
        pairs = labels.leader_ends(points, boxes) * scale
        self.leaders.setData(pairs[:, 0], pairs[:, 1], connect="pairs")

    # --- dragging ------------------------------------------------------------------------
    def _handle_moved(self, name: str, handle: pg.TargetItem) -> None:
        frame = self._frame
        if frame is None or frame.placement is None:
            return
        if self._dragging is None:
            self._dragging = name
            self.controller.begin_drag()
        pos = handle.pos()
        xy = to_reference(frame.placement, (pos.x(), pos.y()))
        self.controller.set_fields(flute.control_point_fields(self.controller.design, name, xy))

    def _handle_released(self, *_args) -> None:
        if self._dragging is None:
            return
        name, self._dragging = self._dragging, None
        error = self.controller.error
        if error is not None:  # back to the last valid design: handle, curve, plots agree
            self.controller.discard_draft()
            self.dragRefused.emit(f"{name} went back to its last valid place: {error}")
        self.controller.end_drag()

    def _rejected(self, _error) -> None:
        """The dragged handle turns red while the design it makes is invalid."""
        if self._dragging is not None:
            self.handles[self._dragging].setPen(style.pen("invalid_handle", 2.5))

    def _draft_cleared(self) -> None:
        """The draft became valid or was discarded: handles back on the current design."""
        frame = self._frame
        if frame is None or frame.placement is None:
            return
        if self._dragging is not None:
            self.handles[self._dragging].setPen(self._handle_pen)
            return  # the handle under the mouse stays there; the next frame follows it
        self._place_handles(reference_profile_at(self.controller.design, frame.placement))

    def move_handle(self, name: str, xy) -> None:
        """Drag control point ``name`` to section coordinates ``xy`` (mm) as one undo step."""
        self.handles[name].setPos(*xy)
        self._handle_released()


def constraint_lines(d, placement: tuple[float, float]) -> np.ndarray:
    """Segments (2k, 2) of the lines P1, P4, P5, P6 slide on, carried to the section (mm).

    Each runs from its origin (`flute.FluteProfile.constraint`) one reference radius along its
    direction, far enough to cover every valid position of the point.
    """
    rot = placement_matrix(placement)
    prof = flute.profile(d)
    ends = []
    for name in CONTROL_NAMES:
        line = prof.constraint(name)
        if line is None:
            continue
        origin, direction = line
        ends += [rot @ origin, rot @ (origin + d.reference_radius * direction)]
    return np.array(ends)
