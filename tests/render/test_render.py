"""PyVista data, exports read back, the shared scene and off-screen screenshots."""

from __future__ import annotations

import json
import struct

import meshio
import numpy as np
import pytest
import pyvista as pv

from endmill_gui.model import ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.render import export, mesh
from endmill_gui.render.scene import ToolScene
from endmill_gui.render.screenshot import screenshot

PRESETS = ToolDesign.preset_names()


@pytest.mark.parametrize("name", PRESETS)
def test_body_polydata_is_closed_with_outward_normals(name):
    d = ToolDesign.preset(name)
    body = mesh.body_polydata(d, "preview")
    assert body.n_open_edges == 0
    assert body.is_manifold
    # the winding is outward: the divergence theorem's signed volume is vtk's (unsigned) one
    p, f = body.points.astype(float), body.faces.reshape(-1, 4)[:, 1:]
    signed = np.einsum("ij,ij->i", p[f[:, 0]], np.cross(p[f[:, 1]], p[f[:, 2]])).sum() / 6.0
    assert signed == pytest.approx(body.volume, rel=1e-9)
    # our point normals agree with the winding's (vtk's auto-orientation is no reference: from
    # 9.7 on it turns this whole table-4.3 body inward, starting from a sharp corner point)
    winding = body.compute_normals(
        cell_normals=False, split_vertices=False, consistent_normals=False
    ).point_data["Normals"]
    ours = body.point_data["Normals"]
    assert np.median(np.einsum("ij,ij->i", winding, ours)) > 0.99
    names = {solid.REGION_NAMES[r] for r in np.unique(body.cell_data["region"])}
    assert {"rake face", "flute", "land", "shank", "end face"} <= names


def test_edges_envelope_and_section_polydata():
    d = ToolDesign()
    lines = mesh.edges_polydata(d, 50)
    assert lines.n_cells == 2 * d.flutes  # the side edges, then the end edges
    assert np.allclose(lines.points[:50], edges.cutting_edges(d, 50)[0])
    assert np.allclose(lines.points[50 * d.flutes :][:40], cutting_edges.end_edges(d)[0])
    env = mesh.envelope_polydata(d)
    r = np.hypot(env.points[:, 0], env.points[:, 1])
    assert r.max() == pytest.approx(d.reference_radius)
    outline = mesh.section_polydata(d, 3.0)
    assert np.allclose(outline.points[:, 2], 3.0)


@pytest.mark.parametrize("suffix", [".stl", ".ply", ".obj", ".vtp"])
def test_mesh_files_read_back_with_the_same_volume(tmp_path, suffix):
    d = ToolDesign.preset("bull-nose")
    volume = end_mesh.tool_mesh(d, "preview").volume
    path = export.mesh(d, tmp_path / f"tool{suffix}", "preview")
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary left
    back = pv.read(path).triangulate()
    assert back.volume == pytest.approx(volume, rel=1e-5)
    if suffix == ".vtp":  # meshio reads no VTP
        return
    m = meshio.read(path)
    tri = m.cells_dict["triangle"]
    a, b, c = (m.points[tri[:, i]] for i in range(3))
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 == pytest.approx(volume, rel=1e-5)


def test_stl_is_binary(tmp_path):
    path = export.mesh(ToolDesign.preset("flat"), tmp_path / "t.stl", "preview")
    data = path.read_bytes()
    (count,) = struct.unpack("<I", data[80:84])
    assert len(data) == 84 + 50 * count
    assert count == len(end_mesh.tool_mesh(ToolDesign.preset("flat"), "preview").triangles)


@pytest.mark.parametrize("suffix", [".gltf", ".glb"])
def test_gltf_parses_with_the_right_counts(tmp_path, suffix):
    d = ToolDesign.preset("ball")
    model = end_mesh.tool_mesh(d, "preview")
    points, triangles, _ = export.float32_mesh(model.points, model.triangles, model.regions)
    path = export.mesh(d, tmp_path / f"tool{suffix}", "preview")
    data = path.read_bytes()
    if suffix == ".glb":
        magic, version, total = struct.unpack("<4sII", data[:12])
        assert (magic, version, total) == (b"glTF", 2, len(data))
        (json_len,) = struct.unpack("<I", data[12:16])
        doc = json.loads(data[20 : 20 + json_len])
        bin_len, kind = struct.unpack("<I4s", data[20 + json_len : 28 + json_len])
        assert kind == b"BIN\0"
        assert bin_len >= doc["buffers"][0]["byteLength"]
    else:
        doc = json.loads(data)
        assert doc["buffers"][0]["uri"].startswith("data:application/octet-stream;base64,")
    assert doc["asset"]["version"] == "2.0"
    acc = doc["accessors"]
    assert acc[0]["count"] == len(points) == acc[1]["count"]  # float32, welded
    assert len(model.points) - 10 <= len(points) <= len(model.points)
    prims = doc["meshes"][0]["primitives"]
    assert sum(acc[p["indices"]]["count"] for p in prims) == 3 * len(triangles)
    assert np.allclose(acc[0]["min"], model.points.min(0), atol=1e-5)


def test_unknown_mesh_format_raises_and_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match="not supported"):
        export.mesh(ToolDesign(), tmp_path / "tool.dxf")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.gui
def test_scene_updates_in_place_and_keeps_the_camera():
    plotter = pv.Plotter(off_screen=True, window_size=[200, 150])
    try:
        scene = ToolScene(plotter)
        scene.update(ToolDesign(), "preview")
        body = scene.body
        plotter.camera.azimuth = 33.0
        position = plotter.camera_position
        scene.update(ToolDesign().with_changes(flutes=3), "preview")
        assert scene.body is body
        assert plotter.camera_position == position
        scene.set_section(5.0)
        assert scene.section.n_points > 0
        for view in ("iso", "front", "side", "top", "tip"):
            scene.view(view)
    finally:
        plotter.close()


@pytest.mark.gui
@pytest.mark.parametrize("view", ["iso", "tip"])
def test_screenshot_shows_the_tool(tmp_path, view):
    path = screenshot(
        ToolDesign(), tmp_path / "tool.png", view, (320, 240), transparent=True, quality="preview"
    )
    image = pv.read(path)
    alpha = np.asarray(image.point_data.active_scalars)[:, 3]
    assert 0.05 < (alpha > 0).mean() < 0.9
