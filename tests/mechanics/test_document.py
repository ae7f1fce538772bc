"""Design files of version 2: design + cutting conditions; version 1 opens with defaults."""

from __future__ import annotations

import json

import pytest

from endmill_gui.mechanics import Operation
from endmill_gui.mechanics.document import VERSION, Document
from endmill_gui.model import DesignError, ToolDesign


def test_a_document_keeps_design_and_operation(tmp_path):
    doc = Document(ToolDesign.preset("flat"), Operation.preset("thesis-ch5"))
    path = doc.save(tmp_path / "d.endmill.json")
    raw = json.loads(path.read_text())
    assert raw["version"] == VERSION == 2
    assert raw["operation"]["material"] == "Ti-6Al-4V"
    assert raw["design"] == ToolDesign.preset("flat").to_dict()
    assert Document.load(path) == doc


def test_a_version_1_file_opens_with_the_default_conditions(tmp_path):
    path = ToolDesign.preset("ball").to_json(tmp_path / "old.json")
    assert json.loads(path.read_text())["version"] == 1
    doc = Document.load(path)
    assert doc.design == ToolDesign.preset("ball")
    assert doc.operation == Operation()


@pytest.mark.parametrize(
    ("change", "message"),
    [({"version": 3}, "version 3"), ({"version": True}, "version"),
     ({"schema": "x"}, "schema"), ({"operation": {"rpm": -5}}, "rpm"),
     ({"operation": {"material": "Cheese"}}, "Cheese"), ({"operation": 7}, "operation")],
)  # fmt: skip
def test_damaged_documents_are_refused_clearly(change, message):
    doc = json.loads(Document().to_json_text())
    doc.update(change)
    with pytest.raises(DesignError, match=message):
        Document.from_json_text(json.dumps(doc))


def test_a_bom_and_broken_json(tmp_path):
    assert Document.from_json_text("\ufeff" + Document().to_json_text()) == Document()
    with pytest.raises(DesignError, match="not a valid JSON"):
        Document.from_json_text("{")
    with pytest.raises(DesignError, match="cannot read"):
        Document.load(tmp_path / "missing.json")
