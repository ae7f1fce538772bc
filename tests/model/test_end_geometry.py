"""The end of the tool: cut volumes, clipped sections, the cut mesh and the end edges."""

import json
import math

import manifold3d
import numpy as np
import pytest
from helpers import check_closed_manifold, integrated_volume, removed_by_sections, slice_polyline
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from shapely import STRtree
from shapely.geometry import LineString, Point, Polygon

from endmill_gui.model import DesignError, ToolDesign, inertia
from endmill_gui.model.design.migrations import END_DEFAULTS
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.end import geometry as end_geometry
from endmill_gui.model.end import sections as end_section
from endmill_gui.model.end import sizes as end_sizes
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.model.section import cut as section

ENDED = [n for n in ToolDesign.preset_names() if end_geometry.has_end(ToolDesign.preset(n))]


def test_version_4_defaults_are_the_designs():
    d = ToolDesign()
    assert END_DEFAULTS == {name: getattr(d, name) for name in END_DEFAULTS}
    group = set(ToolDesign.fields_in_group("End teeth & gash"))
    assert set(END_DEFAULTS) == group - {"long_gash_depth_ratio"}  # version 5's
    assert d.long_gash_depth_ratio == d.gash_depth_ratio  # by default every tooth alike


def test_a_version_4_file_keeps_one_gash_for_every_tooth():
    d = ToolDesign.preset("thesis-table-4.3").with_changes(long_gash_depth_ratio=0.15)
    doc = json.loads(d.to_json_text())
    doc["version"] = 4
    del doc["design"]["long_gash_depth_ratio"]
    assert ToolDesign.from_json_text(json.dumps(doc)) == d


def test_only_the_long_teeth_gash_reaches_the_long_depth():
    d = ToolDesign.preset("thesis-table-4.3")  # h_g 3 mm, h_gL 4.5 mm, teeth 0 and 2 long
    e = end_sizes.sizes(d)
    gashes = {c.tooth: c for c in end_geometry.cuts(d) if c.kind == "gash"}
    long = end_geometry.centre_cutting(d)
    assert long.tolist() == [True, False, True, False]
    for z, reached in ((e.z0 + 2.9, [True] * 4), (e.z0 + 3.1, long), (e.z0 + 4.6, [False] * 4)):
        assert [gashes[k].slice_at(z) is not None for k in range(4)] == list(reached), z
    # a long gash above every other cut still cuts the sections up to its depth
    deep = ToolDesign().with_changes(long_gash_depth_ratio=0.6)  # 7.2 mm, the rest below 5
    z = deep.tip_z + 7.0
    cut, uncut = (inertia.along_z(deep, [z], end_cuts=c).area[0] for c in (True, False))
    assert cut < 0.99 * uncut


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
    e = cutting_edges.end_edges(d, 11)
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
    for edge in cutting_edges.end_edges(d, 25):
        inner = edge[1:-1]
        for cut in end_geometry.cuts(d):
            # no edge point lies more than tol inside a cut (the wheel leaves it)
            depth = (inner @ cut.normals.T - cut.offsets).max(axis=1)
            assert (depth > -tol).all(), cut.kind
        for p in inner[::4]:
            body = Polygon(section.polygon_at(d, p[2]))
            assert body.buffer(tol).contains(Point(p[:2]))


def _mesh_slice_area(mesh: solid.BodyMesh, z: float) -> float:
    return slice_polyline(mesh, z)[1]


def _slice_crossings(mesh: solid.BodyMesh, z: float) -> int:
    """How many pairs of the mesh's slice segments at ``z`` cross (interior to interior).

    Each edge's crossing point is computed once (from its lower-numbered vertex), so the
    segments of neighbouring triangles share their ends exactly. The slice of a mesh that
    does not intersect itself has none (its rings may touch at a vertex: the centre-cutting
    teeth meet on the axis).
    """
    tri = mesh.triangles
    h = mesh.points[:, 2] - z
    below = h[tri] < 0
    crossing = below.any(axis=1) & ~below.all(axis=1)
    segments = []
    for t in tri[crossing]:
        ends = []
        for i in range(3):
            a, b = sorted((t[i], t[(i + 1) % 3]))
            if (h[a] < 0) != (h[b] < 0):
                pa, pb = mesh.points[a, :2], mesh.points[b, :2]
                ends.append(tuple(pa + h[a] / (h[a] - h[b]) * (pb - pa)))
        segments.append(LineString(ends))
    pairs = STRtree(segments).query(segments, predicate="crosses")
    count = 0
    for i, j in pairs[:, pairs[0] < pairs[1]].T:
        at = segments[i].intersection(segments[j])
        ends = [Point(c) for c in (*segments[i].coords, *segments[j].coords)]
        # a vertex on another segment within rounding (a T-junction) is no crossing
        count += min(at.distance(e) for e in ends) > 1e-9 * (1.0 + abs(z))
    return count


