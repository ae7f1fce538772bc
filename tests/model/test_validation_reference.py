"""Design validation against the outcomes recorded before its checks were cached.

`tests/data/golden/invalid_designs.json` holds 245 field sets drawn from
`strategies.valid_fields` / `strategies.designs` with one to three fields moved anywhere in
their range or to a hostile value (`strategies.any_value`), and what `ToolDesign(**fields)`
gave with the code of commit 9662523: the `DesignError`'s message and fields, or ``null``
for a valid design (40 of them). Each is stored as its changes from the default design.
Built in this order, the designs meet the validation caches warm from earlier ones.
"""

import json
from pathlib import Path

from endmill_gui.model import DesignError, ToolDesign

RECORDS = json.loads(
    (Path(__file__).parents[1] / "data" / "golden" / "invalid_designs.json").read_text("utf-8")
)


def outcome(changes: dict) -> tuple | None:
    """(message, fields) of the `DesignError` that building the design raises, or ``None``."""
    try:
        ToolDesign(**changes)
    except DesignError as exc:
        return str(exc), list(exc.fields)
    return None


def test_every_recorded_design_gives_the_recorded_outcome():
    for i, record in enumerate(RECORDS):
        expected = None if record["error"] is None else (record["error"], record["error_fields"])
        assert outcome(record["changes"]) == expected, i


def test_the_outcomes_do_not_depend_on_what_was_validated_before():
    """The same designs in reverse order (other designs before each one) agree too."""
    for i, record in reversed(list(enumerate(RECORDS))):
        expected = None if record["error"] is None else (record["error"], record["error_fields"])
        assert outcome(record["changes"]) == expected, i
