"""The parameter panel, generated from the `ToolDesign` field metadata and `design.GROUPS`.

Each numeric field is a labelled slider with a spin box (unit as suffix, thesis symbol in the label,
meaning and valid range in the tooltip); choice fields are combo boxes; automatic fields (``None``
allowed) have an "auto" check box and show the resolved value. A field given as a multiple of the
diameter D shows its size in mm in the label. The slider spans what the current design allows
(`ranges.field_range`; the flute profile's limits are refined a moment after an edit, one field per
job in the "studies" worker process, off the UI thread); the spin box takes any value of the field's
own range and the banner explains a refusal. Choosing an end type adjusts what has to follow
(`end.type_change.with_end_type`) and says so under the envelope. Derived sizes are shown read-only
at the top. The panel holds no state: it sends edits to the `DesignController` and mirrors
``controller.value(name)`` inside ``signals_blocked``.

While a slider is dragged the panel follows at most every `DRAG_REFRESH_MS` (the held slider
shows its own value), so a drag's steps go to the 3D preview; an editor touches only the
label, tooltip and range that changed, and the tooltips (hidden while the mouse is held) wait
for the drag's end.
"""

from __future__ import annotations

import logging
import math

from PySide6.QtCore import Qt, QTimer, Signal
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
from superqt.utils import qthrottled, signals_blocked

from ...model import DesignError, FieldInfo, ToolDesign
from ...model.design.fields import GROUPS, UNIT_TEXT
from ...model.end.type_change import with_end_type
from ...model.errors import format_number, format_range
from ...model.ranges import REFINED, field_range
from ...model.section import sizes
from ...model.section.flute import automatic_value
from .. import jobs
from ..editing.controller import DesignController
from .wheel_guard import guard_wheel

_log = logging.getLogger(__name__)
_UNIT_SUFFIX = {unit: f" {text}" if text else "" for unit, text in UNIT_TEXT.items()}
REFINE_DELAY_MS = 250
DRAG_REFRESH_MS = 100  # the panel's refresh interval during a drag (the last state always shown)
_ERROR_STYLE = "border: 2px solid #d32f2f; border-radius: 3px;"
_COLLAPSED = ("Flute control points & weights", "Spline conversion")


def field_label(name: str, info: FieldInfo, d: ToolDesign | None = None) -> str:
    """Label text of a field: its name, thesis symbol and unit, e.g. ``Helix angle θ [°]``.

    A multiple of D also shows its size in mm for design ``d`` (value × D; automatic fields
    their resolved value): ``Rake face length l_AB [× D] = 1.000 mm``.
    """
    symbol = f" {info.symbol}" if info.symbol else ""
    unit = f" [{unit_suffix(info.unit).strip()}]" if info.unit else ""
    millimetres = ""
    if d is not None and info.unit == "D":
        value = getattr(d, name)
        value = automatic_value(d, name) if value is None else value
        millimetres = f" = {value * d.diameter:.3f} mm"
    return f"{info.label}{symbol}{unit}{millimetres}"


def unit_suffix(unit: str) -> str:
    """Spin-box suffix of a unit: ``" mm"``, ``" °"``, ``" rpm"``..."""
    return _UNIT_SUFFIX.get(unit, f" {unit}")


def _number(value: float, info: FieldInfo) -> str:
    if not info.decimals:
        return format_number(value)
    return format_number(value, f".{info.decimals}f").rstrip("0").rstrip(".")


