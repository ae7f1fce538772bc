"""The end's cut volumes as OCC solids and the ground B-rep (opt-in: `body.tool_solid`)."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from OCP.TopAbs import TopAbs_FACE
from probes import area_integral
from scipy.spatial import ConvexHull

from endmill_gui.cad import body, exchange
from endmill_gui.model import ToolDesign, end_geometry, end_mesh, end_section
from endmill_gui.model.solid import END_CLEARANCE, END_LAND, GASH, REGION_NAMES


@functools.lru_cache(maxsize=2)
def ground(name: str) -> body.ToolSolid:
    return body.tool_solid(ToolDesign.preset(name), end_cuts=True)


@pytest.mark.parametrize("name", ["flat", "default", "bull-nose"])
def test_each_cut_is_a_closed_solid_of_its_convex_hull(name):
    """Against scipy's convex hull of the half-space intersection's corners."""
    for c in end_geometry.cuts(ToolDesign.preset(name)):
        made = body.cut_solid(c)
        body.check(made)
        hull = ConvexHull(end_mesh.cut_vertices(c)).volume
        assert body.volume(made) == pytest.approx(hull, rel=1e-9, abs=1e-12)


def test_a_ball_end_has_a_ground_centre_and_flank_but_no_gash():
    d = ToolDesign.preset("ball")  # `ball_end`: the chisel's land, clearance and face, the flank
    assert {c.kind for c in end_geometry.cuts(d)} == {"land", "clearance", "front"}


def test_the_ground_flat_end_holds_the_area_integral_and_the_ground_mesh():
    d = ToolDesign.preset("flat")
    brep = ground("flat")
    body.check(brep.shape, expected_faces=len(brep.faces))
    assert brep.volume == pytest.approx(area_integral(d, end_cuts=True), rel=1e-3)
    assert brep.volume == pytest.approx(end_mesh.tool_mesh(d, "full").volume, rel=1e-3)
    assert brep.volume < body.tool_solid(d).volume - 10.0  # the end was ground


def test_the_ground_flat_end_has_named_end_faces():
    brep = ground("flat")
    for region in (END_LAND, END_CLEARANCE, GASH):
        assert region in brep.regions
        assert any(n.startswith(REGION_NAMES[region]) for n in brep.names)
    assert len(set(brep.names)) == len(brep.names)


def test_end_face_names_survive_the_step_round_trip(tmp_path):
    brep = ground("flat")
    shape, names = exchange.write_step(brep, tmp_path / "t.step"), None
    shape, names = exchange.read_step(shape)
    body.check(shape, expected_faces=len(brep.faces))
    assert len(body.shapes(shape, TopAbs_FACE)) == len(names)
    assert sorted(names) == sorted(brep.names)
    for region in ("end land", "end clearance", "gash"):
        assert any(n.startswith(region) for n in names), region


def _fine(ring: np.ndarray, step: float = 0.01) -> np.ndarray:
    """The closed ring (M, 2) with its edges split to ``step`` mm (short edges for the KD-tree)."""
    out = []
    for p, q in zip(ring, np.roll(ring, -1, axis=0), strict=True):
        k = max(1, int(np.ceil(np.linalg.norm(q - p) / step)))
        out.append(p + np.linspace(0.0, 1.0, k, endpoint=False)[:, None] * (q - p))
    return np.vstack(out)


def test_tip_zone_sections_lie_on_the_clipped_sections():
    """Sections through the gash against `end_section` (multi-ring), both ways."""
    d = ToolDesign.preset("flat")
    brep = ground("flat")
    from probes import distance_to_curves, distance_to_segments, polygon_area, section_curves

    top = end_geometry.zone_top(d)
    for z in np.linspace(d.tip_z + 0.2, top - 0.05, 3):
        rings = end_section.rings_at(d, float(z), 1e-5)
        rings = [_fine(r) for r in rings if abs(polygon_area(r)) > 1e-9]  # no shapely slivers
        a = np.vstack(rings)
        b = np.vstack([np.roll(r, -1, axis=0) for r in rings])
        curves = section_curves(brep.shape, float(z), 5e-3)
        pts = np.vstack(curves)
        assert distance_to_segments(pts, a, b).max() < body.DEFAULT_TOLERANCE, z
        assert distance_to_curves(a, curves).max() < body.DEFAULT_TOLERANCE, z
