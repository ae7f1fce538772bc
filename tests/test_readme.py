"""The README's parameter tables are the field metadata's, so they cannot drift."""

import importlib.util
from pathlib import Path

from endmill_gui.model import ToolDesign
from endmill_gui.model.fields import parameter_table_markdown

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location(
    "parameter_table", ROOT / "scripts" / "parameter_table.py"
)
parameter_table = importlib.util.module_from_spec(spec)
spec.loader.exec_module(parameter_table)


def readme_block() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return text.split(parameter_table.START, 1)[1].split(parameter_table.END, 1)[0]


def test_readme_parameter_tables_match_the_field_metadata():
    assert readme_block() == "\n" + parameter_table_markdown()


def test_every_field_has_one_row_with_its_metadata():
    rows = [line for line in readme_block().splitlines() if line.startswith("| `")]
    assert [row.split("`")[1] for row in rows] == list(ToolDesign.field_names())
    core = next(row for row in rows if row.startswith("| `core_ratio`"))
    info = ToolDesign.field_info("core_ratio")
    cells = [c.strip() for c in core.strip("|").split("|")]
    assert cells[1:5] == [info.symbol, "× D", f"{info.minimum:g} .. {info.maximum:g}", "0.6"]


def test_the_script_replaces_only_the_block():
    start, end = parameter_table.START, parameter_table.END
    text = f"intro\n{start}\nold table\n{end}\noutro\n"
    assert parameter_table.replaced(text, "new\n") == f"intro\n{start}\nnew\n{end}\noutro\n"
