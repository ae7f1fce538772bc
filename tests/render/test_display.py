"""Display meshes and scene data: coarse but closed, with the sections' volume; normals; FXAA."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from helpers import closed_and_oriented, integrated_volume, removed_by_sections

from endmill_gui.model import DesignError, ToolDesign
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.render import mesh
from endmill_gui.render.scene import ToolScene, scene_data

PRESETS = ToolDesign.preset_names()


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
    reference = integrated_volume(d) - removed_by_sections(d)  # the end ground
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
    ends = cutting_edges.end_edges(d)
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
