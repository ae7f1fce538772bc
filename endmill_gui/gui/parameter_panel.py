"""The parameter panel, generated from the `ToolDesign` field metadata and `design.GROUPS`.

Each numeric field is a labelled slider with a spin box (unit as suffix, thesis symbol in the
label, meaning and valid range in the tooltip); choice fields are combo boxes; automatic
fields (``None`` allowed) have an "auto" check box and show the resolved value. Derived sizes
are shown read-only at the top. The panel holds no state: it sends edits to the
`DesignController` and mirrors ``controller.value(name)`` inside ``signals_blocked``.
"""

from __future__ import annotations

import math

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGridLayout,
    QLabel,
    QScrollArea,
    QSlider,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)
from superqt import QCollapsible, QDoubleSlider
from superqt.utils import signals_blocked

from ..model import DesignError, FieldInfo, ToolDesign, flute
from ..model.design import GROUPS
from .controller import DesignController

_UNIT_SUFFIX = {"mm": " mm", "deg": " °", "": ""}
_ERROR_STYLE = "border: 2px solid #d32f2f; border-radius: 3px;"
_COLLAPSED = ("Flute control points & weights", "Spline conversion")


def field_label(name: str, info: FieldInfo) -> str:
    """Label text of a field: its name, thesis symbol and unit, e.g. ``Helix angle θ [°]``."""
    symbol = f" {info.symbol}" if info.symbol else ""
    unit = f" [{unit_suffix(info.unit).strip()}]" if info.unit else ""
    return f"{info.label}{symbol}{unit}"


def unit_suffix(unit: str) -> str:
    """Spin-box suffix of a unit: ``" mm"``, ``" °"``, ``" rpm"``..."""
    return _UNIT_SUFFIX.get(unit, f" {unit}")


def field_tooltip(name: str, info: FieldInfo) -> str:
    """Tooltip of a field: meaning, field name and valid range."""
    if info.choices:
        valid = "one of " + ", ".join(info.choices)
    else:
        valid = f"{info.minimum:g} .. {info.maximum:g} {info.unit}".rstrip()
    return f"<b>{info.label}</b> (<code>{name}</code>)<br>{info.tooltip}<br><i>Valid: {valid}</i>"


def automatic_value(d: ToolDesign, name: str) -> float:
    """The value the automatic rule gives an ``info.auto`` field (mm or degrees)."""
    point = "P" + name[1]
    xy = flute.profile(d).control[point]
    return flute.control_point_fields(d, point, xy)[name]


class FieldEditor(QWidget):
    """Slider + spin box (numeric) or combo box (choice) for one field.

    ``info`` is the field's metadata; by default the `ToolDesign` field's (cutting
    conditions pass their own `FieldInfo`).
    """

    edited = Signal(str, object)
    dragStarted = Signal()
    dragEnded = Signal()

    def __init__(self, name: str, parent: QWidget | None = None, info: FieldInfo | None = None):
        super().__init__(parent)
        self.name = name
        self.info = info = ToolDesign.field_info(name) if info is None else info
        layout = QGridLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setHorizontalSpacing(6)
        self.label = QLabel(field_label(name, info))
        tip = field_tooltip(name, info)
        self.setToolTip(tip)
        layout.addWidget(self.label, 0, 0, 1, 3)
        self.auto: QCheckBox | None = None
        self.slider = self.spin = self.combo = None
        if info.choices:
            self.combo = QComboBox()
            self.combo.addItems(list(info.choices))
            self.combo.currentTextChanged.connect(lambda text: self.edited.emit(name, text))
            layout.addWidget(self.combo, 1, 0, 1, 3)
            return
        if info.integer:
            self.slider = QSlider(Qt.Orientation.Horizontal)
            self.spin = QSpinBox()
            self.slider.setRange(int(info.minimum), int(info.maximum))
            self.spin.setRange(int(info.minimum), int(info.maximum))
        else:
            self.slider = QDoubleSlider(Qt.Orientation.Horizontal)
            self.spin = QDoubleSpinBox()
            self.spin.setDecimals(info.decimals)
            self.slider.setRange(info.minimum, info.maximum)
            self.spin.setRange(info.minimum, info.maximum)
        self.slider.setSingleStep(info.step)
        self.slider.setPageStep(info.step * 10)
        self.spin.setSingleStep(info.step)
        self.spin.setSuffix(unit_suffix(info.unit))
        self.spin.setKeyboardTracking(False)
        self.spin.setMinimumWidth(92)
        self.spin.setAccelerated(True)
        self.slider.valueChanged.connect(self._slider_moved)
        self.slider.sliderPressed.connect(self.dragStarted)
        self.slider.sliderReleased.connect(self.dragEnded)
        self.spin.valueChanged.connect(self._value_typed)
        layout.addWidget(self.slider, 1, 0)
        layout.addWidget(self.spin, 1, 1)
        if info.auto:
            self.auto = QCheckBox("auto")
            self.auto.setToolTip("Place this control point by the automatic rule")
            self.auto.toggled.connect(self._auto_toggled)
            layout.addWidget(self.auto, 1, 2)
        layout.setColumnStretch(0, 1)

    # --- user edits ----------------------------------------------------------------------
    def _number(self, value) -> float | int:
        return int(round(value)) if self.info.integer else float(value)

    def _slider_moved(self, value) -> None:
        step = self.info.step
        snapped = round((value - self.info.minimum) / step) * step + self.info.minimum
        snapped = round(snapped, self.info.decimals + 2)
        with signals_blocked(self.spin):
            self.spin.setValue(snapped)
        self.edited.emit(self.name, self._number(snapped))

    def _value_typed(self, value) -> None:
        with signals_blocked(self.slider):
            self.slider.setValue(value)
        self.edited.emit(self.name, self._number(value))

    def _auto_toggled(self, automatic: bool) -> None:
        self.slider.setEnabled(not automatic)
        self.spin.setEnabled(not automatic)
        self.edited.emit(self.name, None if automatic else self._number(self.spin.value()))

    # --- display -------------------------------------------------------------------------
    def show_value(self, value, resolved: float | None = None) -> None:
        """Show ``value`` without emitting; ``resolved`` is the automatic value for ``None``."""
        if self.combo is not None:
            with signals_blocked(self.combo):
                self.combo.setCurrentText(str(value))
            return
        number = resolved if value is None else value
        if number is not None and not math.isclose(self.spin.value(), number, abs_tol=1e-12):
            with signals_blocked(self.spin), signals_blocked(self.slider):
                self.spin.setValue(number)
                if not self.slider.isSliderDown():
                    self.slider.setValue(number)
        if self.auto is not None:
            automatic = value is None
            with signals_blocked(self.auto):
                self.auto.setChecked(automatic)
            self.slider.setEnabled(not automatic)
            self.spin.setEnabled(not automatic)

    def set_error(self, message: str | None) -> None:
        """Outline the editor in red and add ``message`` to its tooltip (``None`` clears)."""
        target = self.combo if self.combo is not None else self.spin
        target.setStyleSheet(_ERROR_STYLE if message else "")
        self.label.setStyleSheet("color: #d32f2f; font-weight: bold;" if message else "")
        tip = field_tooltip(self.name, self.info)
        self.setToolTip(
            f"{tip}<br><span style='color:#d32f2f'>{message}</span>" if message else tip
        )