@pytest.mark.parametrize("quality", ["preview", "full"])
@pytest.mark.parametrize("name", ["default", "thesis-table-4.3", "bull-nose"])
def test_mesh_slices_in_the_tip_zone_are_the_clipped_sections(name, quality):
    d = ToolDesign.preset(name)
    mesh = end_mesh.tool_mesh(d, quality)
    body = solid.body_mesh(d, quality)
    for frac in (0.05, 0.2, 0.5, 0.9):
        z = d.tip_z + frac * (end_geometry.zone_top(d) - d.tip_z)
        clipped = end_section.properties_at(d, z).area
        uncut = section.properties(section.polygon_at(d, z)).area
        assert clipped < uncut or frac >= 0.5  # the cuts reach high only in the flute
        # the rings are joined by straight quads: the narrow lands left near the end are
        # off by up to ~1 % of their area, the full sections by far less
        assert _mesh_slice_area(body, z) == pytest.approx(uncut, rel=5e-3)
        assert _mesh_slice_area(mesh, z) == pytest.approx(clipped, rel=1.5e-2)


def _check_simple_slices(d: ToolDesign, mesh: solid.BodyMesh) -> None:
    """The slices through the tip zone and the band that joins it on do not cross."""
    top = mesh.ring_z[0]  # the first fine ring above the band
    for z in np.linspace(d.tip_z, top, 15)[1:]:
        assert _slice_crossings(mesh, float(np.nextafter(z, -np.inf))) == 0, z


@pytest.mark.parametrize("quality", ["preview", "full"])
@pytest.mark.parametrize("name", ["default", "thesis-table-4.3", "flat", "bull-nose"])
def test_mesh_volume_is_the_integral_of_the_clipped_sections(name, quality):
    d = ToolDesign.preset(name)
    body, tool = solid.body_mesh(d, quality), end_mesh.tool_mesh(d, quality)
    removed = removed_by_sections(d)
    assert removed > 0.005 * body.volume
    # ∫A dz over the whole tool, the tip zone's sections clipped by the cuts
    reference = integrated_volume(d) - removed
    assert tool.volume == pytest.approx(reference, rel=2e-3 if quality == "full" else 1e-2)
    # the tip zone's coarser rings (end_mesh.tip_rings) err most on what the cuts remove
    assert body.volume - tool.volume == pytest.approx(
        removed, rel=0.02 if quality == "full" else 0.05
    )


@pytest.mark.parametrize("name", ENDED)
def test_tool_mesh_is_closed_outward_and_labelled(name):
    d = ToolDesign.preset(name)
    mesh = end_mesh.tool_mesh(d, "preview")
    tri = mesh.triangles
    check_closed_manifold(mesh)
    assert mesh.volume > 0.0
    _check_simple_slices(d, mesh)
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
    # and no loose slivers: the triangles hang together (through vertices at least)
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]]])
    n = len(mesh.points)
    graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    assert connected_components(graph, directed=False)[0] == 1


def test_two_centre_cutting_teeth_make_the_end_two_fold():
    d = ToolDesign.preset("thesis-table-4.3").with_changes(centre_gap_ratio=0.08)
    z = 1.0
    two = end_section.properties_at(d, z)
    four = end_section.properties_at(d.with_changes(centre_teeth=0), z)
    assert abs(four.ix - four.iy) < 1e-9 * four.ix  # all teeth alike: 4-fold, isotropic
    assert abs(two.i1 - two.i2) > 1e-4 * two.i1  # two long teeth: Ix ≠ Iy
    # their gash 1.5 times deeper (the preset's): 6 % apart, the thesis's 8 % (1995 / 1837)
    deeper = end_section.properties_at(ToolDesign.preset("thesis-table-4.3"), z)
    assert 1.05 < deeper.i1 / deeper.i2 < 1.10


