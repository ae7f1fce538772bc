"""The B-rep of the tool: one valid closed solid that agrees with the model's own sections."""

from __future__ import annotations

import numpy as np
import pytest
from OCP.Bnd import Bnd_Box
from OCP.BRep import BRep_Builder
from OCP.BRepAlgoAPI import BRepAlgoAPI_Common
from OCP.BRepBndLib import BRepBndLib
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeSolid,
    BRepBuilderAPI_MakeVertex,
    BRepBuilderAPI_Sewing,
)
from OCP.BRepExtrema import BRepExtrema_DistShapeShape
from OCP.gp import gp_Pnt
from OCP.TopAbs import TopAbs_EDGE, TopAbs_SHELL
from OCP.TopoDS import TopoDS, TopoDS_Compound
from probes import (
    area_integral,
    check_sections,
    section_errors,
    section_points,
    tool_solid,
)

from endmill_gui.cad import body, booleans
from endmill_gui.cad import neck as cad_neck
from endmill_gui.model import DesignError, ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.mesh.body import REGION_NAMES

PRESETS = ToolDesign.preset_names()


def built(name: str) -> body.ToolSolid:
    return tool_solid(ToolDesign.preset(name), end_cuts=False)  # the sweep


@pytest.mark.parametrize("name", PRESETS)
def test_volume_matches_the_area_integral_and_the_mesh(name):
    d = ToolDesign.preset(name)
    brep = built(name)
    reference = area_integral(d)
    assert brep.volume == pytest.approx(reference, rel=1e-4)  # 0.1 % asked; 4e-5 reached (ball)
    assert brep.volume == pytest.approx(solid.body_mesh(d, "full").volume, rel=1e-3)


@pytest.mark.parametrize("name", PRESETS)
def test_faces_per_region_and_tooth(name):
    d = ToolDesign.preset(name)
    brep = built(name)
    n = d.flutes
    counts = {r: brep.regions.count(i) for i, r in enumerate(REGION_NAMES)}
    assert counts == {
        "tip": 0 if d.is_ball else 1,
        "rake face": n,
        "flute": n,
        "clearance": n,
        "land": n,
        "neck": 4 * n + 1,  # the sweep's faces over the neck and the disk's
        "shank": 1,
        "end face": 1,
        "end land": 0,  # the sweep, unground (the ground end: `test_end_cuts`)
        "end clearance": 0,
        "gash": 0,
    }
    assert len(set(brep.names)) == len(brep.names)
    assert {f"rake face {k}" for k in range(1, n + 1)} <= set(brep.names)
    assert "neck 1 (flute)" in brep.names


def test_sewing_leaves_no_free_edge_and_ball_apex_is_degenerate():
    brep = built("ball")
    counts = body.edge_face_counts(brep.shape)
    assert (counts == 2).all()
    n_edges = len(body.shapes(brep.shape, TopAbs_EDGE))
    assert n_edges > len(counts)  # the apex's degenerate edges are left out of the count


def _distance(shape, point) -> float:
    vertex = BRepBuilderAPI_MakeVertex(gp_Pnt(*point)).Vertex()
    dist = BRepExtrema_DistShapeShape(vertex, shape)
    return dist.Value()


@pytest.mark.parametrize("name", ["default", "thesis-table-2.1", "ball"])
def test_cutting_edges_are_brep_edges(name):
    """Points of the exact cutting edge lie on the solid's edges, not merely on its faces."""
    d = ToolDesign.preset(name)
    brep = built(name)
    compound = TopoDS_Compound()
    builder = BRep_Builder()
    builder.MakeCompound(compound)
    for e in body.shapes(brep.shape, TopAbs_EDGE):
        builder.Add(compound, e)
    for edge in edges.cutting_edges(d, 7):
        for point in edge[1:]:
            assert _distance(compound, point) < 1e-4


def _neck_case(key: str) -> ToolDesign:
    """Necks to probe: the default's, one whose wheel meets the shank at a right angle
    (run-out length = flute depth, the disk's radius rising like a square root at the end),
    a 3-flute one with a thinner shank."""
    d = ToolDesign()
    return {
        "default": d,
        "right-angle": d.with_changes(neck_runout_length=d.flute_depth),
        "thin-shank": ToolDesign.preset("flat").with_changes(shank_diameter=8.0),
    }[key]