_DERIVED = (
    ("R_K", "Reference radius R_K", "mm", lambda d: d.reference_radius),
    ("D", "Diameter D", "mm", lambda d: d.diameter),
    ("Ls", "Tangency offset Ls", "mm", lambda d: d.tangency_offset),
    ("R_L", "Radius at flute end R_L", "mm", lambda d: d.top_radius),
    ("core", "Core ratio r0/R_K", "", lambda d: d.core_ratio),
    ("length", "Overall length", "mm", lambda d: d.shank_end - d.tip_z),
)


class ParameterPanel(QScrollArea):
    """Scrollable panel of all design fields, grouped, plus the derived sizes."""

    def __init__(self, controller: DesignController, parent: QWidget | None = None):
        super().__init__(parent)
        self.controller = controller
        self.setWidgetResizable(True)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        body = QWidget()
        column = QVBoxLayout(body)
        column.setContentsMargins(6, 6, 6, 6)
        column.setSpacing(4)
        self.editors: dict[str, FieldEditor] = {}
        self.groups: dict[str, QCollapsible] = {}

        derived = QCollapsible("Derived sizes (read-only)")
        form_widget = QWidget()
        self._derived_form = QFormLayout(form_widget)
        self._derived_form.setContentsMargins(4, 0, 4, 0)
        self.derived: dict[str, QLabel] = {}
        for key, text, _, _ in _DERIVED:
            value = QLabel()
            value.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            self._derived_form.addRow(text, value)
            self.derived[key] = value
        derived.addWidget(form_widget)
        derived.expand(animate=False)
        column.addWidget(derived)

        for group in GROUPS:
            box = QCollapsible(group.replace("&", "&&"))
            for name in ToolDesign.fields_in_group(group):
                editor = FieldEditor(name)
                editor.edited.connect(self._edited)
                editor.dragStarted.connect(controller.begin_drag)
                editor.dragEnded.connect(controller.end_drag)
                box.addWidget(editor)
                self.editors[name] = editor
            if group in _COLLAPSED:
                box.collapse(animate=False)
            else:
                box.expand(animate=False)
            column.addWidget(box)
            self.groups[group] = box
        column.addStretch(1)
        self.setWidget(body)
        self.setMinimumWidth(330)

        controller.designChanged.connect(self.refresh)
        controller.draftCleared.connect(self.refresh)
        controller.designRejected.connect(self.show_error)
        self.refresh()

    def _edited(self, name: str, value) -> None:
        self.controller.set_field(name, value)

    def refresh(self, *_args) -> None:
        """Mirror the controller's current values and clear the error outlines."""
        d = self.controller.design
        error = self.controller.error
        bad = set(error.fields) if error is not None else set()
        for name, editor in self.editors.items():
            value = self.controller.value(name)
            resolved = automatic_value(d, name) if editor.info.auto and value is None else None
            editor.show_value(value, resolved)
            editor.set_error(str(error) if name in bad else None)
        for key, _, unit, quantity in _DERIVED:
            text = f"{quantity(d):.4g}" + (f" {unit}" if unit else "")
            self.derived[key].setText(text)

    def show_error(self, error: DesignError) -> None:
        """Outline the offending fields of ``error`` in red."""
        bad = set(error.fields)
        for name, editor in self.editors.items():
            editor.set_error(str(error) if name in bad else None)
