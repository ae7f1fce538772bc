"""PyVista data from the model's arrays: the body, the cutting edges, envelope, sections."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ..model import edges, end_geometry, end_mesh, end_section, envelope, solid
from ..model.design import ToolDesign
from ..model.errors import DesignError

EDGE_POINTS = 300  # points per cutting-edge polyline
ENVELOPE_RESOLUTION = (96, 64)  # (around, along) samples of the envelope surface
# Display resolutions of the body (`solid.Quality`), coarser than `solid.QUALITIES`, whose
# meshes carry the model's accuracy (volume, slices). A pixel of a 1000-pixel view of an 80 mm
# tool is about 0.1 mm. Full: polygon tolerance 0.006 mm, chord sag between rings
# rho·dpsi²/8 <= 0.005 mm (rho = 6 mm), below a pixel at any zoom a designer uses. Preview
# (while dragging; a software renderer draws it in half the time): 0.02 mm and 0.03 mm.
DISPLAY = {
    "preview": solid.Quality(tolerance=0.02, lag_step=0.2, meridian_step=0.15, depth_step=0.06),
    "full": solid.QUALITIES["coarse"],
}


def point_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Unit vertex normals (N, 3): area-weighted sums of the outward face normals."""
    corner = points.T[:, triangles.T]  # (xyz, corner, T)
    u, v = corner[:, 1] - corner[:, 0], corner[:, 2] - corner[:, 0]
    face = np.empty_like(u)  # u × v, its length twice the area: area weighting
    face[0] = u[1] * v[2] - u[2] * v[1]
    face[1] = u[2] * v[0] - u[0] * v[2]
    face[2] = u[0] * v[1] - u[1] * v[0]
    corners = triangles.T.ravel()
    normals = np.empty((len(points), 3))
    for j in range(3):
        normals[:, j] = np.bincount(corners, np.tile(face[j], 3), len(points))
    length = np.sqrt(np.einsum("ij,ij->i", normals, normals))[:, None]
    return normals / np.where(length > 0, length, 1.0)


def body_polydata(d: ToolDesign, quality: str = "full") -> pv.PolyData:
    """The closed body mesh with its end ground (`end_mesh.tool_mesh`) as PolyData.

    Point data ``Normals`` (outward, area-weighted), cell data ``region`` (indices into
    `solid.REGION_NAMES`).
    """
    mesh = end_mesh.tool_mesh(d, quality)
    poly = pv.PolyData.from_regular_faces(mesh.points, mesh.triangles)
    poly.point_data["Normals"] = point_normals(mesh.points, mesh.triangles)
    poly.point_data.active_normals_name = "Normals"
    poly.cell_data["region"] = mesh.regions.astype(np.int32)
    return poly


def display_mesh(d: ToolDesign, quality: str = "full") -> solid.BodyMesh:
    """The body at a display resolution (`DISPLAY`): ``"preview"`` while dragging, ``"full"``."""
    if quality not in DISPLAY:
        raise DesignError(
            f"display quality {quality!r} is unknown; choose one of {', '.join(DISPLAY)}", ()
        )
    return end_mesh.tool_mesh(d, DISPLAY[quality])


def display_polydata(mesh: solid.BodyMesh) -> pv.PolyData:
    """``mesh`` for display: vertices split between regions, normals per region.

    Every (vertex, region) pair gets its own vertex, so sharp edges (tooth tips, end faces)
    stay sharp under smooth shading; the result is no longer closed. Point data ``Normals``
    (unit, outward), cell data ``region`` (indices into `solid.REGION_NAMES`), one cell per
    triangle of ``mesh``, in the same order.
    """
    tri, regions = mesh.triangles, mesh.regions
    n_regions = len(solid.REGION_NAMES)
    key = tri * n_regions + regions[:, None]
    used = np.zeros(len(mesh.points) * n_regions, dtype=bool)
    used[key.ravel()] = True
    new_index = np.cumsum(used) - 1
    points = mesh.points[np.flatnonzero(used) // n_regions]
    new_tri = new_index[key]
    poly = pv.PolyData.from_regular_faces(points, new_tri)
    poly.point_data["Normals"] = point_normals(points, new_tri)
    poly.point_data.active_normals_name = "Normals"
    poly.cell_data["region"] = regions.astype(np.int32)
    return poly


def edges_polydata(d: ToolDesign, n_points: int = EDGE_POINTS) -> pv.PolyData:
    """The cutting edges (eq. 2.4), then the end cutting edges, one polyline each."""
    curves = edges.cutting_edges(d, n_points) + end_geometry.end_edges(d)
    points = np.vstack(curves)
    starts = np.cumsum([0] + [len(c) for c in curves])
    lines = np.concatenate(
        [
            np.concatenate([[len(c)], s + np.arange(len(c))])
            for c, s in zip(curves, starts, strict=False)
        ]
    )
    return pv.PolyData(points, lines=lines)


def envelope_polydata(d: ToolDesign, resolution=ENVELOPE_RESOLUTION) -> pv.PolyData:
    """The envelope (torus + cone, eq. 2.1-2.2) of the fluted part as a surface of revolution."""
    around, along = resolution
    s_torus, s_cone = envelope.meridian_length(d)
    z = envelope.z_at_meridian(d, np.linspace(0.0, s_torus + s_cone, along))
    r = envelope.radius(d, z)
    phi = np.linspace(0.0, 2 * np.pi, around, endpoint=False)
    points = np.column_stack(
        [np.outer(r, np.cos(phi)).ravel(), np.outer(r, np.sin(phi)).ravel(), np.repeat(z, around)]
    )
    k, i = np.meshgrid(np.arange(along - 1), np.arange(around), indexing="ij")
    a, b = k * around + i, k * around + (i + 1) % around
    quads = np.stack([np.full(a.shape, 4), a, b, b + around, a + around], -1)
    return pv.PolyData(points, quads.ravel())


def section_polydata(d: ToolDesign, z: float) -> pv.PolyData:
    """The section outline at height ``z`` (mm), one closed polyline per ring at that height.

    In the gash zone the section clipped by the end's cuts (`end_section.section_at`: the
    teeth's pieces, holes), elsewhere `section.polygon_at`.
    """
    rings = end_section.section_at(d, z)[0]
    if not rings:  # the end plane: nothing of the tool is left
        return pv.PolyData()
    starts = np.cumsum([0] + [len(r) for r in rings])
    points = np.column_stack([np.vstack(rings), np.full(starts[-1], z)])
    lines = np.concatenate(
        [[len(r) + 1, *range(s, s + len(r)), s] for r, s in zip(rings, starts, strict=False)]
    )
    return pv.PolyData(points, lines=lines)