def _neck_solid(key: str) -> body.ToolSolid:
    return tool_solid(_neck_case(key), end_cuts=False)  # the neck is what matters


NECK_CASES = ["default", "right-angle", "thin-shank"]


@pytest.mark.parametrize("key", NECK_CASES)
def test_the_neck_slab_holds_the_area_integral(key):
    """The solid between just above the flutes and the shank: ∫A dz over the exact union."""
    d = _neck_case(key)
    z0, z1 = d.flute_end + 0.01, d.neck_end + 0.5
    slab = BRepAlgoAPI_Common(_neck_solid(key).shape, _box(-50, -50, z0, 50, 50, z1)).Shape()
    assert body.volume(slab) == pytest.approx(area_integral(d, z0, z1), rel=2e-4)  # 8e-5


@pytest.mark.parametrize("key", NECK_CASES)
def test_neck_sections_near_its_ends_lie_on_the_exact_union(key):
    """Where the disk leaves the core (its tangent start) and where the tips dive into it."""
    d = _neck_case(key)
    start = float(cad_neck.neck_z(d, cad_neck.tangent_start(d, body.DEFAULT_TOLERANCE)))
    heights = [
        (d.flute_end + start) / 2,
        start + 0.01,
        (d.flute_end + d.neck_end) / 2,
        d.neck_end - 0.01,
        d.neck_end - 1e-4,
    ]
    for z in heights:
        to_model, from_model = section_errors(d, _neck_solid(key).shape, z)
        assert to_model < body.DEFAULT_TOLERANCE, f"z = {z:.4f}"
        assert from_model < body.DEFAULT_TOLERANCE, f"z = {z:.4f}"


def test_the_disk_and_the_shank_are_one_face_each():
    brep = _neck_solid("thin-shank")
    d = _neck_case("thin-shank")
    for name, (lo, hi) in {
        "neck": (d.flute_end, d.neck_end),
        "shank": (d.neck_end, d.shank_end),
    }.items():
        box = Bnd_Box()
        BRepBndLib.Add_s(brep.faces[brep.names.index(name)], box)
        assert lo - 1e-3 < box.CornerMin().Z(), name
        assert box.CornerMax().Z() < hi + 1e-3, name
    shank = section_points(brep.shape, d.neck_end + 0.3)
    assert np.abs(np.hypot(*shank.T) - d.shank_radius).max() < 1e-6


@pytest.mark.parametrize("name", ["default", "tapered-ball", "bull-nose"])
def test_sections_at_random_heights_lie_on_the_models(name):
    d = ToolDesign.preset(name)
    check_sections(d, built(name).shape, body.DEFAULT_TOLERANCE, np.random.default_rng(3))


def test_the_tightest_tolerance_is_met():
    """The range's 1e-4 mm on the fluted part and the neck (against 1e-5 mm polygons, the
    neck's exact union) and on the shank's circle."""
    d = ToolDesign.preset("thesis-table-4.2")
    tol = body.TOLERANCE_RANGE[0]
    tight = body.tool_solid(d, tol)
    for z in (d.tip_z + 0.3, 11.7, (d.flute_end + d.neck_end) / 2, d.neck_end - 0.01):
        to_model, from_model = section_errors(d, tight.shape, z)
        assert to_model < tol, f"z = {z:.4f}"
        assert from_model < tol, f"z = {z:.4f}"
    shank = section_points(tight.shape, d.neck_end + 1.0)
    assert np.abs(np.hypot(*shank.T) - d.shank_radius).max() < tol


def _shell(faces):
    sewing = BRepBuilderAPI_Sewing(body.SEWING_TOLERANCE)
    for f in faces:
        sewing.Add(f)
    sewing.Perform()
    return sewing.SewedShape()


# a tapered 2-flute ball with a thin shank: OCC's exact fuse of the neck's disk on the sweep
# finds no intersection and leaves both solids whole (`body.NECK_FUZZY`)
TAPERED_BALL = ToolDesign().with_changes(
    end_type="ball", diameter=15.444297335757788, corner_radius=7.729211632867079,
    flute_length=25.577143345222712, taper_angle=2.449608242320363, flutes=2,
    edge_law="constant-lead", core_ratio=0.6822489296368353, relief_angle=13.00045946707835,
    clearance_angle=25.259351291748587, clearance_length_ratio=0.056393815280146566,
    p3_radius_ratio=0.2588012475045278, p3_angle=-1.5995633408522394, w1=0.9726113632311807,
    w3=0.05, w4=1.217461364924638, w5=1.0000011891126632, w6=2.6522234949244536,
    neck_runout_length=6.27, shank_diameter=9.332794229578592, shank_length=39.15214813469445,
    ball_centre_ratio=0.04546238400131958, spline_tolerance=0.012680424723913453,
    taylor_order=6,
)  # fmt: skip


