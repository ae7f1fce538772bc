"""`DesignController`: the one current design, its undo history and the user's draft edits.

Views never hold design state: they send edits here and redraw on `designChanged`. An edit
that makes the design invalid is kept as a *draft* value (so the bad value stays editable),
reported with `designRejected`, and the last valid design stays current.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoCommand, QUndoStack

from ..model import DesignError, ToolDesign

_MERGE_ID = 0x454D  # all field edits share one id; `mergeWith` compares field and drag


def edit_text(model: type, changed) -> str:
    """Undo text of an edit: the labels of the ``changed`` fields of ``model`` in panel order.

    ``model`` is `ToolDesign` or another class with ``field_names`` and ``field_info`` (the
    cutting conditions), e.g. "Core diameter" for ``core_ratio``.
    """
    return ", ".join(model.field_info(n).label for n in model.field_names() if n in changed)


class _EditCommand(QUndoCommand):
    """Replace the current design by another one; merges the steps of one slider drag."""

    def __init__(self, controller: DesignController, before, after, text, fields, drag):
        super().__init__(text)
        self._controller = controller
        self.before, self.after = before, after
        self.fields, self.drag = fields, drag

    def id(self) -> int:
        """Merge id shared by all edits (see `mergeWith`)."""
        return _MERGE_ID

    def mergeWith(self, other: QUndoCommand) -> bool:
        """Absorb the next step of the same drag of the same field."""
        if not isinstance(other, _EditCommand) or self.drag is None:
            return False
        if other.drag != self.drag or other.fields != self.fields:
            return False
        self.after = other.after
        return True

    def redo(self) -> None:
        """Make ``after`` current."""
        self._controller._apply(self.after)

    def undo(self) -> None:
        """Make ``before`` current."""
        self._controller._apply(self.before)


class DesignController(QObject):
    """Holds the current `ToolDesign`, the draft of invalid edits and the `QUndoStack`.

    Signals
    -------
    designChanged(ToolDesign)
        A new valid design is current (edit, undo, redo, open, preset, new).
    designRejected(DesignError)
        An edit made the draft invalid; the current design is unchanged.
    draftCleared()
        The draft is valid again (or was discarded): banners and red outlines go.
    dragFinished()
        A slider or handle drag ended; the design is final (full-quality rebuild).
    """

    designChanged = Signal(object)
    designRejected = Signal(object)
    draftCleared = Signal()
    dragFinished = Signal()

    def __init__(self, design: ToolDesign | None = None, parent: QObject | None = None):
        super().__init__(parent)
        self._design = design if design is not None else ToolDesign()
        self._draft: dict[str, Any] = {}
        self._error: DesignError | None = None
        self._drag: int | None = None
        self._drag_serial = 0
        self.undo_stack = QUndoStack(self)

    # --- state ---------------------------------------------------------------------------
    @property
    def design(self) -> ToolDesign:
        """The current (last valid) design."""
        return self._design

    @property
    def draft(self) -> dict[str, Any]:
        """Field values the user typed that are not (yet) part of a valid design."""
        return dict(self._draft)

    @property
    def error(self) -> DesignError | None:
        """The error of the current draft, ``None`` when the draft is valid."""
        return self._error

    @property
    def error_fields(self) -> tuple[str, ...]:
        """The fields to mark as the cause of the error: those it names that the user edited.

        An error names every field that could fix it (a flute running into the core names
        P1-P6, the weights, r0 and α0); marking them all would blame fields nobody touched.
        When the user's draft edits are among them, only those are marked, else all it names.
        """
        if self._error is None:
            return ()
        touched = tuple(n for n in self._error.fields if n in self._draft)
        return touched or tuple(self._error.fields)

    @property
    def dragging(self) -> bool:
        """Whether a slider or handle drag is in progress (preview quality)."""
        return self._drag is not None

    def value(self, name: str) -> Any:
        """What the panel shows for a field: the draft value if any, else the design's."""
        return self._draft.get(name, getattr(self._design, name))

    # --- edits ---------------------------------------------------------------------------
    def begin_drag(self) -> None:
        """Start a drag: the edits until `end_drag` form one undo step per field."""
        self._drag_serial += 1
        self._drag = self._drag_serial

    def end_drag(self) -> None:
        """End a drag and announce that the design is final."""
        if self._drag is None:
            return
        self._drag = None
        self.dragFinished.emit()

    def set_fields(self, changes: dict[str, Any]) -> bool:
        """Apply field edits; returns whether the resulting design is valid and current.

        The edits join the draft; if the draft is valid it becomes the current design (one
        undo step, merged with the previous one during a drag); otherwise `designRejected`
        is emitted and the current design stays.
        """
        draft = {**self._draft, **changes}
        try:
            new = self._design.with_changes(**draft)
        except DesignError as exc:
            self._draft, self._error = draft, exc
            self.designRejected.emit(exc)
            return False
        had_draft = bool(self._draft) or self._error is not None
        self._draft, self._error = {}, None
        if had_draft:
            self.draftCleared.emit()
        if new != self._design:
            names = tuple(sorted(draft))
            text = edit_text(ToolDesign, draft)
            self.undo_stack.push(_EditCommand(self, self._design, new, text, names, self._drag))
        return True

    def set_field(self, name: str, value: Any) -> bool:
        """Edit one field (see `set_fields`)."""
        return self.set_fields({name: value})

    def reset_target(self, name: str) -> str:
        """Where `reset_field` takes ``name``: ``"last valid value"`` or ``"default"``.

        A field with an invalid draft value goes back to the last valid design's value; any
        other field to the documented default.
        """
        return "last valid value" if name in self._draft else "default"

    def reset_field(self, name: str) -> bool:
        """Set one field back to its last valid value or to its default (`reset_target`)."""
        if name not in self._draft:
            return self.set_field(name, getattr(ToolDesign(), name))
        rest = {k: v for k, v in self._draft.items() if k != name}
        self._discard_draft()
        return self.set_fields(rest) if rest else True

    def discard_draft(self) -> bool:
        """Drop the invalid draft edits (Esc): the last valid design stays; ``False`` if none."""
        had = bool(self._draft) or self._error is not None
        self._discard_draft()
        return had

    def undo(self) -> None:
        """Edit > Undo: discard an invalid draft if there is one, else undo the last step.

        The step before a draft is not undone with it: the draft never became a step.
        """
        if not self.discard_draft():
            self.undo_stack.undo()

    def can_undo(self) -> bool:
        """Whether `undo` would change anything."""
        return bool(self._draft) or self.undo_stack.canUndo()

    def undo_text(self) -> str:
        """What `undo` would do, in words for the Edit menu."""
        if self._draft:
            return "Discard the invalid edit (back to the last valid design)"
        return self.undo_stack.undoText()

    def reset_all(self) -> None:
        """Make the default design current (one undo step)."""
        self.replace(ToolDesign(), "Reset all fields")

    def replace(self, design: ToolDesign, text: str = "Replace design") -> None:
        """Make a whole design current as one undo step (preset, reset)."""
        self._discard_draft()
        if design != self._design:
            names = ("*",)
            self.undo_stack.push(_EditCommand(self, self._design, design, text, names, None))

    def load(self, design: ToolDesign) -> None:
        """Start afresh with ``design`` (New, Open): the undo history is cleared."""
        self._discard_draft()
        self.undo_stack.clear()
        self._apply(design)

    # --- internals -----------------------------------------------------------------------
    def _discard_draft(self) -> None:
        if self._draft or self._error is not None:
            self._draft, self._error = {}, None
            self.draftCleared.emit()

    def _apply(self, design: ToolDesign) -> None:
        """Make ``design`` current (undo commands call this) and tell the views."""
        if self._draft:
            self._discard_draft()
        self._design = design
        self.designChanged.emit(design)
