"""Help dialogs: the parameter reference (field metadata as a table) and About."""

from __future__ import annotations

from PySide6.QtWidgets import (
    QDialog,
    QHeaderView,
    QMessageBox,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from .. import __version__
from ..model import ToolDesign

REFERENCE_COLUMNS = ("Group", "Field", "Label", "Symbol", "Unit", "Range", "Default", "Meaning")


def reference_rows() -> list[tuple[str, ...]]:
    """One row per design field: group, name, label, symbol, unit, range, default, meaning."""
    default = ToolDesign()
    rows = []
    for name in ToolDesign.field_names():
        info = ToolDesign.field_info(name)
        valid = (
            " | ".join(info.choices) if info.choices else f"{info.minimum:g} .. {info.maximum:g}"
        )
        value = getattr(default, name)
        shown = "auto" if value is None else str(value)
        unit = "°" if info.unit == "deg" else info.unit
        rows.append((info.group, name, info.label, info.symbol, unit, valid, shown, info.tooltip))
    return rows


class ParameterReference(QDialog):
    """A non-modal table of every design field's metadata."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("Parameter reference")
        self.resize(1100, 700)
        rows = reference_rows()
        table = QTableWidget(len(rows), len(REFERENCE_COLUMNS))
        table.setHorizontalHeaderLabels(list(REFERENCE_COLUMNS))
        table.verticalHeader().setVisible(False)
        for r, row in enumerate(rows):
            for col, text in enumerate(row):
                table.setItem(r, col, QTableWidgetItem(text))
        table.resizeColumnsToContents()
        table.horizontalHeader().setSectionResizeMode(
            len(REFERENCE_COLUMNS) - 1, QHeaderView.ResizeMode.Stretch
        )
        table.setWordWrap(True)
        layout = QVBoxLayout(self)
        layout.addWidget(table)
        self.table = table


def about(parent: QWidget) -> None:
    """Help > About."""
    QMessageBox.about(
        parent,
        "About EndMill Studio",
        f"<b>EndMill Studio {__version__}</b><br>Parametric design of solid carbide end mills: "
        "helical cutting edges, flute sections, the swept 3D body and area moments of "
        "inertia, after C. Du, <i>CAD of Solid Carbide End-Mills and its Applications</i>, "
        "Concordia University, 2011.",
    )
