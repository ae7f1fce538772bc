"""The end's cuts cached on the fields they read (`end_geometry.END_CUT_FIELDS`).

As tests/model/test_keyed.py does for the section caches: called uncached on designs that
differ from a base in one field, a field outside the key must leave the cuts exactly as
they were (else a drag of it would mesh stale cuts) and each field of the key must change
them on some base. The bases are ends with end teeth (`has_end`: the cached kind), one of
them tapered (its box reads the flute length) and one with a centre hole.
"""

from __future__ import annotations

import pytest
from test_keyed import moved, same

from endmill_gui.model import DesignError, ToolDesign, end_geometry, end_mesh

CACHED = end_geometry._end_cuts
BASES = {
    "default": ToolDesign(),
    "thesis-table-4.3": ToolDesign.preset("thesis-table-4.3"),
    "bull-nose": ToolDesign.preset("bull-nose"),
    "tapered flat": ToolDesign.preset("flat").with_changes(taper_angle=3.0),
    "centre hole": ToolDesign().with_changes(centre_teeth=0, centre_gap_ratio=0.04),
}


def cut_arrays(d: ToolDesign) -> tuple:
    """The uncached cuts of ``d``: kinds, teeth and planes."""
    return tuple(
        (c.kind, c.tooth, c.normals, c.offsets) for c in CACHED.__wrapped__(d, end_geometry.OVERLAP)
    )


@pytest.mark.parametrize("base_name", BASES)
def test_fields_outside_the_key_leave_the_cuts_unchanged(base_name):
    d = BASES[base_name]
    assert end_geometry.has_end(d)
    expected = cut_arrays(d)
    for name in ToolDesign.field_names():
        if name in CACHED.fields:
            continue
        other = moved(d, name)
        if other is not None and end_geometry.has_end(other):
            assert same(cut_arrays(other), expected), name


def nudged(d: ToolDesign, name: str) -> ToolDesign | None:
    """``d`` with the number ``name`` 2 % larger (a small corner stays below `MAX_CORNER`)."""
    value = getattr(d, name)
    if isinstance(value, bool) or not isinstance(value, float) or value == 0.0:
        return None
    try:
        return d.with_changes(**{name: value * 1.02})
    except DesignError:
        return None


def test_every_field_of_the_key_changes_the_cuts_of_some_base():
    for name in CACHED.fields:
        changed = []
        for d in BASES.values():
            for other in (moved(d, name), nudged(d, name)):
                if other is not None and end_geometry.has_end(other):
                    changed.append(not same(cut_arrays(other), cut_arrays(d)))
        assert any(changed), name


def test_a_helix_drag_reuses_the_cuts_and_a_ball_end_follows_the_helix():
    d = ToolDesign().with_changes(helix_angle=31.3)
    first = end_geometry._cuts(d, end_geometry.OVERLAP)
    assert end_geometry._cuts(d.with_changes(helix_angle=33.9), end_geometry.OVERLAP) is first
    assert not first[0].normals.flags.writeable
    ball = ToolDesign.preset("ball")
    turned = ball.with_changes(helix_angle=ball.helix_angle + 2.0)
    assert not same(
        end_mesh._cut_key(end_geometry.cuts(turned)), end_mesh._cut_key(end_geometry.cuts(ball))
    )
