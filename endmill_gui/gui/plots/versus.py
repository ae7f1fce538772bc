"""Inertia versus a parameter: i1 and i2 of the reference section for a sweep of one field.

By default the flute count 2..8 (the thesis's Table 4.1) as bars, the current design's bar
highlighted; a combo box picks any other numeric field that shapes the reference section (the
rake angle gives Table 5.1; `section_fields`), drawn as lines with the current value marked.
The range (from, to, steps) is editable and always takes in the current value. The 80 % rule
of thumb π(0.8·R_K)⁴/4 (ch. 1.4) is dashed. Values where the design is invalid show as a grey
hatched gap; hovering over one shows its `DesignError` message.
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPointF, Signal
from PySide6.QtWidgets import (
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QSpinBox,
    QToolTip,
    QVBoxLayout,
    QWidget,
)

from ...model import DesignError, ToolDesign
from ...model.section import flute
from ...work.sweeps import SweepSpec, default_range, sweep
from ..rebuild import Frame
from . import style

DEFAULT_FIELD = "flutes"  # the thesis's Table 4.1: the field swept as the window opens
_BAR_WIDTH = 0.38


def section_fields(d: ToolDesign | None = None) -> tuple[str, ...]:
    """The numeric fields that change the reference section of ``d`` (default design).

    A field is left out when a change of it (one step either way that gives a valid design)
    leaves `section.flute.reference_polygon` as it was: the helix, the edge law's and the spline's
    settings, the neck and the shank shape the tool, not the section at R_K, so their line
    would be flat. A field whose every change is invalid is kept.
    """
    d = ToolDesign() if d is None else d
    reference = flute.reference_polygon(d)
    kept = []
    for name in ToolDesign.numeric_field_names():
        info = ToolDesign.field_info(name)
        value = getattr(d, name)
        if value is None:
            kept.append(name)  # automatic control points shape the flute
            continue
        delta = max(info.step, 0.05 * abs(value))
        changed = None
        for candidate in (value + delta, value - delta):
            try:
                changed = d.with_changes(**{name: int(candidate) if info.integer else candidate})
                break
            except DesignError:
                continue
        if changed is None:
            kept.append(name)
            continue
        polygon = flute.reference_polygon(changed)
        if polygon.shape != reference.shape or not np.allclose(polygon, reference, atol=1e-12):
            kept.append(name)
    return tuple(kept)


class VersusPlot(QWidget):
    """Bars (whole-number fields) or lines (others) of i1, i2 versus the swept field.

    ``fieldChosen(str)``: another field, or another range, to sweep.
    """

    fieldChosen = Signal(str)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        row = QHBoxLayout()
        row.setContentsMargins(6, 4, 6, 0)
        row.addWidget(QLabel("Sweep:"))
        self.combo = style.field_combo(section_fields(), DEFAULT_FIELD)
        self.combo.setToolTip(
            "Fields that shape the reference section; the others (helix, neck, shank, spline"
            " settings…) leave it unchanged, so they are not offered"
        )
        self.combo.currentIndexChanged.connect(self._field_changed)
        row.addWidget(self.combo, 1)
        self.start, self.stop = QDoubleSpinBox(), QDoubleSpinBox()
        self.steps = QSpinBox()
        self.steps.setRange(2, 101)
        for label, box, tip in (
            ("from", self.start, "First value of the sweep"),
            ("to", self.stop, "Last value of the sweep (the current value is always included)"),
            ("steps", self.steps, "Number of values (whole-number fields: one per number)"),
        ):
            box.setKeyboardTracking(False)
            box.setToolTip(tip)
            box.valueChanged.connect(self._range_edited)
            row.addWidget(QLabel(label))
            row.addWidget(box)
        self._custom: tuple[float, float, int] | None = None  # the user's range, if any
        self._ranged: tuple | None = None  # what the spin boxes show (`_show_range`)
        layout.addLayout(row)
        # its title names the field swept once the first study is in
        self.plot = style.PlotFrame("Inertia versus flutes: computing…", "Flutes n", "I [mm⁴]", 3)
        layout.addWidget(self.plot)
        item = self.plot.getPlotItem()
        # 1. the current value's band behind everything, invalid values' hatched gaps
        self.band = pg.BarGraphItem(
            x=[], height=[], width=0.9, brush=pg.mkBrush(style.COLORS["highlight"] + "80"),
            pen=pg.mkPen(None),
        )  # fmt: skip
        self.invalid = pg.BarGraphItem(
            x=[], height=[], width=0.9, brush=style.hatch_brush(),
            pen=pg.mkPen(style.COLORS["invalid"], width=1),
        )  # fmt: skip
        item.addItem(self.band)
        item.addItem(self.invalid)
        # 2. the data: bars for whole-number fields, lines for the others
        self.bars_i1 = pg.BarGraphItem(
            x=[], height=[], width=_BAR_WIDTH, brush=pg.mkBrush(style.COLORS["i1"])
        )
        self.bars_i2 = pg.BarGraphItem(
            x=[], height=[], width=_BAR_WIDTH, brush=pg.mkBrush(style.COLORS["i2"])
        )
        item.addItem(self.bars_i1)
        item.addItem(self.bars_i2)
        self.line_i1 = item.plot(
            pen=style.pen("i1"), symbol="o", symbolSize=6, symbolBrush=style.COLORS["i1"],
            symbolPen=None,
        )  # fmt: skip
        self.line_i2 = item.plot(
            pen=style.pen("i2"), symbol="o", symbolSize=6, symbolBrush=style.COLORS["i2"],
            symbolPen=None,
        )  # fmt: skip
        self.approx = item.plot(pen=style.pen("approx", 1.5, dashed=True))
        self.current = pg.ScatterPlotItem(
            size=14, symbol="o", pen=pg.mkPen(style.COLORS["current"], width=2.5), brush=None
        )
        item.addItem(self.current)
        # legend samples: the bars' and lines' entries are the same colours
        self.plot.add_legend(self.line_i1, "i1 (major)")
        self.plot.add_legend(self.line_i2, "i2 (minor)")
        self.plot.add_legend(self.approx, "π(0.8 R_K)⁴/4")
        self.plot.add_legend(self.band, "current design")
        self.plot.add_legend(self.invalid, "invalid")
        self.plot.scene().sigMouseMoved.connect(self._hover)
        self.highlight_x: float | None = None
        self.data: dict | None = None
        self._shown: tuple | None = None  # (sweep, current value, rule of thumb) drawn
        self._titled: str | None = None  # the field the title and the axis labels name

    @property
    def field(self) -> str:
        """Name of the swept field."""
        return self.combo.currentData()

    def sweep(self, d: ToolDesign) -> SweepSpec:
        """What to sweep for ``d``: the field over the user's range, or its default range."""
        start, stop, steps = self._custom or default_range(d, self.field)
        return sweep(d, self.field, start, stop, steps)

    def _field_changed(self, _index: int) -> None:
        self._custom = None
        self.fieldChosen.emit(self.field)

    def _range_edited(self, _value) -> None:
        self._custom = (self.start.value(), self.stop.value(), self.steps.value())
        self.fieldChosen.emit(self.field)

    def _show_range(self, name: str, values: np.ndarray) -> None:
        """The spin boxes show the range swept (without emitting); set only when it changed."""
        shown = (name, float(values.min()), float(values.max()), len(values), self._custom)
        if shown == self._ranged:
            return  # a spin box set again repaints, and the window's layout with it
        self._ranged = shown
        info = ToolDesign.field_info(name)
        for box in (self.start, self.stop, self.steps):
            box.blockSignals(True)
        for box in (self.start, self.stop):
            box.setDecimals(0 if info.integer else info.decimals)
            box.setRange(info.minimum, info.maximum)
            box.setSingleStep(info.step)
            box.setSuffix(f" {style.unit_text(info.unit)}" if info.unit else "")
        self.start.setValue(float(values.min()))
        self.stop.setValue(float(values.max()))
        self.steps.setEnabled(not info.integer)
        if self._custom is None:
            self.steps.setValue(len(values))
        for box in (self.start, self.stop, self.steps):
            box.blockSignals(False)

    def show_frame(self, frame: Frame) -> None:
        """Redraw from ``frame.sweep`` (kept from the last full frame during a drag).

        Nothing is redrawn when the plot shows it already: the same sweep (the rebuilder keeps
        one object per sweep), the same current value and the same rule of thumb.
        """
        sweep = frame.sweep
        if sweep is None or sweep["field"] != self.field:
            return
        d, name = frame.design, sweep["field"]
        x, i1, i2 = sweep["values"], sweep["i1"], sweep["i2"]
        bad = np.array([bool(e) for e in sweep["errors"]])
        value = getattr(d, name)
        approx = _rule_of_thumb(d, name, x, ~bad)
        shown = self._shown
        if (
            shown is not None
            and shown[0] is sweep
            and shown[1] == value
            and np.array_equal(shown[2], approx, equal_nan=True)
        ):
            return
        self._shown = (sweep, value, approx)
        self.data = sweep
        self._show_range(name, x)
        info = ToolDesign.field_info(name)
        item = self.plot.getPlotItem()
        if self._titled != name:
            self._titled = name
            unit = f" [{style.unit_text(info.unit)}]" if info.unit else ""
            self.plot.set_labels(f"{info.label} {info.symbol}{unit}".replace("  ", " "), "I [mm⁴]")
            item.setTitle(f"Inertia at R_K versus {info.label.lower()}", size=style.TITLE_SIZE)
        bars = info.integer
        for thing in (self.bars_i1, self.bars_i2):
            thing.setVisible(bars)
        for thing in (self.line_i1, self.line_i2):
            thing.setVisible(True)
        self.highlight_x = None if value is None else float(value)
        top = 1.15 * np.nanmax(np.concatenate([i1, i2, [1.0]]))
        spacing = float(np.min(np.diff(x))) if len(x) > 1 else 1.0
        if bars:
            current = np.isclose(x, value) if value is not None else np.zeros(len(x), bool)
            edge = [pg.mkPen(style.COLORS["current"], width=2.5) if c else pg.mkPen(None)
                    for c in current]  # fmt: skip
            for bar, values, offset, key in (
                (self.bars_i1, i1, -_BAR_WIDTH / 2, "i1"), (self.bars_i2, i2, _BAR_WIDTH / 2, "i2"),
            ):  # fmt: skip
                bar.setOpts(
                    x=x + offset, height=np.nan_to_num(values), width=_BAR_WIDTH, pens=edge,
                    brushes=[pg.mkBrush(style.COLORS[key])] * len(x),
                )  # fmt: skip
            for line in (self.line_i1, self.line_i2):
                line.setData([], [])  # bars carry the data; the lines only give legend samples
            self.current.setData([], [])
        else:
            self.line_i1.setData(x, i1, connect="finite")
            self.line_i2.setData(x, i2, connect="finite")
            at = np.interp(value, x, i2) if value is not None else np.nan
            self.current.setData(
                [value] if value is not None and np.isfinite(at) else [],
                [at] if np.isfinite(at) else [],
            )
        band_x = [] if self.highlight_x is None else [self.highlight_x]
        band_width = 0.96 if bars else 0.35 * spacing
        self.band.setOpts(x=band_x, height=[top] * len(band_x), width=band_width)
        self.invalid.setOpts(
            x=x[bad], height=np.full(int(bad.sum()), top), width=0.9 * spacing if not bars else 0.9
        )
        self.approx.setData(x, approx, connect="finite")
        self.plot.setToolTip("")
        if bars:
            item.setRange(xRange=(x.min() - 0.7, x.max() + 0.7), yRange=(0, top), padding=0)
        else:
            item.setRange(xRange=(x.min() - 0.5 * spacing, x.max() + 0.5 * spacing),
                          yRange=(0, top), padding=0)  # fmt: skip

    def reason_at(self, x: float) -> str:
        """What the plot shows at swept value ``x``: the values, or why that design is invalid."""
        if self.data is None or not len(self.data["values"]):
            return ""
        values = self.data["values"]
        k = int(np.argmin(np.abs(values - x)))
        spacing = float(np.min(np.diff(values))) if len(values) > 1 else 1.0
        if abs(values[k] - x) > 0.5 * spacing:
            return ""
        if self.data["errors"][k]:
            return f"{values[k]:g}: invalid design — {self.data['errors'][k]}"
        return (
            f"{values[k]:g}: i1 = {self.data['i1'][k]:.1f} mm⁴, i2 = {self.data['i2'][k]:.1f} mm⁴"
        )

    def _hover(self, pos: QPointF) -> None:
        view = self.plot.getPlotItem().getViewBox()
        if not view.sceneBoundingRect().contains(pos):
            return
        text = self.reason_at(view.mapSceneToView(pos).x())
        if text != self.plot.toolTip():
            self.plot.setToolTip(text)
            if text:
                QToolTip.showText(self.plot.mapToGlobal(pos.toPoint()), text, self.plot)

    def highlighted_bar(self) -> float | None:
        """x of the highlighted bar (the current value of the swept whole-number field)."""
        if not self.bars_i1.isVisible() or self.data is None:
            return None
        return self.highlight_x


def _rule_of_thumb(d: ToolDesign, name: str, values: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """π(0.8·R_K)⁴/4 (mm⁴, thesis ch. 1.4) of ``d`` with ``name`` at each value; NaN if invalid.

    ``valid`` (bool per value) is what the sweep found. R_K = D/2 changes with the diameter
    only: another swept field leaves ``d``'s, with no design to validate per value (on the UI
    thread).
    """
    out = np.full(len(values), math.nan)
    for k in np.flatnonzero(valid):
        radius = (
            d.with_changes(diameter=float(values[k])).reference_radius
            if name == "diameter"
            else d.reference_radius
        )
        out[k] = math.pi * (0.8 * radius) ** 4 / 4
    return out