def field_tooltip(
    name: str,
    info: FieldInfo,
    d: ToolDesign | None = None,
    valid_range: tuple[float, float] | None = None,
) -> str:
    """Tooltip of a field: meaning, field name and the range valid for design ``d``.

    Without a design, the field's own range; with one, ``valid_range`` (default
    `ranges.field_range`: what the slider spans) and, for a multiple of D, that range in mm.
    """
    if info.choices:
        valid = "one of " + ", ".join(info.choices)
    else:
        if d is None:
            lo, hi = info.minimum, info.maximum
        else:
            lo, hi = valid_range if valid_range is not None else field_range(d, name)
        unit = unit_suffix(info.unit)
        valid = f"{_number(lo, info)} .. {_number(hi, info)}{unit}"
        if d is not None and info.unit == "D":
            valid += f" ({lo * d.diameter:.3f} .. {hi * d.diameter:.3f} mm)"
        if d is not None and lo == hi:
            valid = f"only {_number(lo, info)}{unit}: it follows from the other fields"
        elif d is not None:
            valid += (
                f" for this design; a spin box takes {format_range(info.minimum, info.maximum)}"
                f"{unit} and says why a value is refused"
            )
    return f"<b>{info.label}</b> (<code>{name}</code>)<br>{info.tooltip}<br><i>Valid: {valid}</i>"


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
        self._tip, self._message = field_tooltip(name, info), None
        self._shown_tip = self._tip  # what `setToolTip` was last given
        self._range: tuple | None = None  # what the slider's range was last set to
        self.setToolTip(self._tip)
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

    def add_option(self, widget: QWidget) -> None:
        """Put ``widget`` (a check box of the panel's) right of the spin box."""
        self.layout().addWidget(widget, 1, 2)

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
    def show_design(
        self, d: ToolDesign, slider_range: tuple[float, float] | None, tooltip: bool = True
    ) -> None:
        """Label (size in mm), tooltip (valid range) and slider range for design ``d``.

        The slider keeps its range while it is held; ``slider_range`` is ignored by a choice.
        ``tooltip=False`` keeps the tooltip as it is (a third of the call's time).
        """
        label = field_label(self.name, self.info, d)
        if label != self.label.text():
            self.label.setText(label)
        if tooltip:
            self._tip = field_tooltip(self.name, self.info, d, slider_range)
            self._show_tooltip()
        if self.slider is not None and slider_range is not None and not self.slider.isSliderDown():
            lo, hi = slider_range
            if self.info.integer:
                lo, hi = int(lo), int(hi)
            with signals_blocked(self.slider):
                if (lo, hi) != self._range:
                    self._range = (lo, hi)
                    self.slider.setRange(lo, hi)
                if self.slider.value() != self.spin.value():
                    self.slider.setValue(self.spin.value())

    def set_editable(self, editable: bool) -> None:
        """Enable or disable the slider and spin box (a value that follows from others)."""
        for widget in (self.slider, self.spin):
            if widget is not None:
                widget.setEnabled(editable)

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
        self._message = message
        self._show_tooltip()

    def _show_tooltip(self) -> None:
        tip, message = self._tip, self._message
        text = f"{tip}<br><span style='color:#d32f2f'>{message}</span>" if message else tip
        if text != self._shown_tip:
            self._shown_tip = text
            self.setToolTip(text)


