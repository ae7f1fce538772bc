"""Caches keyed on the fields a result reads (`design.keyed.cached_on`): complete and not too wide.

Each cached function is called uncached (``__wrapped__``) on designs that differ from a base
in one field: a field outside its key must leave the result exactly as it was (else a drag
of that field would be shown a stale cached result), and each field of the key changes it.
"""

import pytest
from helpers import moved, same

from endmill_gui.model import ToolDesign
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.section import flute, neck
from endmill_gui.render import arrays

CACHED = {
    "profile": (flute.profile, ()),
    "gap_polyline": (flute.gap_polyline, (flute.PROFILE_TOLERANCE, None)),
    "labelled_reference_polygon": (flute.labelled_reference_polygon, (0.02, None)),
    "polar_reference": (neck.polar_reference, (flute.PROFILE_TOLERANCE,)),
    "reference_ring": (cutting_edges._reference_ring, ()),
    "envelope_surface": (arrays.envelope_surface, (arrays.ENVELOPE_RESOLUTION,)),
}
BASES = ["default", "thesis-table-2.1", "ball", "thesis-table-4.3"]


def base(name: str) -> ToolDesign:
    return ToolDesign() if name == "default" else ToolDesign.preset(name)


@pytest.mark.parametrize("which", CACHED)
@pytest.mark.parametrize("base_name", BASES)
def test_fields_outside_the_key_leave_the_result_unchanged(which, base_name):
    func, args = CACHED[which]
    d = base(base_name)
    expected = func.__wrapped__(d, *args)
    for name in ToolDesign.field_names():
        if name in func.fields:
            continue
        other = moved(d, name)
        if other is not None:
            assert same(func.__wrapped__(other, *args), expected), name


@pytest.mark.parametrize("which", CACHED)
def test_every_field_of_the_key_changes_the_result(which):
    func, args = CACHED[which]
    d = ToolDesign()
    expected = func.__wrapped__(d, *args)
    tried = 0
    for name in func.fields:
        other = moved(d, name)
        if other is not None:
            tried += 1
            assert not same(func.__wrapped__(other, *args), expected), name
    assert tried == len(func.fields)


def test_a_helix_drag_reuses_the_section_and_a_rake_change_does_not():
    d = ToolDesign().with_changes(helix_angle=31.7)
    first = flute.labelled_reference_polygon(d)
    assert flute.labelled_reference_polygon(d.with_changes(helix_angle=32.1)) is first
    raked = d.with_changes(rake_angle=d.rake_angle + 1.0)
    assert same(
        flute.labelled_reference_polygon(raked), flute.labelled_reference_polygon.__wrapped__(raked)
    )
    assert not same(flute.labelled_reference_polygon(raked), first)
