"""The ball's ground centre and clearance, and the corner's flank (`end.ball`, `end.corner`)."""

import math

import manifold3d
import numpy as np
import pytest
from helpers import integrated_volume, removed_by_sections
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point

from endmill_gui.model import ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.end import ball as ball_end
from endmill_gui.model.end import corner as corner_end
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.end import geometry as end_geometry
from endmill_gui.model.end import sections as end_section
from endmill_gui.model.end import sizes as end_sizes
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.model.section import cut as section

BALLS = ["ball", "tapered-ball"]


def _closed_outward_one_piece(mesh: solid.BodyMesh) -> None:
    tri = mesh.triangles
    halfedges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    forward = {tuple(e) for e in halfedges}
    assert len(forward) == len(halfedges)  # no edge used twice in one direction
    assert all((b, a) in forward for a, b in halfedges)  # each edge has its twin
    m = manifold3d.Manifold(
        manifold3d.Mesh64(vert_properties=mesh.points, tri_verts=tri.astype(np.uint32))
    )
    assert m.status() == manifold3d.Error.NoError  # manifold, not self-intersecting
    volumes = sorted(piece.volume() for piece in m.decompose())
    assert mesh.volume > 0.0
    assert sum(abs(v) for v in volumes[:-1]) < 1e-7 * volumes[-1]  # one tool


def _on_the_clipped_body(d: ToolDesign, points: np.ndarray, tol: float) -> np.ndarray:
    """Distances (mm) of points from the boundary of the clipped section at their height."""
    out = []
    for p in points:
        shape = end_section.shape_at(d, float(p[2]))
        out.append(shape.boundary.distance(Point(p[:2])) if not shape.is_empty else np.inf)
    return np.array(out)


@pytest.mark.parametrize("name", BALLS)
def test_ball_chisel_starts_on_the_side_edge_and_lies_on_the_ground_body(name):
    d = ToolDesign.preset(name)
    tol = 1e-3 * d.diameter
    z_c, r_c = ball_end.centre_z(d), ball_end.centre_radius(d)
    assert r_c == pytest.approx(0.02 * d.diameter)  # ball_centre_ratio 0.04 = 2·r_c / D
    assert math.hypot(r_c, z_c) == pytest.approx(d.corner_radius, rel=1e-12)  # on the ball
    chisels = cutting_edges.end_edges(d, 21)
    side = edges.cutting_edges(d, 3)
    # the ball's side edges above the chisel: no cut grinds them
    assert _corner_edge_depth(d, 600, math.asin(z_c / d.corner_radius)) < tol
    for k, chisel in enumerate(chisels):
        a_c = edges.turned(edges.edge_points(d, [z_c]), float(edges.tooth_angles(d)[k]))[0]
        np.testing.assert_allclose(chisel[0], a_c, atol=1e-12)  # meets the side edge
        assert np.linalg.norm(chisel[-1, :2]) < 1e-12  # reaches the axis
        assert np.ptp(chisel[:, 2]) < 1e-2 * r_c  # nearly level: the chisel, not the ball
        assert side[k][0, 2] == d.tip_z  # the side edge itself runs on to the old tip
        # on the ground body: just above the chisel, the clipped section is there
        lifted = chisel[1:-1] + [0.0, 0.0, 1e-6 * d.diameter]
        assert _on_the_clipped_body(d, lifted, tol).max() < tol


@pytest.mark.parametrize("name", BALLS)
def test_the_ball_tip_is_a_chisel_of_the_fields_length_not_a_point(name):
    d = ToolDesign.preset(name)
    mesh = end_mesh.tool_mesh(d, "full")
    points = mesh.points[np.unique(mesh.triangles)]  # the vertices the faces use
    z_c, r_c = ball_end.centre_z(d), ball_end.centre_radius(d)
    lowest = points[:, 2].min()
    assert lowest == pytest.approx(z_c, abs=1e-9 * d.diameter)
    assert z_c - d.tip_z == pytest.approx(r_c**2 / (2 * d.corner_radius), rel=0.01)
    bottom = points[points[:, 2] < lowest + 1e-9 * d.diameter]
    reach = np.linalg.norm(bottom[:, :2], axis=1).max()
    assert reach == pytest.approx(r_c, rel=1e-6)  # the chisel ends at A_c, r_c off the axis
    if d.flutes == 2:  # one straight chisel through the centre, 2·r_c long
        spread = bottom[:, :2] - bottom[:, :2].mean(axis=0)
        _, sv, _ = np.linalg.svd(spread, full_matrices=False)
        assert sv[1] < 1e-6 * sv[0]  # on one line
        length = np.ptp(spread @ np.linalg.svd(spread)[2][0])
        assert length == pytest.approx(2 * r_c, rel=1e-6)
    wider = d.with_changes(ball_centre_ratio=0.08)
    wide = end_mesh.tool_mesh(wider, "preview")
    assert wide.points[np.unique(wide.triangles), 2].min() == pytest.approx(
        ball_end.centre_z(wider), abs=1e-9
    )
    assert ball_end.web_thickness(d) == pytest.approx(2 * d.core_radius * r_c / (d.diameter / 2))


