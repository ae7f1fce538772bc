"""STEP and IGES files of the tool read back by OpenCascade's own readers."""

from __future__ import annotations

import os

import numpy as np
import pytest
from OCP.Bnd import Bnd_Box
from OCP.BRepBndLib import BRepBndLib
from OCP.IFSelect import IFSelect_ReturnStatus
from OCP.IGESControl import IGESControl_Reader
from OCP.TopAbs import TopAbs_FACE
from probes import area_integral, design_sweep, tool_solid
from test_body import check_sections

from endmill_gui.cad import body, exchange
from endmill_gui.model import DesignError, ToolDesign, end_geometry, end_mesh, solid
from endmill_gui.model.solid import REGION_NAMES

SWEEP = design_sweep(2, 7)  # a default and a flat end (a ball's B-rep is the swept one)
CASES = [ToolDesign.preset(n) for n in ToolDesign.preset_names()] + SWEEP


def _z_extent(face) -> tuple[float, float]:
    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(face, box, False, False)  # the trimmed face, not its surface's poles
    return box.CornerMin().Z(), box.CornerMax().Z()


def _check_names_by_place(d, shape, names) -> None:
    """Each face's name says where along z it lies: the names stayed on their faces."""
    gap = 1e-3
    zones = {
        "tip": (d.tip_z - gap, d.tip_z + gap),
        "end face": (d.shank_end - gap, d.shank_end + gap),
        "neck": (d.flute_end - gap, d.neck_end + gap),
        "shank": (d.neck_end - gap, d.shank_end + gap),
    }
    for face, name in zip(body.shapes(shape, TopAbs_FACE), names, strict=True):
        region = next(r for r in sorted(REGION_NAMES, key=len, reverse=True) if name.startswith(r))
        lo, hi = zones.get(region, (d.tip_z - gap, d.flute_end + gap))
        z0, z1 = _z_extent(face)
        assert lo <= z0, name
        assert z1 <= hi, name


@pytest.mark.parametrize("d", CASES, ids=[*ToolDesign.preset_names(), "r1", "r2"])
def test_step_reads_back_as_the_same_named_solid(d, tmp_path):
    brep = tool_solid(d)
    path = exchange.write_step(brep, tmp_path / "tool.step")
    shape, names = exchange.read_step(path)
    body.check(shape, expected_faces=len(brep.faces))  # valid, one closed solid
    # the end ground where the design has end teeth; a ball's or a large corner's B-rep
    # stays the swept one (README, "Ball ends and large corners")
    ground = end_geometry.has_end(d)
    volume = body.volume(shape)
    assert volume == pytest.approx(area_integral(d, end_cuts=ground), rel=1e-3)
    mesh = end_mesh.tool_mesh(d, "full") if ground else solid.body_mesh(d, "full")
    assert volume == pytest.approx(mesh.volume, rel=1e-3)
    assert sorted(names) == sorted(brep.names)
    _check_names_by_place(d, shape, names)
    rng = np.random.default_rng(len(names))
    check_sections(d, shape, body.DEFAULT_TOLERANCE, rng, count=2, end_cuts=ground)


def test_step_file_is_ap214_in_mm_with_colours(tmp_path):
    brep = tool_solid(ToolDesign())
    text = exchange.write_step(brep, tmp_path / "tool.stp").read_text()
    assert "AUTOMOTIVE_DESIGN" in text  # AP214
    assert "SI_UNIT(.MILLI.,.METRE.)" in text
    assert text.count("ADVANCED_FACE('rake face") == ToolDesign().flutes
    colours = {
        tuple(round(float(v), 4) for v in line.split(",")[-3:])
        for line in (t.rstrip(");") for t in text.splitlines() if "COLOUR_RGB" in t)
    }
    expected = {
        tuple(round(int(solid.REGION_COLORS[r][i : i + 2], 16) / 255, 4) for i in (1, 3, 5))
        for r in REGION_NAMES
    }
    assert colours == expected  # every region of the default design, in the viewport's colours


def test_iges_reads_back_as_onetool_solid(tmp_path):
    d = ToolDesign.preset("bull-nose")
    brep = tool_solid(d)
    path = exchange.write_iges(brep, tmp_path / "tool.igs")
    reader = IGESControl_Reader()
    assert reader.ReadFile(str(path)) == IFSelect_ReturnStatus.IFSelect_RetDone
    reader.TransferRoots()
    shape = reader.OneShape()
    assert body.volume(shape) == pytest.approx(brep.volume, rel=1e-4)
    body.check(shape)


def test_a_failed_write_leaves_no_file(tmp_path, monkeypatch):
    brep = tool_solid(ToolDesign.preset("flat"))
    target = tmp_path / "tool.step"
    monkeypatch.setattr(exchange.STEPCAFControl_Writer, "Transfer", lambda *a: False)
    with pytest.raises(DesignError, match="could not translate"):
        exchange.write_step(brep, target)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize(("writer", "name"), [("write_step", "tool.igs"), ("write_iges", "a.step")])
def test_wrong_suffix_is_refused(writer, name, tmp_path):
    with pytest.raises(DesignError, match="file name must end in"):
        getattr(exchange, writer)(tool_solid(ToolDesign.preset("flat")), tmp_path / name)
    assert os.listdir(tmp_path) == []


def test_reading_a_file_that_is_no_step_is_a_design_error(tmp_path):
    bad = tmp_path / "bad.step"
    bad.write_text("ISO-10303-21;\nnonsense\n")
    with pytest.raises(DesignError, match="STEP file"):
        exchange.read_step(bad)


def test_a_step_file_with_coloured_but_unnamed_faces_reads_with_empty_names(tmp_path):
    from OCP.Interface import Interface_Static

    brep = tool_solid(ToolDesign.preset("flat"))
    exchange.document(brep)  # registers the parameters
    Interface_Static.SetIVal_s("write.stepcaf.subshapes.name", 0)
    try:
        path = exchange.write_step(brep, tmp_path / "unnamed.step")
    finally:
        Interface_Static.SetIVal_s("write.stepcaf.subshapes.name", 1)
    shape, names = exchange.read_step(path)  # the faces have colour labels, but no names
    assert names == [""] * len(brep.faces)
    assert body.volume(shape) == pytest.approx(brep.volume, rel=1e-6)
