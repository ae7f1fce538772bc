"""Colours and pens shared by the plots (light theme, colour-blind-safe Okabe-Ito palette)."""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import Qt

BACKGROUND = "#ffffff"
FOREGROUND = "#303030"
COLORS = {
    "ix": "#0072B2",
    "iy": "#E69F00",
    "i1": "#009E73",
    "i2": "#D55E00",
    "approx": "#555555",
    "section": "#0072B2",
    "control": "#CC79A7",
    "points": "#303030",
    "highlight": "#D55E00",
    "envelope": "#9E9E9E",
}


def configure() -> None:
    """Global pyqtgraph options: white background, antialiasing."""
    pg.setConfigOptions(background=BACKGROUND, foreground=FOREGROUND, antialias=True)


def pen(name: str, width: float = 2.0, dashed: bool = False):
    """A cosmetic pen of colour ``name`` (a key of `COLORS` or a colour string)."""
    style = Qt.PenStyle.DashLine if dashed else Qt.PenStyle.SolidLine
    return pg.mkPen(COLORS.get(name, name), width=width, style=style)


def plot_widget(title: str, x_label: str, y_label: str) -> pg.PlotWidget:
    """A PlotWidget with a title, axis labels, grid and a legend."""
    widget = pg.PlotWidget()
    item = widget.getPlotItem()
    item.setTitle(title, size="10pt")
    item.setLabel("bottom", x_label)
    item.setLabel("left", y_label)
    item.showGrid(x=True, y=True, alpha=0.2)
    item.addLegend(offset=(-10, 10), labelTextSize="8pt")
    widget.setMinimumSize(260, 200)
    return widget
