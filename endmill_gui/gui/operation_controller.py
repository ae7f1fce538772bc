"""`OperationController`: the current cutting conditions, on the window's one undo stack.

The sibling of `DesignController` for the `Operation`: edits that make the conditions
invalid, or that do not fit the current tool (`mechanics.check_fits`), stay a draft and are
reported with `operationRejected`; valid ones become one undo step (merged during a slider
drag) on the same `QUndoStack` as the design's edits, so Ctrl+Z undoes whichever came last.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoStack

from ..mechanics import Operation, check_fits
from ..model import DesignError, ToolDesign
from .controller import _EditCommand, edit_text


class OperationController(QObject):
    """Holds the current `Operation` and its draft.

    Signals
    -------
    operationChanged(Operation)
        New valid conditions are current (edit, undo, redo, open).
    operationRejected(DesignError)
        An edit made the draft invalid; the current conditions stay.
    draftCleared()
        The draft is valid again or was discarded.
    """

    operationChanged = Signal(object)
    operationRejected = Signal(object)
    draftCleared = Signal()

    def __init__(
        self,
        undo_stack: QUndoStack,
        design: Callable[[], ToolDesign],
        operation: Operation | None = None,
        parent: QObject | None = None,
    ):
        super().__init__(parent)
        self.undo_stack = undo_stack
        self._design = design
        self._operation = operation if operation is not None else Operation()
        self._draft: dict[str, Any] = {}
        self._error: DesignError | None = None
        self._drag: int | None = None
        self._drag_serial = 0

    @property
    def operation(self) -> Operation:
        """The current (last valid) conditions."""
        return self._operation

    @property
    def error(self) -> DesignError | None:
        """The error of the current draft, ``None`` when there is none."""
        return self._error

    def value(self, name: str) -> Any:
        """What the panel shows for a field: the draft value if any, else the current one."""
        return self._draft.get(name, getattr(self._operation, name))

    def begin_drag(self) -> None:
        """Start a slider drag: its edits form one undo step."""
        self._drag_serial += 1
        self._drag = -self._drag_serial  # never equal to a design drag's serial

    def end_drag(self) -> None:
        """End a slider drag."""
        self._drag = None

    def set_field(self, name: str, value: Any) -> bool:
        """Edit one condition; returns whether the result is valid and current."""
        draft = {**self._draft, name: value}
        try:
            new = self._operation.with_changes(**draft)
            check_fits(self._design(), new)
        except DesignError as exc:
            self._draft, self._error = draft, exc
            self.operationRejected.emit(exc)
            return False
        had_draft = bool(self._draft) or self._error is not None
        self._draft, self._error = {}, None
        if had_draft:
            self.draftCleared.emit()
        if new != self._operation:
            names = tuple(sorted(draft))
            text = edit_text(Operation, draft)
            command = _EditCommand(self, self._operation, new, text, names, self._drag)
            self.undo_stack.push(command)
        return True

    def load(self, operation: Operation) -> None:
        """Make ``operation`` current without an undo step (Open, New)."""
        self._discard_draft()
        self._apply(operation)

    def _discard_draft(self) -> None:
        if self._draft or self._error is not None:
            self._draft, self._error = {}, None
            self.draftCleared.emit()

    def _apply(self, operation: Operation) -> None:
        """Make ``operation`` current (undo commands call this) and tell the views."""
        self._discard_draft()
        self._operation = operation
        self.operationChanged.emit(operation)
