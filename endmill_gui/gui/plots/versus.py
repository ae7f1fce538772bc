"""Inertia versus a parameter: i1 and i2 of the reference section for a sweep of one field.

By default the flute count 2..8 (the thesis's Table 4.1) as bars, the current design's bar
highlighted; a combo box picks any other numeric field (the rake angle gives Table 5.1), drawn
as lines with the current value marked. Invalid sweep values leave a gap and list their reason
in the tooltip.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Signal
from PySide6.QtWidgets import QComboBox, QHBoxLayout, QLabel, QVBoxLayout, QWidget

from ...model import ToolDesign
from ..rebuild import Frame
from . import style

_BAR_WIDTH = 0.38


class VersusPlot(QWidget):
    """Bars (whole-number fields) or lines (others) of i1, i2 versus the swept field."""

    fieldChosen = Signal(str)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        row = QHBoxLayout()
        row.setContentsMargins(6, 2, 6, 0)
        row.addWidget(QLabel("Sweep:"))
        self.combo = QComboBox()
        for name in ToolDesign.numeric_field_names():
            info = ToolDesign.field_info(name)
            symbol = f" {info.symbol}" if info.symbol else ""
            self.combo.addItem(f"{info.label}{symbol}", name)
        self.combo.setCurrentIndex(self.combo.findData("flutes"))
        self.combo.currentIndexChanged.connect(
            lambda _i: self.fieldChosen.emit(self.combo.currentData())
        )
        row.addWidget(self.combo, 1)
        layout.addLayout(row)
        self.plot = style.plot_widget("Inertia versus flutes", "flutes n", "I [mm⁴]")
        layout.addWidget(self.plot)
        item = self.plot.getPlotItem()
        self.bars_i1 = pg.BarGraphItem(x=[], height=[], width=_BAR_WIDTH, name="i1 (major)")
        self.bars_i2 = pg.BarGraphItem(x=[], height=[], width=_BAR_WIDTH, name="i2 (minor)")
        item.addItem(self.bars_i1)
        item.addItem(self.bars_i2)
        self.line_i1 = item.plot(pen=style.pen("i1"), symbol="o", symbolSize=5)
        self.line_i2 = item.plot(pen=style.pen("i2"), symbol="o", symbolSize=5)
        self.current = pg.ScatterPlotItem(
            size=13, symbol="o", pen=pg.mkPen(style.COLORS["highlight"], width=2.5), brush=None
        )
        item.addItem(self.current)
        self.highlight_x: float | None = None
        self.data: dict | None = None

    @property
    def field(self) -> str:
        """Name of the swept field."""
        return self.combo.currentData()

    def show_frame(self, frame: Frame) -> None:
        """Redraw from ``frame.sweep`` (kept from the last full frame during a drag)."""
        sweep = frame.sweep
        if sweep is None or sweep["field"] != self.field:
            return
        self.data = sweep
        d, name = frame.design, sweep["field"]
        info = ToolDesign.field_info(name)
        x, i1, i2 = sweep["values"], sweep["i1"], sweep["i2"]
        value = getattr(d, name)
        item = self.plot.getPlotItem()
        unit = f" [{'°' if info.unit == 'deg' else info.unit}]" if info.unit else ""
        item.setLabel("bottom", f"{info.label} {info.symbol}{unit}".replace("  ", " "))
        item.setTitle(f"Reference-section inertia versus {info.label.lower()}", size="10pt")
        bars = info.integer
        for thing in (self.bars_i1, self.bars_i2):
            thing.setVisible(bars)
        for thing in (self.line_i1, self.line_i2):
            thing.setVisible(not bars)
        self.highlight_x = None
        if value is not None:
            self.highlight_x = float(value)
        if bars:
            current = np.isclose(x, value) if value is not None else np.zeros(len(x), bool)
            self.bars_i1.setOpts(
                x=x - _BAR_WIDTH / 2, height=np.nan_to_num(i1), width=_BAR_WIDTH,
                brushes=[pg.mkBrush(style.COLORS["i1"] if not c else "#7fd6bc") for c in current],
                pens=[pg.mkPen(style.COLORS["highlight"], width=3) if c else pg.mkPen(None)
                      for c in current],
            )  # fmt: skip
            self.bars_i2.setOpts(
                x=x + _BAR_WIDTH / 2, height=np.nan_to_num(i2), width=_BAR_WIDTH,
                brushes=[pg.mkBrush(style.COLORS["i2"] if not c else "#f2a77a") for c in current],
                pens=[pg.mkPen(style.COLORS["highlight"], width=3) if c else pg.mkPen(None)
                      for c in current],
            )  # fmt: skip
            self.current.setData([], [])
        else:
            self.line_i1.setData(x, i1, connect="finite")
            self.line_i2.setData(x, i2, connect="finite")
            at = np.interp(value, x, i2) if value is not None else np.nan
            self.current.setData(
                [value] if value is not None else [], [at] if np.isfinite(at) else []
            )
        bad = [f"{v:g}: {e}" for v, e in zip(x, sweep["errors"], strict=True) if e]
        self.plot.setToolTip("Invalid values:\n" + "\n".join(bad) if bad else "")
        top = np.nanmax(np.concatenate([i1, i2, [1.0]]))
        if bars:
            item.setRange(xRange=(x.min() - 0.7, x.max() + 0.7), yRange=(0, 1.3 * top))
        else:
            item.enableAutoRange()

    def highlighted_bar(self) -> float | None:
        """x of the highlighted bar (the current value of the swept whole-number field)."""
        if not self.bars_i1.isVisible() or self.data is None:
            return None
        return self.highlight_x
