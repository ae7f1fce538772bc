"""PyVista data from the model's arrays: the body, the cutting edges, envelope, sections."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ..model import edges, envelope, section, solid
from ..model.design import ToolDesign

EDGE_POINTS = 300  # points per cutting-edge polyline
ENVELOPE_RESOLUTION = (96, 64)  # (around, along) samples of the envelope surface


def _faces(triangles: np.ndarray) -> np.ndarray:
    """VTK face array ``[3, a, b, c, 3, ...]`` of (T, 3) triangles."""
    return np.column_stack([np.full(len(triangles), 3), triangles]).ravel()


def point_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Unit vertex normals (N, 3): area-weighted sums of the outward face normals."""
    a, b, c = (points[triangles[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)  # length = twice the area: area weighting
    normals = np.column_stack(
        [
            sum(np.bincount(triangles[:, i], face[:, j], len(points)) for i in range(3))
            for j in range(3)
        ]
    )
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.where(length > 0, length, 1.0)


def body_polydata(d: ToolDesign, quality: str = "full") -> pv.PolyData:
    """The closed body mesh (`solid.body_mesh`) as PolyData.

    Point data ``Normals`` (outward, area-weighted), cell data ``region`` (indices into
    `solid.REGION_NAMES`).
    """
    mesh = solid.body_mesh(d, quality)
    poly = pv.PolyData(mesh.points, _faces(mesh.triangles))
    poly.point_data["Normals"] = point_normals(mesh.points, mesh.triangles)
    poly.point_data.active_normals_name = "Normals"
    poly.cell_data["region"] = mesh.regions.astype(np.int32)
    return poly


def shaded_polydata(body: pv.PolyData) -> pv.PolyData:
    """A copy of ``body`` for display: vertices split between regions, normals per region.

    Every (vertex, region) pair gets its own vertex, so sharp edges (tooth tips, end faces)
    stay sharp under smooth shading; the copy is no longer closed.
    """
    tri = body.regular_faces
    regions = np.asarray(body.cell_data["region"])
    n_regions = len(solid.REGION_NAMES)
    key = tri.astype(np.int64) * n_regions + regions[:, None]
    used = np.zeros(body.n_points * n_regions, dtype=bool)
    used[key.ravel()] = True
    new_index = np.cumsum(used) - 1
    points = np.asarray(body.points)[np.flatnonzero(used) // n_regions]
    new_tri = new_index[key]
    poly = pv.PolyData(points, _faces(new_tri))
    poly.point_data["Normals"] = point_normals(points, new_tri)
    poly.point_data.active_normals_name = "Normals"
    poly.cell_data["region"] = regions
    return poly


def edges_polydata(d: ToolDesign, n_points: int = EDGE_POINTS) -> pv.PolyData:
    """The cutting edges (eq. 2.4) as one polyline per tooth."""
    curves = edges.cutting_edges(d, n_points)
    points = np.vstack(curves)
    lines = np.concatenate(
        [np.concatenate([[n_points], k * n_points + np.arange(n_points)]) for k in range(d.flutes)]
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
    """The section outline at height ``z`` (mm) as a closed polyline at that height."""
    poly = section.polygon_at(d, z)
    points = np.column_stack([poly, np.full(len(poly), z)])
    lines = np.concatenate([[len(poly) + 1], np.arange(len(poly)), [0]])
    return pv.PolyData(points, lines=lines)