# thesis Table 4.3: the gash rows (z, Ix, Iy in mm⁴) of the Ø20 flat 4-flute tool; flank 3120
TABLE_4_3_GASH = [
    (1.0, 1995, 1837), (1.5, 2791, 2578), (2.0, 2944, 2734), (2.5, 3028, 2834),
    (3.0, 3081, 2924), (3.5, 3057, 2938), (4.0, 3112, 3040), (4.5, 3091, 3050),
    (5.0, 3134, 3129), (5.5, 3116, 3116),
]  # fmt: skip
TABLE_4_3_FLANK = 3120.0


def test_table_4_3_gash_rows_follow_the_thesis_relative_to_the_flank():
    # our flank section is larger than the thesis's (its profile is not fully given): compare
    # each gash row relative to the flank section. The thesis's own rows scatter by up to 0.03
    # of the flank (3081, 3057, 3112, 3091 at z = 3 .. 4.5: its 100 x 1000 element sums),
    # hence the tolerance. The preset's end geometry is our assumption (README).
    d = ToolDesign.preset("thesis-table-4.3")
    flank = section.properties(section.polygon_at(d, 6.0)).ix
    assert end_section.properties_at(d, 5.51).ix == pytest.approx(flank, rel=1e-12)
    for z, ix, iy in TABLE_4_3_GASH:
        ours = end_section.properties_at(d, z)
        assert ours.i1 / flank == pytest.approx(ix / TABLE_4_3_FLANK, abs=0.03), z
        # Iy: the two long (centre-cutting) teeth gashed deeper make the end two-fold
        assert ours.i2 / flank == pytest.approx(iy / TABLE_4_3_FLANK, abs=0.03), z
    # the end clipped at z = 1 keeps 64 % of the flank's Ix, not the uncut section's 100 %
    assert end_section.properties_at(d, 1.0).i1 < 0.66 * flank


def test_without_a_centre_cutting_tooth_one_hole_clears_the_centre():
    """The hole is the centre-gap polygon (inradius r_gap) up to the gash depth, then solid."""
    d = ToolDesign.preset("flat").with_changes(centre_teeth=0, centre_gap_ratio=0.05)
    assert [c.tooth for c in end_geometry.cuts(d) if c.kind == "centre"] == [0]
    e = end_sizes.sizes(d)
    corner = e.gap / math.cos(math.pi / 16)  # the polygon's circumradius
    for z in np.linspace(e.z0 + 0.1 * e.gash_depth, e.z0 + 0.9 * e.gash_depth, 4):
        nearest = end_section.shape_at(d, float(z)).distance(Point(0.0, 0.0))
        assert e.gap * (1.0 - 1e-9) <= nearest <= corner, z
    assert end_section.shape_at(d, e.z0 + 1.01 * e.gash_depth).contains(Point(0.0, 0.0))


@pytest.mark.parametrize(
    ("name", "changes", "fields"),
    [
        ("bull-nose", {"end_land_ratio": 0.2}, {"end_land_ratio"}),
        ("bull-nose", {"end_clearance_angle": 5.0}, {"end_clearance_angle", "end_relief_angle"}),
        ("bull-nose", {"gash_depth_ratio": 1.5, "flute_length": 10.0}, {"gash_depth_ratio"}),
        (
            "bull-nose",
            {"long_gash_depth_ratio": 1.2, "flute_length": 10.0},
            {"long_gash_depth_ratio"},
        ),
        ("bull-nose", {"centre_gap_ratio": 0.2}, {"centre_gap_ratio"}),
        ("bull-nose", {"centre_gap_ratio": 0.0}, {"centre_gap_ratio", "centre_teeth"}),
        ("flat", {"centre_gap_ratio": 0.003, "centre_teeth": 0}, {"centre_gap_ratio"}),
        # a ball's (or large corner's) chisel and flank: `end.ball`
        ("ball", {"ball_centre_ratio": 0.5}, {"ball_centre_ratio"}),
        ("ball", {"ball_centre_ratio": 0.001}, {"ball_centre_ratio"}),
        ("ball", {"end_relief_angle": 15.0, "end_clearance_angle": 10.0}, {"end_relief_angle"}),
        ("thesis-table-2.1", {"end_clearance_angle": 5.0}, {"end_clearance_angle"}),
    ],
)
def test_invalid_end_geometry_names_the_fields(name, changes, fields):
    with pytest.raises(DesignError) as info:
        ToolDesign.preset(name).with_changes(**changes)
    assert fields <= set(info.value.fields)


