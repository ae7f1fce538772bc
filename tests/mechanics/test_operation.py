"""Cutting conditions: validated fields with metadata, and the checks against the tool."""

from __future__ import annotations

import math

import pytest

from endmill_gui.mechanics import Operation, OperationError, check_fits, materials
from endmill_gui.mechanics.operation import PRESETS, preset_design
from endmill_gui.model import DesignError, ToolDesign


def test_every_field_has_panel_metadata():
    for name in Operation.field_names():
        info = Operation.field_info(name)
        assert info.label
        assert info.tooltip
        if info.numeric:
            default = getattr(Operation(), name)
            assert info.minimum <= default <= info.maximum
    assert Operation.field_info("material").choices == tuple(materials.read(materials.BUILT_IN))


@pytest.mark.parametrize(
    ("field", "value"),
    [("radial_depth", -1.0), ("axial_depth", -0.5), ("feed_per_tooth", 0.0), ("rpm", -10.0),
     ("stickout", math.nan), ("mode", "sideways"), ("young_modulus", "hard"),
     ("poisson_ratio", 0.7)],
)  # fmt: skip
def test_bad_values_name_their_field(field, value):
    with pytest.raises(OperationError) as info:
        Operation().with_changes(**{field: value})
    assert info.value.fields == (field,)
    assert field in str(info.value)
    assert isinstance(info.value, DesignError)  # reported like any design error


def test_unknown_material_and_unknown_field():
    with pytest.raises(OperationError) as info:
        Operation(material="Cheese")
    assert info.value.fields == ("material",)
    with pytest.raises(OperationError, match="spindle"):
        Operation().with_changes(spindle=3)


@pytest.mark.parametrize(
    ("changes", "field"),
    [({"radial_depth": 12.5}, "radial_depth"), ({"axial_depth": 27.0}, "axial_depth"),
     ({"stickout": 90.0}, "stickout"), ({"stickout": 10.0, "axial_depth": 12.0}, "stickout")],
)  # fmt: skip
def test_engagement_larger_than_the_tool(changes, field):
    d = ToolDesign()  # Ø12, flutes 26 mm, 77.5 mm long
    op = Operation().with_changes(**changes)
    with pytest.raises(OperationError) as info:
        check_fits(d, op)
    assert field in info.value.fields


def test_full_slotting_fits():
    d = ToolDesign()
    check_fits(d, Operation(radial_depth=d.diameter, axial_depth=d.flute_length))


def test_dict_form_rejects_unknown_and_fills_missing_fields():
    op = Operation.from_dict({"rpm": 1200})
    assert op.rpm == 1200.0
    assert op.material == Operation().material
    with pytest.raises(OperationError, match="colour"):
        Operation.from_dict({"colour": "red"})
    with pytest.raises(OperationError):
        Operation.from_dict([1, 2])


def test_thesis_chapter_5_preset():
    op = Operation.preset("thesis-ch5")
    assert (op.material, op.rpm, op.feed_per_tooth) == ("Ti-6Al-4V", 1273.0, 0.03897)
    assert (op.radial_depth, op.axial_depth) == (2.0, 1.0)
    d = preset_design("thesis-ch5")
    assert (d.diameter, d.flutes, d.core_radius, d.rake_angle, d.relief_angle) == (
        20.0, 4, 7.0, 12.0, 30.0
    )  # fmt: skip
    check_fits(d, op)
    assert set(PRESETS) >= {"default", "thesis-ch5"}
    with pytest.raises(OperationError, match="thesis-ch5"):
        Operation.preset("nope")
