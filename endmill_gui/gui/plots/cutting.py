"""The Cutting dock's plots: forces and torque over one revolution, deflection and stress along z.

Every number comes from `mechanics.analyse` (a `CutAnalysis`); the plots are updated in place.
The 0.8·D cylinder's deflection (the shop-floor rule, thesis ch. 1.4) is dashed beside the
tool's own.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QGridLayout, QLabel, QProgressBar, QTabWidget, QWidget

from ...mechanics import CutAnalysis
from ...mechanics.units import power_text, three_digits
from . import style
from .cutting_versus import CuttingVersus

STALE_COLOR = "#8a8a8a"
NO_EDGE_TEXT = "no cutting edge in the cut: a deeper a_p or a wider a_e reaches the edges"
STALE_TEXT = "for the released design: the new numbers come when it is analysed"
TORSION_TEXT = "torsion: J of the section by finite elements…"
ANALYSIS_TEXT = "analysing the cut: forces, deflection and stress…"
FORCE_CURVES = (
    ("fx", "Fx (feed)", "#0072B2"),
    ("fy", "Fy (normal)", "#E69F00"),
    ("fz", "Fz (axial)", "#009E73"),
    ("resultant", "|F|", "#000000"),
)


def key_numbers(a: CutAnalysis) -> str:
    """The dock's key numbers, one per line (N, µm, MPa, mm, N·m, W or kW).

    A cut that reaches no cutting edge (a ball's tip below a shallow a_p, outside a narrow
    a_e) says so first.
    """
    lines = [NO_EDGE_TEXT] if a.peak_force == 0.0 else []
    lines += [
        f"peak force {a.peak_force:.1f} N",
        f"max tip deflection {1e3 * a.max_tip_deflection:.2f} µm",
        f"wall form error up to {1e3 * np.abs(a.form_error).max():.2f} µm",
        f"max bending stress {a.max_stress:.1f} MPa at z = {a.z_max_stress:.1f} mm",
        (
            f"D_eq/D = {a.equivalent_ratio:.3f} (rule 0.8)"
            if math.isfinite(a.equivalent_ratio)
            else "D_eq/D: none, no tip deflection to match (rule 0.8)"
        ),
        f"peak torque {three_digits(np.abs(a.forces.torque).max())} N·m",
        f"mean power {power_text(a.forces.power.mean())}",
    ]
    if a.twist is not None:
        lines += [
            f"max shear stress {a.max_shear_stress:.2f} MPa at z = {a.z_max_shear_stress:.1f} mm",
            f"tip twist {1e3 * abs(a.twist):.3f} mrad",
        ]
    return "\n".join(lines)


class CuttingPlot(QWidget):
    """Four plots (as tabs) and the key numbers of one `CutAnalysis`, and the cut versus a field."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        grid = QGridLayout(self)
        grid.setContentsMargins(0, 0, 0, 0)
        self.forces = style.PlotFrame("Forces, one revolution", "cutter angle φ [°]", "F [N]", 4)
        self.torque = style.PlotFrame("Torque", "φ [°]", "T [N·m]", 1)
        self.deflection = style.PlotFrame("Tool deflection along z", "z [mm]", "δ [µm]", 3)
        self.stress = style.PlotFrame("Largest stress along z", "z [mm]", "σ, τ [MPa]", 2)
        self.plots = (self.forces, self.torque, self.deflection, self.stress)
        for plot in self.plots:  # let the window stay 1400 px wide
            plot.setMinimumSize(120, 150)
        self.curves = {}
        for key, label, color in FORCE_CURVES:
            self.curves[key] = self.forces.getPlotItem().plot(pen=style.pen(color))
            self.forces.add_legend(self.curves[key], label)
        self.curves["torque"] = self.torque.getPlotItem().plot(pen=style.pen("#CC79A7"))
        self.torque.add_legend(self.curves["torque"], "torque")
        self.curves["tool"] = self.deflection.getPlotItem().plot(pen=style.pen("#0072B2"))
        self.deflection.add_legend(self.curves["tool"], "this tool (real sections)")
        self.curves["cylinder"] = self.deflection.getPlotItem().plot(
            pen=style.pen("approx", 1.5, dashed=True)
        )
        self.deflection.add_legend(self.curves["cylinder"], "0.8·D cylinder")
        self.curves["form"] = self.deflection.getPlotItem().plot(
            pen=style.pen("#009E73", 2.0, style=Qt.PenStyle.DotLine)
        )
        self.deflection.add_legend(self.curves["form"], "wall form error")
        self.curves["stress"] = self.stress.getPlotItem().plot(pen=style.pen("#D55E00"))
        self.stress.add_legend(self.curves["stress"], "bending σ")
        self.curves["shear"] = self.stress.getPlotItem().plot(pen=style.pen("#56B4E9"))
        self.stress.add_legend(self.curves["shear"], "torsion τ")
        # one page at a time: the dock shares the bottom area with the versus plot
        self.tabs = QTabWidget()
        self.tabs.setDocumentMode(True)
        self.numbers = QLabel("")
        self.numbers.setWordWrap(True)
        self.numbers.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.numbers.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.numbers.setMargin(6)
        self.tabs.addTab(self.numbers, "Key numbers")
        for plot, name in zip(
            self.plots, ("Forces", "Torque", "Deflection", "Stress"), strict=True
        ):
            self.tabs.addTab(plot, name)
        self.versus = CuttingVersus()
        self.tabs.addTab(self.versus, "Versus a parameter")
        self.tabs.setCurrentWidget(self.forces)
        grid.addWidget(self.tabs, 0, 0)
        self.progress = QProgressBar()
        self.progress.setTextVisible(True)
        self.progress.setMaximumHeight(16)
        self.stale = False
        self.set_busy(False)
        grid.addWidget(self.progress, 1, 0)
        self.analysis: CutAnalysis | None = None

    def show_analysis(self, a: CutAnalysis) -> None:
        """Draw ``a`` (in place) and its key numbers."""
        self.analysis = a
        f = a.forces
        angles = np.degrees(f.angles)
        for key, _, _ in FORCE_CURVES:
            self.curves[key].setData(angles, getattr(f, key))
        self.curves["torque"].setData(angles, f.torque)
        self.curves["tool"].setData(a.z, 1e3 * np.hypot(*a.deflection.T))
        self.curves["cylinder"].setData(a.z, 1e3 * np.hypot(*a.cylinder_deflection.T))
        self.curves["form"].setData(a.form_z, 1e3 * a.form_error)
        self.curves["stress"].setData(a.z, a.stress)
        if a.shear_stress is None:
            self.curves["shear"].setData([], [])
        else:
            self.curves["shear"].setData(a.z, a.shear_stress)
        self.numbers.setText(key_numbers(a))
        self._style_numbers()

    def set_stale(self, stale: bool) -> None:
        """Mark what is shown as the released design's (greyed) while the window shows another.

        A held slider's design, or one whose analysis is still computing, is not what the
        numbers and curves describe; the bar under the plots says so until the new ones are in.
        """
        self.stale = stale
        self._style_numbers()
        self.set_busy(self.busy, self._doing)

    def _style_numbers(self) -> None:
        self.numbers.setStyleSheet(f"color: {STALE_COLOR};" if self.stale else "")
        self.numbers.setToolTip(STALE_TEXT if self.stale else "")

    def set_busy(self, busy: bool, doing: str = TORSION_TEXT) -> None:
        """Show whether a step is being computed, ``doing`` saying which (a busy bar).

        The torsion by default (FE has no steps to count); `ANALYSIS_TEXT` while the cut's
        first numbers are to come. The bar stays in the layout either way, so that the window
        never re-flows; while the numbers are stale (`set_stale`) it says that instead.
        """
        self._busy, self._doing = busy, doing
        if self.stale:
            self.progress.setRange(0, 1)
            self.progress.setValue(0)
            self.progress.setFormat(STALE_TEXT)
        elif busy:
            self.progress.setRange(0, 0)
            self.progress.setFormat(doing)
        else:
            self.progress.setRange(0, 1)
            self.progress.setValue(1)
            self.progress.setFormat("torsion: up to date")

    @property
    def busy(self) -> bool:
        """Whether a step (the analysis, its torsion) is being computed."""
        return self._busy

    def show_error(self, message: str) -> None:
        """Say why there is no analysis for the current tool and cut (the plots keep the last)."""
        self.numbers.setStyleSheet("color: #d32f2f; font-weight: bold;")
        self.numbers.setText(f"⚠ {message}")
        self.tabs.setCurrentWidget(self.numbers)

    def close(self) -> bool:
        """Close the plots before Python's teardown reaches their items."""
        for plot in self.plots:
            plot.close()
        self.versus.close()
        return super().close()