@settings(max_examples=6, deadline=None, derandomize=True)
@given(
    dish=st.floats(0.0, 6.0),
    relief=st.floats(1.0, 15.0),
    extra=st.floats(0.0, 20.0),
    rake=st.floats(-10.0, 20.0),
    centre=st.integers(0, 2),
    flutes=st.integers(2, 6),
    long_gash=st.floats(0.15, 0.4),
)
def test_swept_end_geometry_gives_closed_meshes_with_the_sections_volume(
    dish, relief, extra, rake, centre, flutes, long_gash
):
    d = ToolDesign.preset("flat").with_changes(
        dish_angle=dish,
        end_relief_angle=relief,
        end_clearance_angle=max(relief + extra, 2.0),
        gash_rake_angle=rake,
        centre_teeth=centre,
        flutes=flutes,
        long_gash_depth_ratio=long_gash,
    )
    tool = end_mesh.tool_mesh(d, "preview")
    check_closed_manifold(tool)
    _check_simple_slices(d, tool)
    removed = removed_by_sections(d, 120)
    assert tool.volume == pytest.approx(integrated_volume(d) - removed, rel=1e-2)


@pytest.mark.parametrize("name", ["default", "thesis-table-4.3", "bull-nose", "flat"])
def test_the_centre_web_keeps_the_material_at_the_axis_one_piece(name):
    """2 of 4 (or of 3) centre-cutting: no gash or centre hole comes within W of the axis.

    Centre cuts ending on the axis leave the long teeth's material meeting itself along it
    (sectors touching at a point in every section): no solid has that (`cad.body.check`).
    Where the gash floors reach the axis above the end edges (default, bull-nose, flat), the
    column is wider than the web, so that the gash face leaning back from the edge does not
    leave the teeth touching it at a corner (a handle in the mesh): from the edges' meeting
    point up, every section holds the column's inscribed circle, and is one piece there.
    """
    d = ToolDesign.preset(name)
    e = end_sizes.sizes(d)
    assert e.web == pytest.approx(end_sizes.WEB * d.diameter)
    core = d.core_radius * d.fillet_center_radius / d.reference_radius
    floor = e.z0 + e.gash_depth - core * e.gash_slope  # the gash floor at the axis
    centre = e.z0 + e.outer * e.dish  # the end edges meet the axis here
    lean = e.rake * (floor + e.stop * (e.gash_slope + e.dish) - centre)
    assert e.stop >= max(e.web, lean / math.tan(math.pi / d.flutes)) - 1e-12
    for z in np.linspace(centre + 0.05, e.z0 + e.gash_depth - 0.05, 7):
        shape = end_section.shape_at(d, float(z))
        near = Point(0.0, 0.0).buffer(0.99 * e.stop, quad_segs=64)
        assert shape.contains(near), z  # a column across the axis, not a point
        piece = next(g for g in getattr(shape, "geoms", [shape]) if g.contains(near))
        long_teeth = [
            Point(x_a * math.cos(t), x_a * math.sin(t))
            for t, c in zip(edges.tooth_angles(d), end_geometry.centre_cutting(d), strict=True)
            if c
            for x_a in [2.0 * e.gap]
        ]
        # the long teeth join the column: their edges at 2·r_gap from the axis lie on its
        # piece (but for the gash face's lean back from the edge at that height)
        reach = e.rake * (z - centre) + 0.01
        assert all(piece.distance(p) < reach for p in long_teeth), z
        if z > floor:
            hole = Point(0.0, 0.0).buffer(0.5 * (e.stop + e.gap), quad_segs=64)
            assert hole.difference(shape).area > 0.05 * hole.area  # the centre holes are there


