"""The end of the tool: cut volumes, clipped sections, the cut mesh and the end edges."""

import json
import math

import manifold3d
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon

from endmill_gui.model import (
    DesignError,
    ToolDesign,
    edges,
    end_geometry,
    end_mesh,
    end_section,
    section,
    solid,
)
from endmill_gui.model.migrations import END_DEFAULTS

ENDED = [n for n in ToolDesign.preset_names() if end_geometry.has_end(ToolDesign.preset(n))]


def test_version_4_defaults_are_the_designs():
    d = ToolDesign()
    assert END_DEFAULTS == {name: getattr(d, name) for name in END_DEFAULTS}
    assert set(END_DEFAULTS) == set(ToolDesign.fields_in_group("End teeth & gash"))


def test_a_version_3_file_opens_with_the_default_end(tmp_path):
    d = ToolDesign.preset("flat")
    doc = json.loads(d.to_json_text())
    doc["version"] = 3
    for name in END_DEFAULTS:
        del doc["design"][name]
    changed = ToolDesign.from_json_text(json.dumps(doc))
    assert changed == d


def test_end_edge_closed_form_and_it_meets_the_side_edge():
    d = ToolDesign.preset("thesis-table-4.3")
    e = end_geometry.end_edges(d, 11)
    assert len(e) == 4
    straight = e[0][e[0][:, 0] < 8.0]  # inside the rake face's reach: the straight edge
    # tooth 0 along +x: z = (Rs - x)·tan δ from the corner (10, 0, 0) to the axis
    np.testing.assert_allclose(straight[:, 1], 0.0, atol=1e-12)
    np.testing.assert_allclose(
        straight[:, 2], (10.0 - straight[:, 0]) * math.tan(math.radians(2.0)), atol=1e-12
    )
    np.testing.assert_allclose(e[0][0], edges.edge_points(d, [d.tip_z])[0], atol=1e-12)
    assert np.linalg.norm(e[0][-1, :2]) == pytest.approx(0.0, abs=1e-12)  # centre cutting
    assert np.linalg.norm(e[1][-1, :2]) == pytest.approx(0.02 * 20.0)  # stops at the gap
    # near A the edge leaves the line for the rake face, behind it (+y for right hand)
    assert (e[0][1:3, 1] > 1e-3).all()


@pytest.mark.parametrize("name", ENDED)
def test_end_edges_lie_on_the_cut_faces_and_in_the_section(name):
    d = ToolDesign.preset(name)
    tol = 1e-3 * d.diameter
    for edge in end_geometry.end_edges(d, 25):
        inner = edge[1:-1]
        for cut in end_geometry.cuts(d):
            # no edge point lies more than tol inside a cut (the wheel leaves it)
            depth = (inner @ cut.normals.T - cut.offsets).max(axis=1)
            assert (depth > -tol).all(), cut.kind
        for p in inner[::4]:
            body = Polygon(section.polygon_at(d, p[2]))
            assert body.buffer(tol).contains(Point(p[:2]))


def _mesh_slice_area(mesh: solid.BodyMesh, z: float) -> float:
    """Area of the mesh's slice at ``z``: Green's theorem over the triangles' chords there.

    Each triangle that crosses z contributes its chord, oriented by its outward normal; this
    is the mesh's own slice (manifold3d's `slice` re-meshes on import and can differ from it
    near the slivers of a ground end).
    """
    p = mesh.points[mesh.triangles] - [0.0, 0.0, z]
    above = p[..., 2] > 0.0
    crossing = above.any(axis=1) & ~above.all(axis=1)
    p, above = p[crossing], above[crossing]
    ends = []
    for i in range(3):
        a, b = p[:, i], p[:, (i + 1) % 3]
        t = a[:, 2] / np.where(above[:, i] != above[:, (i + 1) % 3], a[:, 2] - b[:, 2], 1.0)
        ends.append((above[:, i] != above[:, (i + 1) % 3], a + t[:, None] * (b - a)))
    crosses = np.array([c for c, _ in ends]).T
    points = np.array([q for _, q in ends]).transpose(1, 0, 2)
    first = points[np.arange(len(p)), crosses.argmax(axis=1)]
    second = points[np.arange(len(p)), 2 - crosses[:, ::-1].argmax(axis=1)]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    flip = np.einsum("ij,ij->i", np.cross(normal, [0.0, 0.0, 1.0]), second - first) < 0
    first[flip], second[flip] = second[flip], first[flip].copy()
    return float(-0.5 * (first[:, 0] * second[:, 1] - first[:, 1] * second[:, 0]).sum())


@pytest.mark.parametrize("name", ["default", "thesis-table-4.3", "bull-nose"])
def test_mesh_slices_in_the_tip_zone_are_the_clipped_sections(name):
    d = ToolDesign.preset(name)
    mesh = end_mesh.tool_mesh(d, "full")
    body = solid.body_mesh(d, "full")
    for frac in (0.05, 0.2, 0.5, 0.9):
        z = d.tip_z + frac * (end_geometry.zone_top(d) - d.tip_z)
        clipped = end_section.properties_at(d, z).area
        uncut = section.properties(section.polygon_at(d, z)).area
        assert clipped < uncut or frac == 0.9
        # the rings are joined by straight quads: the narrow lands left near the end are
        # off by up to ~1 % of their area, the full sections by far less
        assert _mesh_slice_area(body, z) == pytest.approx(uncut, rel=5e-3)
        assert _mesh_slice_area(mesh, z) == pytest.approx(clipped, rel=1.5e-2)


