"""ISO 13399 properties and the FreeCAD tool bit, against sizes computed by hand."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from endmill_gui.model import ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.export import tool_library


def _values(d):
    return {p.symbol: p.value for p in tool_library.iso13399(d)}


def test_iso13399_of_the_tapered_thesis_preset_by_hand():
    # Table 2.1: Rs = 7, R = 3, α = 4°, L = 40, shank radius 13; neck run-out 6, shank 45
    d = ToolDesign.preset("thesis-table-2.1")
    rk = 7.0 + 3.0 * math.cos(math.radians(4.0))  # 9.992692...
    ls = 3.0 * math.sin(math.radians(4.0))  # 0.209269...
    apmx = 40.0 - ls + 3.0
    v = _values(d)
    assert v["DC"] == pytest.approx(2 * rk, abs=1e-12)
    assert v["DC"] == pytest.approx(19.985384, abs=1e-6)
    assert v["DCON"] == pytest.approx(26.0)
    assert v["APMX"] == pytest.approx(apmx, abs=1e-12)
    assert v["APMX"] == pytest.approx(42.790731, abs=1e-6)
    assert v["LU"] == pytest.approx(apmx + d.neck_runout_length)
    assert v["LS"] == pytest.approx(d.shank_length)
    assert v["LF"] == v["OAL"] == pytest.approx(apmx + d.neck_runout_length + d.shank_length)
    assert v["RE"] == 3.0
    assert v["NOF"] == d.flutes
    assert v["FHA"] == 40.0
    assert v["HAND"] == "R"
    assert v["CCC"] is True  # R = 3 > 0.1·D: a ground centre, its edges run to the axis
    assert v["DCX"] == pytest.approx(2 * (rk + 40.0 * math.tan(math.radians(4.0))), abs=1e-12)
    assert v["DCX"] == pytest.approx(25.579529, abs=1e-6)


def test_iso13399_of_the_default_design_by_hand():
    v = _values(ToolDesign())  # Rs 5.5, R 0.5, L 26, run-out 6, shank 45 x r6
    assert (v["DC"], v["DCON"], v["APMX"], v["LU"], v["OAL"], v["RE"]) == pytest.approx(
        (12.0, 12.0, 26.5, 32.5, 77.5, 0.5)
    )


def test_every_symbol_has_a_meaning_and_the_order_is_the_table():
    props = tool_library.iso13399(ToolDesign())
    assert [p.symbol for p in props] == list(tool_library.ISO_SYMBOLS)
    assert all(p.meaning for p in props)


@pytest.mark.parametrize(
    ("name", "shape", "corner"),
    [("flat", "Endmill", None), ("ball", "Ballend", None), ("bull-nose", "Bullnose", True)],
)
def test_fctb_shapes_and_parameters(name, shape, corner, tmp_path):
    d = ToolDesign.preset(name)
    path = tool_library.write_fctb(d, tmp_path / f"{name}.fctb")
    bit = json.loads(path.read_text())
    assert bit["version"] == 2
    assert bit["name"] == name
    assert bit["shape-type"] == shape
    assert bit["shape"] == f"{shape.lower()}.fcstd"
    p = bit["parameter"]
    assert p["Diameter"] == f"{d.diameter:.4f} mm"
    assert p["CuttingEdgeHeight"] == f"{d.flute_end - d.tip_z:.4f} mm"
    assert p["Length"] == f"{d.shank_end - d.tip_z:.4f} mm"
    assert p["ShankDiameter"] == f"{2 * d.shank_radius:.4f} mm"
    assert p["Flutes"] == d.flutes
    assert ("CornerRadius" in p) == bool(corner)
    if corner:
        assert p["CornerRadius"] == f"{d.corner_radius:.4f} mm"
        assert float(p["FlatRadius"].split()[0]) == pytest.approx(d.diameter / 2 - d.corner_radius)


def _inner_end_radius(d) -> float:
    """Smallest distance (mm) from the axis that an end cutting edge reaches."""
    return min(float(np.hypot(e[:, 0], e[:, 1]).min()) for e in cutting_edges.end_edges(d, 200))


@pytest.mark.parametrize(
    ("name", "changes", "centre"),
    [
        ("flat", {}, True),  # 2 of 4 teeth to the centre
        ("flat", {"centre_teeth": 0, "centre_gap_ratio": 0.05}, False),
        ("default", {"centre_teeth": 1, "flutes": 3}, True),
        ("default", {"centre_teeth": 0}, False),
        ("ball", {"centre_teeth": 0}, True),  # a ball's ground centre: its chisel crosses the axis
        ("thesis-table-2.1", {"centre_teeth": 0}, True),  # R > 0.1·D: ground as a ball is
    ],
)
def test_centre_cutting_is_whether_an_end_edge_reaches_the_axis(name, changes, centre):
    d = ToolDesign.preset(name).with_changes(**changes)
    assert _values(d)["CCC"] is centre
    # the end edges' own geometry: to the axis (within the web, 0.002·D), or to the centre gap
    assert (_inner_end_radius(d) < 0.005 * d.diameter) is centre


@pytest.mark.parametrize("name", ["flat", "ball", "bull-nose"])
@pytest.mark.parametrize(("hand", "direction"), [("right", "Forward"), ("left", "Reverse")])
def test_fctb_is_carbide_turning_the_way_of_its_hand(name, hand, direction, tmp_path):
    d = ToolDesign.preset(name).with_changes(hand=hand)
    p = json.loads(tool_library.write_fctb(d, tmp_path / "t.fctb").read_text())["parameter"]
    assert p["Material"] == "Carbide"  # FreeCAD's Material enumeration: HSS, Carbide
    assert p["SpindleDirection"] == direction  # FreeCAD's: Forward (M3, clockwise), Reverse


def _largest_edge_diameter(d) -> float:
    """2 × the largest distance (mm) of the cutting edges' points from the axis."""
    return 2 * max(float(np.hypot(e[:, 0], e[:, 1]).max()) for e in edges.cutting_edges(d, 400))


