"""The design file: one tool design and the cutting conditions it was studied with.

Version 2 of the ``endmill-studio/design`` schema adds a top-level ``"operation"`` object to
version 1's ``"design"``; version-1 files open with the default `Operation`. Older versions
are brought forward by `MIGRATIONS`, one function per version step, so that later versions
(e.g. renamed design fields) add one entry each. The model itself keeps reading and writing
version 1 (`ToolDesign.to_json`), since it must not know about cuts.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..model.design import SCHEMA, ToolDesign
from ..model.errors import DesignError
from ..model.files import atomic_write_text
from .operation import Operation

VERSION = 2


def _from_version_1(doc: dict) -> dict:
    """Version 1 → 2: the default cutting conditions."""
    return {**doc, "version": 2, "operation": Operation().to_dict()}


# MIGRATIONS[v] turns a version-v document into a version-(v + 1) one.
MIGRATIONS: dict[int, Callable[[dict], dict]] = {1: _from_version_1}


@dataclass(frozen=True)
class Document:
    """What a design file holds: a `ToolDesign` and an `Operation`."""

    design: ToolDesign = field(default_factory=ToolDesign)
    operation: Operation = field(default_factory=Operation)

    def to_json_text(self) -> str:
        """The document as versioned JSON text."""
        doc = {
            "schema": SCHEMA,
            "version": VERSION,
            "design": self.design.to_dict(),
            "operation": self.operation.to_dict(),
        }
        return json.dumps(doc, indent=2) + "\n"

    @classmethod
    def from_json_text(cls, text: str) -> Document:
        """Parse a design file of any supported version; raises `DesignError` on any defect."""
        try:
            doc = json.loads(text.lstrip("\ufeff"))
        except (json.JSONDecodeError, RecursionError) as exc:
            raise DesignError(f"not a valid JSON design file: {exc}") from None
        if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
            raise DesignError(f"not an EndMill Studio design file (schema {SCHEMA!r} expected)")
        version = doc.get("version")
        if isinstance(version, bool) or version not in range(1, VERSION + 1):
            raise DesignError(
                f"design file version {version!r} is not supported "
                f"(this program reads versions 1 to {VERSION})"
            )
        while doc["version"] < VERSION:
            doc = MIGRATIONS[doc["version"]](doc)
        return cls(
            ToolDesign.from_dict(doc.get("design")), Operation.from_dict(doc.get("operation"))
        )

    def save(self, path: str | os.PathLike) -> Path:
        """Write the document to ``path`` atomically."""
        return atomic_write_text(path, self.to_json_text())

    @classmethod
    def load(cls, path: str | os.PathLike) -> Document:
        """Read a design file; a missing, unreadable or damaged file raises `DesignError`."""
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise DesignError(f"cannot read design file {os.fspath(path)!r}: {exc}") from None
        return cls.from_json_text(text)
