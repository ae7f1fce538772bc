"""Display meshes and scene data: coarse but closed, with the sections' volume; normals; FXAA."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from scipy.integrate import simpson

from endmill_gui.model import (
    DesignError,
    ToolDesign,
    end_geometry,
    end_mesh,
    end_section,
    section,
    solid,
)
from endmill_gui.render import mesh
from endmill_gui.render.scene import ToolScene, scene_data

PRESETS = ToolDesign.preset_names()


def integrated_volume(d: ToolDesign, n: int = 801) -> float:
    """∫A(z)dz by Simpson over the fluted part and the neck, plus the shank prism.

    In the tip zone A(z) is the section clipped by the end's cuts (`end_section`).
    """
    z = np.linspace(d.tip_z, d.neck_end, n)
    ring = section.rings(d, z)
    x, y = ring[..., 0], ring[..., 1]
    areas = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)
    if end_geometry.cuts(d):
        tip = np.linspace(d.tip_z, end_geometry.zone_top(d), n)
        clipped = []
        for h in tip:
            try:
                clipped.append(end_section.properties_at(d, h).area)
            except DesignError:
                clipped.append(0.0)
        uncut = section.rings(d, tip)
        xu, yu = uncut[..., 0], uncut[..., 1]
        full = 0.5 * np.sum(xu * np.roll(yu, -1, axis=1) - np.roll(xu, -1, axis=1) * yu, axis=1)
        removed = float(simpson(full - np.array(clipped), x=tip))
    else:
        removed = 0.0
    top = section.polygon_at(d, d.shank_end)
    shank = 0.5 * np.sum(top[:, 0] * np.roll(top[:, 1], -1) - np.roll(top[:, 0], -1) * top[:, 1])
    return float(simpson(areas, x=z)) + float(shank) * d.shank_length - removed


def closed_and_oriented(triangles: np.ndarray, n_points: int) -> bool:
    """Every directed edge once and its reverse present: closed, consistently oriented."""
    directed = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    key = np.sort(directed[:, 0] * n_points + directed[:, 1])
    reverse = np.sort(directed[:, 1] * n_points + directed[:, 0])
    return bool((np.diff(key) > 0).all() and np.array_equal(key, reverse))


def test_point_normals_of_a_sphere_point_along_the_radius():
    sphere = pv.Sphere(radius=3.0, theta_resolution=90, phi_resolution=90).triangulate()
    points = np.asarray(sphere.points)
    normals = mesh.point_normals(points, sphere.regular_faces)
    radial = points / np.linalg.norm(points, axis=1, keepdims=True)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, rtol=1e-12)
    assert np.arccos(np.clip(np.einsum("ij,ij->i", normals, radial), -1, 1)).max() < 0.02


@pytest.mark.parametrize("name", PRESETS)
def test_display_meshes_are_closed_coarse_and_hold_the_sections_volume(name):
    d = ToolDesign.preset(name)
    reference = integrated_volume(d)
    for quality, rel in (("preview", 1e-2), ("full", 2e-3)):
        body = mesh.display_mesh(d, quality)
        assert closed_and_oriented(body.triangles, len(body.points))
        assert body.volume == pytest.approx(reference, rel=rel)
        # at most half the triangles of the model's own mesh of the same name
        assert len(body.triangles) <= 0.5 * len(end_mesh.tool_mesh(d, quality).triangles)


def test_display_polydata_keeps_triangles_regions_and_sharp_tooth_tips():
    d = ToolDesign()
    body = mesh.display_mesh(d, "preview")
    poly = mesh.display_polydata(body)
    assert poly.n_cells == len(body.triangles)
    assert np.array_equal(poly.cell_data["region"], body.regions)
    # the split triangles are the body's triangles, vertex for vertex
    assert np.array_equal(np.asarray(poly.points)[poly.regular_faces], body.points[body.triangles])
    # every vertex drawn in its region's colour, the same for the triangles it belongs to
    colours = np.asarray(poly.point_data["colors"])
    hexes = [solid.REGION_COLORS[solid.REGION_NAMES[r]] for r in body.regions]
    expected = np.array([[int(h[i : i + 2], 16) for i in (1, 3, 5)] for h in hexes])
    for corner in poly.regular_faces.T:
        assert np.array_equal(colours[corner], expected)
    normals = np.asarray(poly.point_data["Normals"])
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    # a tooth tip halfway up has one copy per face (rake face, land), their normals far apart
    tip = body.points[body.tooth_tips[0, body.tooth_tips.shape[1] // 2]]
    copies = normals[np.all(np.asarray(poly.points) == tip, axis=1)]
    assert len(copies) == 2
    assert np.degrees(np.arccos(copies[0] @ copies[1])) > 20.0
    # the shank's normals point away from the axis
    shank = np.isin(np.arange(poly.n_points), poly.regular_faces[body.regions == solid.SHANK])
    radial = np.asarray(poly.points)[shank, :2]
    assert (np.einsum("ij,ij->i", normals[shank, :2], radial) > 0).all()


def test_scene_data_clips_the_section_and_counts_edge_points():
    d = ToolDesign()
    data = scene_data(d, "preview", section_z=1e3, edge_points=50)
    assert data.section_z == pytest.approx(d.shank_end)
    assert np.allclose(data.section.points[:, 2], d.shank_end)
    ends = end_geometry.end_edges(d)
    assert data.edges.n_points == 50 * d.flutes + sum(len(e) for e in ends)
    assert data.edges.n_cells == d.flutes + len(ends)
    assert data.body.n_cells == len(data.mesh.triangles)
    with pytest.raises(DesignError, match="display quality"):
        scene_data(d, "draft")


@pytest.mark.gui
def test_show_swaps_data_in_place_and_drops_fxaa_for_previews():
    plotter = pv.Plotter(off_screen=True, window_size=[200, 150])
    try:
        scene = ToolScene(plotter)
        body = scene.body
        full = scene_data(ToolDesign(), "full")
        scene.show(full)
        assert plotter.renderer.GetUseFXAA()
        preview = scene_data(ToolDesign().with_changes(flutes=3), "preview")
        scene.show(preview)
        assert scene.body is body
        assert scene.body.n_cells == preview.body.n_cells
        assert not plotter.renderer.GetUseFXAA()
        scene.show(full)
        assert plotter.renderer.GetUseFXAA()
    finally:
        plotter.close()