@pytest.mark.parametrize("name", ["thesis-table-2.1", "thesis-table-4.2", "tapered-ball"])
def test_a_tapered_fctb_is_as_large_as_the_largest_cutting_edge(name, tmp_path):
    d = ToolDesign.preset(name)
    bit = json.loads(tool_library.write_fctb(d, tmp_path / "t.fctb").read_text())
    p = bit["parameter"]
    diameter = float(p["Diameter"].split()[0])
    reach = _largest_edge_diameter(d)
    assert reach > d.diameter + 0.1  # the tool is tapered: DC would under-size it
    assert diameter >= reach - 1e-4  # the collision model is never smaller than the tool
    assert diameter == pytest.approx(reach, abs=1e-3)
    if name == "thesis-table-2.1":
        assert diameter == pytest.approx(25.5795, abs=1e-4)
    assert "largest cutting diameter" in p["Notes"]
    assert p["Diameter"] in p["Notes"]
    if "CornerRadius" in p:  # FreeCAD's bull nose: Diameter = 2·(FlatRadius + CornerRadius)
        flat, corner = (float(p[k].split()[0]) for k in ("FlatRadius", "CornerRadius"))
        assert 2 * (flat + corner) == pytest.approx(diameter, abs=2e-4)


def test_an_untapered_fctb_is_at_dc_without_notes(tmp_path):
    d = ToolDesign.preset("bull-nose")
    p = json.loads(tool_library.write_fctb(d, tmp_path / "t.fctb").read_text())["parameter"]
    assert float(p["Diameter"].split()[0]) == pytest.approx(_largest_edge_diameter(d), abs=1e-3)
    assert p["Diameter"] == f"{d.diameter:.4f} mm"
    assert "Notes" not in p
