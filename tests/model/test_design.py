"""ToolDesign: validation names the field, JSON round trip, atomic writes, presets, random sweep."""

import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from endmill_gui.model import DesignError, ToolDesign, edge_spline, edges, envelope
from endmill_gui.model.files import atomic_write


def raises_on(field, **changes):
    with pytest.raises(DesignError) as info:
        ToolDesign().with_changes(**changes)
    assert field in info.value.fields, (info.value.fields, str(info.value))
    assert isinstance(info.value, ValueError)
    return info.value


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("flute_length", -1.0),
        ("flute_length", math.nan),
        ("corner_radius", -0.5),
        ("corner_radius", math.nan),
        ("fillet_center_radius", -1.0),
        ("rake_length", -0.1),
        ("clearance_length", math.inf),
        ("shank_length", math.nan),
        ("taper_angle", -1.0),
        ("taper_angle", 45.0),
        ("helix_angle", 90.0),
        ("helix_angle", -5.0),
        ("rake_angle", 60.0),
        ("relief_angle", math.nan),
        ("core_contact_angle", 200.0),
        ("flutes", 1),
        ("flutes", 2.5),
        ("flutes", "4"),
        ("flutes", True),
        ("flutes", 0),
        ("hand", "up"),
        ("hand", None),
        ("edge_law", "spiral"),
        ("spline_method", "nurbs"),
        ("spline_tolerance", 0.0),
        ("taylor_order", 1),
        ("w3", 0.0),
        ("p2_radius", "far"),
        ("flutes", 10**400),  # a JSON integer too large for a float
        ("flute_length", -(10**400)),
        ("flutes", float("inf")),
    ],
)
def test_invalid_values_name_their_field(field, value):
    message = str(raises_on(field, **{field: value}))
    assert field in message


def test_whole_float_for_an_integer_field_becomes_an_int():
    d = ToolDesign().with_changes(flutes=6.0, taylor_order=4.0)
    assert type(d.flutes) is int
    assert type(d.taylor_order) is int
    assert len(edges.cutting_edges(d, 10)) == 6
    assert ToolDesign.from_json_text(d.to_json_text()) == d


def test_numpy_scalars_become_python_numbers():
    d = ToolDesign(flutes=np.int64(3), corner_radius=np.float32(0.5), helix_angle=np.float64(30))
    assert type(d.flutes) is int
    assert type(d.corner_radius) is float
    assert d.corner_radius == 0.5
    assert ToolDesign.from_json_text(d.to_json_text()) == d


def test_corner_radius_larger_than_flute_length():
    raises_on("corner_radius", corner_radius=5.0, fillet_center_radius=5.5, flute_length=4.0)


def test_core_radius_not_below_tool_radius():
    err = raises_on("core_radius", core_radius=6.0)
    assert "R_K" in str(err)
    raises_on("core_radius", core_radius=7.5)


def test_ball_with_constant_helix_is_refused_with_advice():
    err = raises_on("edge_law", fillet_center_radius=0.0, corner_radius=6.0)
    assert "constant-lead" in str(err)
    ToolDesign().with_changes(fillet_center_radius=0.0, corner_radius=6.0, edge_law="constant-lead")


def test_no_radius_at_all():
    raises_on("fillet_center_radius", fillet_center_radius=0.0, corner_radius=0.0)


def test_unknown_field():
    with pytest.raises(DesignError) as info:
        ToolDesign().with_changes(diameter=12.0)
    assert info.value.fields == ("diameter",)


def test_default_is_a_four_flute_12_mm_corner_radius_end_mill():
    d = ToolDesign()
    assert d.flutes == 4
    assert d.diameter == pytest.approx(12.0)
    assert d.corner_radius > 0
    assert d.fillet_center_radius > 0


@pytest.mark.parametrize("name", ToolDesign.preset_names())
def test_presets_load_and_round_trip(name, tmp_path):
    d = ToolDesign.preset(name)
    assert ToolDesign.from_dict(json.loads(json.dumps(d.to_dict()))) == d
    path = d.to_json(tmp_path / f"{name}.json")
    assert ToolDesign.from_json(path) == d
    assert json.loads(path.read_text())["version"] == 1