def test_a_neck_the_exact_fuse_misses_is_fused_all_the_same():
    brep = tool_solid(TAPERED_BALL, end_cuts=False)
    body.check(brep.shape, expected_faces=len(brep.faces))
    assert brep.volume == pytest.approx(area_integral(TAPERED_BALL), rel=1e-4)


def test_a_neck_no_fuse_can_make_names_the_fields_to_move(monkeypatch):
    tries = []

    def failing(*args):
        tries.append(args[3:])  # the fuzzy value, when given
        raise DesignError("the neck's fuse leaves 2 solids, not one", ())

    monkeypatch.setattr(body, "_neck_fuse", failing)
    with pytest.raises(DesignError, match="neck run-out length or the shank diameter") as raised:
        body.tool_solid(ToolDesign.preset("flat"), end_cuts=False)
    assert set(raised.value.fields) == {"neck_runout_length", "shank_diameter"}
    assert "leaves 2 solids" in str(raised.value)
    assert [len(t) for t in tries] == [0, 1]  # exact, then fuzzy
    assert tries[1][0] > 0.0


def test_check_refuses_a_solid_from_an_open_shell():
    brep = built("flat")
    open_shell = _shell(brep.faces[1:])  # the first rake face left out
    shell = TopoDS.Shell(body.shapes(open_shell, TopAbs_SHELL)[0])
    leaky = BRepBuilderAPI_MakeSolid(shell).Solid()  # "succeeds"
    with pytest.raises(DesignError, match="edges not shared by two faces"):
        body.check(leaky)


def test_check_refuses_two_solids_and_loose_faces():
    flat, ball = built("flat"), built("ball")
    both = TopoDS_Compound()
    builder = BRep_Builder()
    builder.MakeCompound(both)
    builder.Add(both, flat.shape)
    builder.Add(both, ball.shape)
    with pytest.raises(DesignError, match="2 solids"):
        body.check(both)
    with pytest.raises(DesignError, match="faces instead of"):
        body.check(flat.shape, expected_faces=len(flat.faces) + 1)


@pytest.mark.parametrize("tol", [0.0, 1e-6, 5e-5, 0.5, float("nan")])
def test_tolerance_out_of_range_is_a_design_error(tol):
    with pytest.raises(DesignError, match="CAD tolerance"):
        body.tool_solid(ToolDesign(), tol)


def _box(x0, y0, z0, x1, y1, z1):
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox

    return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape()


def test_a_cut_volume_trims_the_solid_and_names_follow():
    """An end cut as OCC boolean: 5 mm off the shank's end; πr²·5 less, names kept."""
    d = ToolDesign()
    brep = built("default")
    top = d.shank_end - 5.0
    trimmed = booleans.cut(
        brep, _box(-20, -20, top, 20, 20, d.shank_end + 1), REGION_NAMES.index("end face")
    )
    removed = np.pi * d.shank_radius**2 * 5.0
    assert trimmed.volume == pytest.approx(brep.volume - removed, rel=1e-7)
    assert trimmed.names.count("end face") == 1
    assert sorted(n for n in trimmed.names if n.startswith("shank")) == sorted(
        n for n in brep.names if n.startswith("shank")
    )
    end = trimmed.faces[trimmed.names.index("end face")]
    box = Bnd_Box()
    BRepBndLib.Add_s(end, box)
    assert box.CornerMin().Z() == pytest.approx(top, abs=1e-5)  # the new face, not the old one


def test_a_cut_through_the_ball_apex_leaves_one_named_flat():
    d = ToolDesign.preset("ball")
    brep = built("ball")
    flat = d.tip_z + 0.5
    cut = booleans.cut(brep, _box(-20, -20, d.tip_z - 1, 20, 20, flat), REGION_NAMES.index("tip"))
    assert cut.names.count("tip") == 1
    cap = area_integral(d, d.tip_z, flat)
    assert cut.volume == pytest.approx(brep.volume - cap, rel=1e-6)  # 0.15 % of the cap
