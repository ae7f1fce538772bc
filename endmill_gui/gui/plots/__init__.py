"""pyqtgraph docks: section view, inertia along z, inertia versus a parameter, edge spline."""

from .along_z import AlongZPlot
from .section_view import SectionView
from .spline_panel import SplinePanel
from .versus import VersusPlot

__all__ = ["AlongZPlot", "SectionView", "SplinePanel", "VersusPlot"]