_DERIVED = (
    ("R_K", "Reference radius R_K", "mm", lambda d: d.reference_radius),
    ("Rs", "Fillet centre radius Rs", "mm", lambda d: d.fillet_center_radius),
    ("Ls", "Tangency offset Ls", "mm", lambda d: d.tangency_offset),
    ("R_L", "Radius at flute end R_L", "mm", lambda d: d.top_radius),
    *((key, f"{text} (at D)" if key != "wheel_radius" else text, unit, f)
      for key, text, unit, f in sizes.DERIVED_SIZES),
    ("length", "Overall length", "mm", lambda d: d.shank_end - d.tip_z),
)  # fmt: skip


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

        self.end_note = QLabel()  # what choosing an end type changed
        self.end_note.setWordWrap(True)
        self.end_note.setStyleSheet("color: #1565c0;")
        for group in GROUPS:
            box = QCollapsible(group.replace("&", "&&"))
            for name in ToolDesign.fields_in_group(group):
                editor = FieldEditor(name)
                editor.edited.connect(self._edited)
                editor.dragStarted.connect(controller.begin_drag)
                editor.dragEnded.connect(controller.end_drag)
                box.addWidget(editor)
                self.editors[name] = editor
                if name == "end_type":
                    box.addWidget(self.end_note)
            if group in _COLLAPSED:
                box.collapse(animate=False)
            else:
                box.expand(animate=False)
            column.addWidget(box)
            self.groups[group] = box
            box.toggled.connect(lambda opened: opened and self._schedule_refinement())
        self.shank_follows = QCheckBox("follows D")
        self.shank_follows.setChecked(controller.shank_follows_diameter)
        self.shank_follows.setToolTip(
            "When the cutting diameter D changes, the shank diameter changes with it and keeps "
            "its ratio to D (in the same undo step). Untick to keep the shank diameter as it is."
        )
        self.shank_follows.toggled.connect(self._shank_follows)
        self.editors["shank_diameter"].add_option(self.shank_follows)
        column.addStretch(1)
        self.setWidget(body)
        self.setMinimumWidth(330)
        self.wheel_guard = guard_wheel(body)  # the wheel scrolls the panel, never an editor

        self._refine_timer = QTimer(self, singleShot=True, interval=REFINE_DELAY_MS)
        self._refine_timer.timeout.connect(self._refine_next)
        self._to_refine: list[str] = []
        self._refiner = jobs.Slot("studies", self._refined)  # keyed by (design, field)
        self._noted: ToolDesign | None = None  # the design `end_note` describes
        self._drag_refresh = qthrottled(
            self._refresh_now, timeout=DRAG_REFRESH_MS, leading=False, parent=self
        )
        controller.designChanged.connect(self.refresh)
        controller.draftCleared.connect(self.refresh)
        controller.designRejected.connect(self.show_error)
        controller.dragFinished.connect(self.refresh)  # the tooltips, then the refinement
        self.refresh()

    def _edited(self, name: str, value) -> None:
        if name == "end_type":
            self.choose_end_type(value)
            return
        self.controller.set_field(name, value)

    def _shank_follows(self, on: bool) -> None:
        self.controller.shank_follows_diameter = on

    def reset_field(self, name: str) -> bool:
        """Edit ▸ Reset field: `DesignController.reset_field`, the end type in one step.

        Going back to the default end type adjusts what has to follow, as choosing it does.
        """
        if name == "end_type" and self.controller.reset_target(name) == "default":
            return self.choose_end_type(ToolDesign().end_type)
        return self.controller.reset_field(name)

    def choose_end_type(self, end_type: str) -> bool:
        """Turn the design into ``end_type`` in one step and say what changed (`with_end_type`)."""
        try:
            new, said = with_end_type(self.controller.design, end_type)
        except DesignError:
            return self.controller.set_field("end_type", end_type)  # reports the error
        changes = {
            n: getattr(new, n)
            for n in new.field_names()
            if getattr(new, n) != getattr(self.controller.design, n)
        }
        accepted = self.controller.set_fields(changes)
        if accepted:  # the note stays while the design it describes is current
            self._noted = self.controller.design
            self.end_note.setText("; ".join(said[1:]))
        return accepted

    def _schedule_refinement(self) -> None:
        """Refine the profile fields' slider ranges once the edits pause (`ranges.REFINED`).

        Only the fields of open groups: the control points' bisections cost up to ~0.1 s
        each; opening a group refines its fields then.
        """
        self._to_refine = [
            n for n in REFINED if self.groups[ToolDesign.field_info(n).group].isExpanded()
        ]
        self._refine_timer.start()

    @property
    def refining(self) -> bool:
        """Whether slider ranges wait to be refined or are being refined."""
        return self._refine_timer.isActive() or bool(self._to_refine) or self._refiner.busy

    def _refine_next(self) -> None:
        """Refine the next field's range in the worker; the others follow one at a time."""
        if self.controller.dragging or not self._to_refine or self._refiner.busy:
            return
        d, name = self.controller.design, self._to_refine.pop(0)
        self._refiner.submit(field_range, d, name, refine=True, key=(d, name))

    def _refined(self, outcome: jobs.Outcome) -> None:
        d, name = outcome.key
        if outcome.error is not None:
            _log.error("slider range of %s not refined", name, exc_info=outcome.error)
        elif d == self.controller.design:  # else changed since: its refinement is scheduled anew
            self.editors[name].show_design(d, outcome.value)
        self._refine_next()

    def refresh(self, *_args) -> None:
        """Mirror the controller's current values and clear the error outlines.

        During a drag at most every `DRAG_REFRESH_MS`, the last call's state always shown.
        """
        if self.controller.dragging:
            self._drag_refresh()
            return
        self._drag_refresh.cancel()
        self._refresh_now()

    def _refresh_now(self) -> None:
        d, dragging = self.controller.design, self.controller.dragging
        error = self.controller.error
        bad = set(self.controller.error_fields)
        for name, editor in self.editors.items():
            value = self.controller.value(name)
            resolved = automatic_value(d, name) if editor.info.auto and value is None else None
            editor.show_value(value, resolved)
            # the profile fields keep their range until `_refine_next` has the new one
            fixed = editor.info.choices or name in REFINED
            editor.show_design(d, None if fixed else field_range(d, name), not dragging)
            editor.set_error(str(error) if name in bad else None)
        self.editors["corner_radius"].set_editable(d.end_type == "corner-radius")
        if d is not self._noted:
            self.end_note.clear()
        if not dragging:
            self._schedule_refinement()
        for key, _, unit, quantity in _DERIVED:
            text = f"{quantity(d):.4g}" + (f" {unit}" if unit else "")
            self.derived[key].setText(text)

    def show_error(self, error: DesignError) -> None:
        """Outline the fields that caused ``error`` in red (`DesignController.error_fields`).

        A collapsed group that holds one of them is opened, so that the outline can be seen.
        """
        bad = set(self.controller.error_fields)
        for name, editor in self.editors.items():
            editor.set_error(str(error) if name in bad else None)
        for group in {ToolDesign.field_info(name).group for name in bad & set(self.editors)}:
            if not self.groups[group].isExpanded():
                self.groups[group].expand(animate=False)