def test_two_ball_edges_and_the_chisel_make_an_s_seen_from_the_end():
    d = ToolDesign.preset("ball")
    z = np.linspace(ball_end.centre_z(d), 0.0, 200)
    half = [edges.turned(edges.edge_points(d, z), float(a)) for a in edges.tooth_angles(d)]
    chisel = cutting_edges.end_edges(d, 11)
    # tooth 0 from its outer end in to the centre, then tooth 1 out: one curve
    curve = np.vstack([half[0][::-1], chisel[0][1:], chisel[1][::-1][1:], half[1][1:]])
    xy = curve[:, :2]
    step = np.diff(xy, axis=0)
    keep = np.linalg.norm(step, axis=1) > 1e-9
    step = step[keep]
    a, b = step[:-1], step[1:]
    turn = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(axis=1))
    n = len(turn)
    first, second = turn[: n // 3], turn[-(n // 3) :]
    # each arm bends one way; the other arm the other way round: an S, not a C
    assert (
        (first > -1e-12).all()
        and (second < 1e-12).all()
        or ((first < 1e-12).all() and (second > -1e-12).all())
    )
    assert abs(first.sum()) > 0.05  # they do bend (radians)
    assert abs(second.sum()) > 0.05


@pytest.mark.parametrize("name", BALLS)
def test_ball_mesh_is_closed_outward_and_labelled(name):
    d = ToolDesign.preset(name)
    mesh = end_mesh.tool_mesh(d, "preview")
    _closed_outward_one_piece(mesh)
    counts = np.bincount(mesh.regions, minlength=len(solid.REGION_NAMES))
    for region in (solid.END_LAND, solid.END_CLEARANCE, solid.GASH):
        assert counts[region] > 0


@pytest.mark.parametrize("name", BALLS)
def test_the_ball_s_flank_is_ground_up_the_ball_and_not_above_it(name):
    d = ToolDesign.preset(name)
    for frac in (0.9, 0.6, 0.3):  # well above the centre's cuts, up to the ball's top
        z = -frac * d.corner_radius
        uncut = section.properties(section.polygon_at(d, z)).area
        assert end_section.properties_at(d, z).area < (1 - 1e-4) * uncut
    top = corner_end.flank_top(d)
    assert end_geometry.zone_top(d) >= top
    z = end_geometry.zone_top(d) + 1e-3
    uncut = section.properties(section.polygon_at(d, z)).area
    assert end_section.shape_at(d, z).area == pytest.approx(uncut, rel=1e-12)


@pytest.mark.parametrize("quality", ["preview", "full"])
@pytest.mark.parametrize("name", BALLS)
def test_ball_mesh_volume_is_the_integral_of_the_clipped_sections(name, quality):
    d = ToolDesign.preset(name)
    _check_volume(d, quality, 200)


def _check_volume(d: ToolDesign, quality: str, n: int) -> None:
    """Mesh volume = ∫A dz of the clipped sections: 0.2 % full, 1 % preview.

    The removed volume alone (full) within what the tip zone's chords can lose: it (here the
    whole corner) is meshed coarser (`mesh.ground.tip_rings`, within `Quality.tip_tolerance`),
    which loses at most its surface times that tolerance (about 0.5 mm³ of a Ø10 ball).
    """
    body, tool = solid.body_mesh(d, quality), end_mesh.tool_mesh(d, quality)
    removed = removed_by_sections(d, n)
    assert removed > 3e-5 * body.volume  # the centre and the flank take something off
    reference = integrated_volume(d) - removed
    assert tool.volume == pytest.approx(reference, rel=2e-3 if quality == "full" else 1e-2)
    if quality == "full":
        p = body.points[body.triangles]
        tip = (p[..., 2] < end_geometry.zone_top(d)).all(axis=1)
        surface = 0.5 * np.linalg.norm(
            np.cross(p[tip, 1] - p[tip, 0], p[tip, 2] - p[tip, 0]), axis=1
        )
        chords = surface.sum() * solid.quality_of(quality).tip_tolerance
        assert body.volume - tool.volume == pytest.approx(removed, abs=chords)


@settings(max_examples=4, deadline=None, derandomize=True)
@given(
    flutes=st.integers(2, 4),
    helix=st.floats(10.0, 45.0),
    centre=st.floats(0.01, 0.2),
    relief=st.floats(3.0, 15.0),
    extra=st.floats(0.0, 20.0),
)
def test_swept_ball_ends_give_closed_meshes_with_the_chisel_at_the_centre_height(
    flutes, helix, centre, relief, extra
):
    d = ToolDesign.preset("ball").with_changes(
        flutes=flutes,
        helix_angle=helix,
        ball_centre_ratio=centre,
        end_relief_angle=relief,
        end_clearance_angle=relief + extra,
    )
    mesh = end_mesh.tool_mesh(d, "preview")
    _closed_outward_one_piece(mesh)
    used = mesh.points[np.unique(mesh.triangles)]
    assert used[:, 2].min() == pytest.approx(ball_end.centre_z(d), abs=1e-9)


def _corner_edge_depth(d: ToolDesign, n: int = 1500, start: float = -math.pi / 2) -> float:
    """Deepest point (mm) of the corner edges inside any cut: how far the end grinds them.

    The edges from meridian angle ``start`` (rad) to the tangency.
    """
    worst = 0.0
    z = d.corner_radius * np.sin(np.linspace(start, -d.taper_rad, n))
    for theta in edges.tooth_angles(d):
        edge = edges.turned(edges.edge_points(d, z), float(theta))
        for cut in end_geometry.cuts(d):
            depth = -(edge @ cut.normals.T - cut.offsets).max(axis=1)
            worst = max(worst, float(depth.max()))
    return worst


@pytest.mark.parametrize("corner", [2.0, 3.0, 4.0])
def test_the_end_edge_runs_on_into_the_corner_edge_for_every_large_corner(corner):
    d = ToolDesign.preset("bull-nose").with_changes(corner_radius=corner)
    tol = 1e-3 * d.diameter
    assert _corner_edge_depth(d) < tol  # no cut grinds the corner edge
    ends = cutting_edges.end_edges(d, 15)
    z = d.corner_radius * np.sin(np.linspace(-math.pi / 2, -math.pi / 2 + 0.6, 25))
    for k, theta in enumerate(edges.tooth_angles(d)):
        corner_edge = edges.turned(edges.edge_points(d, z), float(theta))
        assert np.linalg.norm(ends[k][0] - corner_edge[0]) < 1e-12  # the same point A
        # the ground tool's edge goes on from A: the corner edge above A is on its faces
        assert _on_the_clipped_body(d, corner_edge[1:], tol).max() < tol
        # the end edge's straight part (on y' = 0; where it follows the rake face just
        # inside A, `end.cutting_edges.end_edges` puts it on the land's plane, which a rake face
        # set back by more than the land width leaves for the clearance's)
        frame = np.array([math.cos(theta), math.sin(theta)])
        straight = ends[k][np.abs(ends[k][:, :2] @ [-frame[1], frame[0]]) < 1e-12][:-1]
        assert len(straight) > 5
        lifted = straight + [0.0, 0.0, 1e-6 * d.diameter]  # above the end's plane
        assert _on_the_clipped_body(d, lifted, tol).max() < tol


@pytest.mark.parametrize("corner", [2.0, 4.0])
def test_large_corner_meshes_are_closed_and_their_volume_is_the_sections(corner):
    d = ToolDesign.preset("bull-nose").with_changes(corner_radius=corner)
    assert not end_geometry.has_end(d)  # a ground centre, no end teeth
    _closed_outward_one_piece(end_mesh.tool_mesh(d, "full"))
    _check_volume(d, "full", 150)


def test_the_flank_blends_from_the_end_relief_into_the_side_relief():
    d = ToolDesign.preset("bull-nose").with_changes(corner_radius=2.0)
    eta = corner_end.meridian_angles(d, -math.pi / 2)
    bottom, top = corner_end.station(d, eta[0], 0.0), corner_end.station(d, eta[-1], 1.0)
    # land direction -v - n·tan β: its component along the outward normal n is -tan β
    n_bottom = np.array([0.0, 0.0, -1.0])
    assert -bottom.land @ n_bottom == pytest.approx(math.tan(math.radians(d.end_relief_angle)))
    n_top = top.p * [1.0, 1.0, 0.0] / np.linalg.norm(top.p[:2])
    assert -top.land @ n_top == pytest.approx(math.tan(math.radians(d.relief_angle)), rel=1e-9)
    assert np.linalg.norm(top.q - top.p) == pytest.approx(
        d.land_length * np.linalg.norm(top.land), rel=1e-9
    )


# the cut lists of the ends with end teeth: (number of cuts, Σ|normals| + Σ_i i·offset_i over
# the cuts, zone_top mm), for the mesh's overlap and OpenCascade's 0; the ball and
# large-corner ends add none to them
_ENDS_BEFORE = {
    ("default", 1e-6): (18, 5164.307793247926, 4.710301743892),
    ("default", 0.0): (18, 5164.306641613677, 4.710301743892),
    ("thesis-table-4.3", 1e-6): (18, 8069.428010247318, 6.792516044361),
    ("thesis-table-4.3", 0.0): (18, 8069.426090856907, 6.792516044361),
    ("flat", 1e-6): (13, 3042.2914483058426, 4.356468440531),
    ("flat", 0.0): (13, 3042.2907885344375, 4.356468440531),
    ("bull-nose", 1e-6): (18, 4304.906904517856, 3.32154767104),
    ("bull-nose", 0.0): (18, 4304.905944822647, 3.32154767104),
}


@pytest.mark.parametrize(("name", "overlap"), list(_ENDS_BEFORE))
def test_ends_with_end_teeth_keep_their_cuts_exactly(name, overlap):
    """Ball and large-corner ends add no cut to the default (flat, small corner) designs."""
    d = ToolDesign.preset(name)
    assert end_geometry.has_end(d)
    cuts = end_geometry.cuts(d, overlap=overlap)
    total = sum(
        np.abs(c.normals).sum() + c.offsets @ np.arange(1, len(c.offsets) + 1) for c in cuts
    )
    count, checksum, top = _ENDS_BEFORE[name, overlap]
    assert len(cuts) == count
    assert total == pytest.approx(checksum, rel=1e-12)
    assert end_geometry.zone_top(d) == pytest.approx(top, abs=1e-9)


@pytest.mark.parametrize(
    ("name", "pieces"), [("ball", 6), ("tapered-ball", 6), ("thesis-table-2.1", 4)]
)
def test_a_corner_end_has_a_few_flank_pieces_per_tooth(name, pieces):
    """Chord tolerance: the sag R·Δη²/8 within the land's drop b1·tan β1 (≤ 6 pieces)."""
    d = ToolDesign.preset(name)
    e = end_sizes.sizes(d)
    eta = corner_end.meridian_angles(d, ball_end.flank_start(d))
    assert ball_end.flank_pieces(d) == pieces
    sag = d.corner_radius * (eta[1] - eta[0]) ** 2 / 8
    assert len(eta) - 1 == pieces
    assert sag <= e.land * e.relief or pieces == 6  # the cap, else the tolerance holds
    fewer = d.corner_radius * (eta[-1] - eta[0]) ** 2 / (8 * (pieces - 1) ** 2)
    assert fewer > e.land * e.relief  # and one piece fewer would not
    assert len(end_geometry.cuts(d)) == d.flutes * (3 + 2 * pieces)  # centre's 3, 2 a piece


@settings(max_examples=3, deadline=None, derandomize=True)
@given(
    corner=st.floats(1.2, 4.5),
    flutes=st.integers(2, 4),
    helix=st.floats(15.0, 45.0),
    relief=st.floats(3.0, 12.0),
)
def test_swept_large_corners_give_closed_meshes_with_the_sections_volume(
    corner, flutes, helix, relief
):
    d = ToolDesign.preset("bull-nose").with_changes(
        corner_radius=corner, flutes=flutes, helix_angle=helix, end_relief_angle=relief
    )
    assert not end_geometry.has_end(d)
    _closed_outward_one_piece(end_mesh.tool_mesh(d, "preview"))
    _check_volume(d, "preview", 60)
