"""The Cutting dock's plots: forces and torque over one revolution, deflection and stress along z.

Every number comes from `mechanics.analyse` (a `CutAnalysis`); the plots are updated in place.
The 0.8·D cylinder's deflection (the shop-floor rule, thesis ch. 1.4) is dashed beside the
tool's own.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QGridLayout, QLabel, QProgressBar, QWidget

from ...mechanics import CutAnalysis
from . import style

FORCE_CURVES = (
    ("fx", "Fx (feed)", "#0072B2"),
    ("fy", "Fy (normal)", "#E69F00"),
    ("fz", "Fz (axial)", "#009E73"),
    ("resultant", "|F|", "#000000"),
)


def key_numbers(a: CutAnalysis) -> str:
    """The dock's key numbers as one line of text (N, µm, MPa, mm)."""
    text = (
        f"peak force {a.peak_force:.1f} N · max tip deflection "
        f"{1e3 * a.max_tip_deflection:.2f} µm · wall form error up to "
        f"{1e3 * np.abs(a.form_error).max():.2f} µm · max bending stress {a.max_stress:.1f} MPa "
        f"at z = {a.z_max_stress:.1f} mm · D_eq/D = {a.equivalent_ratio:.3f} (rule 0.8) · "
        f"peak torque {np.abs(a.forces.torque).max():.3g} N·m · "
        f"mean power {a.forces.power.mean():.3g} W"
    )
    if a.twist is not None:
        text += (
            f" · max shear stress {a.shear_stress.max():.2f} MPa · "
            f"tip twist {1e3 * abs(a.twist):.3f} mrad"
        )
    return text


class CuttingPlot(QWidget):
    """Four plots and the key numbers of one `CutAnalysis`."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        grid = QGridLayout(self)
        grid.setContentsMargins(0, 0, 0, 0)
        self.forces = style.PlotFrame("Forces, one revolution", "cutter angle φ [°]", "F [N]", 4)
        self.torque = style.PlotFrame("Torque", "φ [°]", "T [N·m]", 1)
        self.deflection = style.PlotFrame("Tool deflection along z", "z [mm]", "|δ| [µm]", 2)
        self.stress = style.PlotFrame("Largest stress along z", "z [mm]", "σ, τ [MPa]", 2)
        self.plots = (self.forces, self.torque, self.deflection, self.stress)
        for plot in self.plots:  # four share the dock: let the window stay 1400 px wide
            plot.setMinimumSize(100, 120)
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
        self.curves["stress"] = self.stress.getPlotItem().plot(pen=style.pen("#D55E00"))
        self.stress.add_legend(self.curves["stress"], "bending σ")
        self.curves["shear"] = self.stress.getPlotItem().plot(pen=style.pen("#56B4E9"))
        self.stress.add_legend(self.curves["shear"], "torsion τ")
        grid.addWidget(self.forces, 0, 0)
        grid.addWidget(self.torque, 0, 1)
        grid.addWidget(self.deflection, 1, 0)
        grid.addWidget(self.stress, 1, 1)
        grid.setColumnStretch(0, 3)
        grid.setColumnStretch(1, 2)
        self.numbers = QLabel("")
        self.numbers.setWordWrap(True)
        grid.addWidget(self.numbers, 2, 0, 1, 2)
        self.progress = QProgressBar()
        self.progress.setTextVisible(True)
        self.progress.setMaximumHeight(18)
        self.set_busy(False)
        grid.addWidget(self.progress, 3, 0, 1, 2)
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
        self.curves["stress"].setData(a.z, a.stress)
        if a.shear_stress is None:
            self.curves["shear"].setData([], [])
        else:
            self.curves["shear"].setData(a.z, a.shear_stress)
        self.numbers.setStyleSheet("")
        self.numbers.setText(key_numbers(a))

    def set_busy(self, busy: bool) -> None:
        """Show whether the torsion is being computed (a busy bar: FE has no steps to count).

        The bar stays in the layout either way, so that the window never re-flows.
        """
        if busy:
            self.progress.setRange(0, 0)
            self.progress.setFormat("torsion: J of the section by finite elements…")
        else:
            self.progress.setRange(0, 1)
            self.progress.setValue(1)
            self.progress.setFormat("torsion: up to date")

    @property
    def busy(self) -> bool:
        """Whether the busy bar runs."""
        return self.progress.maximum() == 0

    def show_error(self, message: str) -> None:
        """Say why there is no analysis for the current tool and cut (the plots keep the last)."""
        self.numbers.setStyleSheet("color: #d32f2f; font-weight: bold;")
        self.numbers.setText(f"⚠ {message}")

    def close(self) -> bool:
        """Close the plots before Python's teardown reaches their items."""
        for plot in self.plots:
            plot.close()
        return super().close()
