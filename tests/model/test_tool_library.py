"""ISO 13399 properties and the FreeCAD tool bit, against sizes computed by hand."""

from __future__ import annotations

import json
import math

import pytest

from endmill_gui.model import ToolDesign, tool_library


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
    assert v["CCC"] is None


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