def _removed_by_sections(d: ToolDesign, n: int = 400) -> float:
    """∫(A_uncut - A_cut) dz over the tip zone, Simpson's rule."""
    z = np.linspace(d.tip_z + 1e-9, end_geometry.zone_top(d), 2 * n + 1)
    diff = []
    for h in z:
        uncut = section.properties(section.polygon_at(d, h)).area
        try:
            cut = end_section.properties_at(d, h).area
        except DesignError:
            cut = 0.0
        diff.append(uncut - cut)
    w = np.ones(len(z))
    w[1:-1:2], w[2:-1:2] = 4, 2
    return float((z[1] - z[0]) / 3 * w @ np.array(diff))


@pytest.mark.parametrize("name", ["default", "thesis-table-4.3", "flat"])
def test_mesh_volume_is_the_integral_of_the_clipped_sections(name):
    d = ToolDesign.preset(name)
    body, tool = solid.body_mesh(d, "full"), end_mesh.tool_mesh(d, "full")
    removed = _removed_by_sections(d)
    assert removed > 0.005 * body.volume
    assert body.volume - tool.volume == pytest.approx(removed, rel=0.02)
    assert tool.volume == pytest.approx(body.volume - removed, rel=2e-3)


@pytest.mark.parametrize("name", ENDED)
def test_tool_mesh_is_closed_outward_and_labelled(name):
    d = ToolDesign.preset(name)
    mesh = end_mesh.tool_mesh(d, "preview")
    tri = mesh.triangles
    halfedges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    forward = {tuple(e) for e in halfedges}
    assert len(forward) == len(halfedges)  # no edge used twice in one direction
    assert all((b, a) in forward for a, b in halfedges)  # each edge has its twin
    assert mesh.volume > 0.0
    counts = np.bincount(mesh.regions, minlength=len(solid.REGION_NAMES))
    for region in (solid.END_LAND, solid.END_CLEARANCE, solid.GASH):
        assert counts[region] > 0
    m = manifold3d.Manifold(
        manifold3d.Mesh64(vert_properties=mesh.points, tri_verts=tri.astype(np.uint32))
    )
    assert m.status() == manifold3d.Error.NoError
    volumes = sorted(piece.volume() for piece in m.decompose())
    # one tool; slivers pinched on at an end edge's vertex (README) hold < 1e-8 of it
    assert sum(volumes[:-1]) < 1e-8 * volumes[-1]


def test_two_centre_cutting_teeth_make_the_end_two_fold():
    d = ToolDesign.preset("thesis-table-4.3").with_changes(centre_gap_ratio=0.08)
    z = 1.0
    two = end_section.properties_at(d, z)
    four = end_section.properties_at(d.with_changes(centre_teeth=0), z)
    assert abs(four.ix - four.iy) < 1e-9 * four.ix  # all teeth alike: 4-fold, isotropic
    assert abs(two.i1 - two.i2) > 1e-4 * two.i1  # two long teeth: Ix ≠ Iy


def test_table_4_3_gash_rows_rise_to_the_flank_section():
    # thesis Table 4.3: Ix 1995 at z = 1 rising to 3116 at z = 5.5, flank 3120
    d = ToolDesign.preset("thesis-table-4.3")
    ix = [end_section.properties_at(d, z).ix for z in (1.0, 2.0, 3.0, 4.0, 5.0, 5.5)]
    flank = section.properties(section.polygon_at(d, 6.0)).ix
    assert np.all(np.diff(ix) > 0)
    assert ix[0] < 0.7 * flank
    assert ix[-1] < flank  # the gash reaches 5.5 mm up the flute (gash_depth_ratio 0.275)
    assert end_section.properties_at(d, 5.51).ix == pytest.approx(flank, rel=1e-12)


@pytest.mark.parametrize(
    ("changes", "fields"),
    [
        ({"end_land_ratio": 0.2}, {"end_land_ratio"}),
        ({"end_clearance_angle": 5.0}, {"end_clearance_angle", "end_relief_angle"}),
        ({"gash_depth_ratio": 1.5, "flute_length": 10.0}, {"gash_depth_ratio"}),
        ({"centre_gap_ratio": 0.2}, {"centre_gap_ratio"}),
    ],
)
def test_invalid_end_geometry_names_the_fields(changes, fields):
    with pytest.raises(DesignError) as info:
        ToolDesign.preset("bull-nose").with_changes(**changes)
    assert fields <= set(info.value.fields)


@settings(max_examples=6, deadline=None, derandomize=True)
@given(
    dish=st.floats(0.0, 6.0),
    relief=st.floats(1.0, 15.0),
    extra=st.floats(0.0, 20.0),
    rake=st.floats(-10.0, 20.0),
    centre=st.integers(0, 2),
    flutes=st.integers(2, 6),
)
def test_swept_end_geometry_gives_closed_meshes_with_the_sections_volume(
    dish, relief, extra, rake, centre, flutes
):
    d = ToolDesign.preset("flat").with_changes(
        dish_angle=dish,
        end_relief_angle=relief,
        end_clearance_angle=max(relief + extra, 2.0),
        gash_rake_angle=rake,
        centre_teeth=centre,
        flutes=flutes,
    )
    body, tool = solid.body_mesh(d, "preview"), end_mesh.tool_mesh(d, "preview")
    tri = tool.triangles
    halfedges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    forward = {tuple(e) for e in halfedges}
    assert len(forward) == len(halfedges)
    assert all((b, a) in forward for a, b in halfedges)
    removed = _removed_by_sections(d, 120)
    assert body.volume - tool.volume == pytest.approx(removed, rel=0.05)