@pytest.mark.parametrize("name", ENDED)
def test_clipped_sections_have_no_zero_width_spikes_or_rings(name):
    """Cuts sharing a mid-gap plane leave no spike along it (flat, z = 0.2: one 3.9 mm long)."""
    d = ToolDesign.preset(name)
    for z in np.linspace(d.tip_z + 0.05, end_geometry.zone_top(d), 9):
        for ring in end_section.rings_at(d, float(z)):
            x, y = ring.T
            assert abs(0.5 * (x @ np.roll(y, -1) - y @ np.roll(x, -1))) > 1e-9, z
            a, b = np.roll(ring, 1, axis=0) - ring, np.roll(ring, -1, axis=0) - ring
            cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
            length = np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1)
            reversal = (np.abs(cross) <= 1e-9 * length) & ((a * b).sum(axis=1) > 0.0)
            assert not reversal.any(), (z, ring[reversal])


@pytest.mark.parametrize("name", ["default", "flat", "bull-nose", "thesis-table-4.3"])
def test_land_and_gash_faces_meet_on_the_end_edge(name):
    """The land plane and the gash face both hold the end edge's line y' = 0,
    z = z0 + (x_A - x')·tan δ (from the web to A), and the land reaches the gash face below it.

    A gash face through z0 + (x_A + x')·tan δ instead meets the edge at the axis only and
    stands ahead of it by 2·x'·tan δ·tan γ (34 µm at A on the default): a strip of unground
    tip plane.
    """
    d = ToolDesign.preset(name)
    e = end_sizes.sizes(d)
    for cut in end_geometry.cuts(d):
        if cut.kind not in ("land", "gash"):
            continue
        theta = edges.tooth_angles(d)[cut.tooth]
        f, x_a = end_geometry.edge_frame(d, float(theta))
        x = np.linspace(e.stop, x_a, 9)
        line = x[:, None] * f.u + (e.z0 + (x_a - x) * e.dish)[:, None] * [0.0, 0.0, 1.0]
        np.testing.assert_allclose(line @ cut.normals[0], cut.offsets[0], atol=1e-12)
        if cut.kind == "land":  # behind the gash face: the second plane, 0.1 mm below the edge
            below = line - [0.0, 0.0, 0.1] + 0.1 * e.rake * 0.5 * f.v
            assert (below @ cut.normals[1] <= cut.offsets[1]).all()


@pytest.mark.parametrize("rake", [-10.0, -3.0, 0.0, 8.0])
def test_the_cuts_take_everything_just_below_the_end_edge_at_any_gash_rake(rake):
    """Points a little below the end edge, behind it, on it and ahead of it, from the axis to A,
    lie in a cut: for a negative rake too, whose gash face below the edge leans back behind it.

    A land bounded by that face left a sliver below the edge behind it in the column about
    the axis (where no gash enters) on every tooth, all meeting on the axis: an edge on 14
    faces in the B-rep of a 7-flute end.
    """
    d = ToolDesign.preset("flat").with_changes(gash_rake_angle=rake, dish_angle=3.0)
    e = end_sizes.sizes(d)
    cuts = end_geometry.cuts(d)
    drop = 0.5 * e.land * (e.clearance - e.relief)  # above the clearance plane at the edge
    reach = drop * max(abs(e.rake), 0.05)  # the gash face's lean at that depth, or a little
    for theta in edges.tooth_angles(d):
        f, x_a = end_geometry.edge_frame(d, float(theta))
        x, y = (
            g.ravel()
            for g in np.meshgrid(
                np.linspace(0.0, x_a, 40, endpoint=False), np.linspace(-reach, reach, 5)
            )
        )
        z = e.z0 + (x_a - x) * e.dish - drop
        points = x[:, None] * f.u + y[:, None] * f.v + z[:, None] * [0.0, 0.0, 1.0]
        inside = np.any([c.contains(points) for c in cuts], axis=0)
        assert inside.all(), points[~inside]