def test_required_presets_exist():
    names = set(ToolDesign.preset_names())
    assert {
        "thesis-table-2.1",
        "thesis-table-4.2",
        "thesis-table-4.3",
        "flat",
        "ball",
        "bull-nose",
        "tapered-ball",
    } <= names
    t21 = ToolDesign.preset("thesis-table-2.1")
    assert (t21.fillet_center_radius, t21.corner_radius, t21.flute_length) == (7, 3, 40)
    assert (t21.taper_angle, t21.helix_angle) == (4, 40)
    with pytest.raises(DesignError):
        ToolDesign.preset("no-such-tool")


def write_doc(tmp_path, mutate):
    doc = json.loads(ToolDesign().to_json_text())
    mutate(doc)
    path = tmp_path / "d.json"
    path.write_text(json.dumps(doc))
    return path


def test_json_missing_field(tmp_path):
    path = write_doc(tmp_path, lambda doc: doc["design"].pop("helix_angle"))
    with pytest.raises(DesignError) as info:
        ToolDesign.from_json(path)
    assert info.value.fields == ("helix_angle",)


@pytest.mark.parametrize(
    ("field", "value"),
    [("flute_length", "26"), ("flutes", 4.5), ("hand", 1), ("w1", None), ("taper_angle", [0])],
)
def test_json_mistyped_field(tmp_path, field, value):
    path = write_doc(tmp_path, lambda doc: doc["design"].__setitem__(field, value))
    with pytest.raises(DesignError) as info:
        ToolDesign.from_json(path)
    assert field in info.value.fields


@pytest.mark.parametrize(
    "text",
    [
        "",
        "{",
        "[1, 2]",
        '{"schema": "other", "version": 1, "design": {}}',
        '{"schema": "endmill-studio/design", "version": 99, "design": {}}',
        '{"schema": "endmill-studio/design", "version": 1, "design": 5}',
    ],
)
def test_damaged_json_files(tmp_path, text):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(DesignError):
        ToolDesign.from_json(path)


def test_json_unknown_field_and_missing_file(tmp_path):
    path = write_doc(tmp_path, lambda doc: doc["design"].__setitem__("colour", "red"))
    with pytest.raises(DesignError) as info:
        ToolDesign.from_json(path)
    assert info.value.fields == ("colour",)
    with pytest.raises(DesignError):
        ToolDesign.from_json(tmp_path / "missing.json")


def test_atomic_write_leaves_no_partial_file(tmp_path, monkeypatch):
    path = tmp_path / "design.json"
    old = ToolDesign.preset("flat")
    old.to_json(path)
    before = path.read_bytes()

    def half_then_fail(self, text, *args, **kwargs):
        with open(self, "w", encoding="utf-8") as fh:
            fh.write(text[: len(text) // 2])
        raise OSError("disk full")

    monkeypatch.setattr(Path, "write_text", half_then_fail)
    with pytest.raises(OSError, match="disk full"):
        ToolDesign().to_json(path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["design.json"]
    assert ToolDesign.from_json(path) == old

    fresh = tmp_path / "new.json"
    with pytest.raises(RuntimeError):
        atomic_write(fresh, lambda tmp: (tmp.write_text("{"), (_ for _ in ()).throw(RuntimeError)))
    assert not fresh.exists()
    assert sorted(os.listdir(tmp_path)) == ["design.json"]


# --- what a valid design must do (the sweeps in test_sweep.py call it) ------------------------
def check_valid(d):
    z = np.linspace(*envelope.z_range(d), 500)
    assert np.all(np.isfinite(edges.lag_angle(d, z)))
    assert np.all(np.isfinite(edges.lag_angle(d, z + 5.0)))
    curves = edges.cutting_edges(d, 200)
    assert len(curves) == d.flutes
    assert all(np.all(np.isfinite(c)) for c in curves)
    # keep the sweep fast: every method, at a tolerance that scales with the tool
    tol = max(d.spline_tolerance, 2e-3 * d.reference_radius, 0.02)
    for method in ("lsq", "taylor", "interpolate"):
        fit = edge_spline.fit(d, tol, method)
        assert np.isfinite(fit.max_error)
        assert fit.max_error <= tol
        assert np.all(np.isfinite(fit.spline.c))
