"""The arrays the viewport draws for one design, without PyVista: `SceneArrays`.

Pure numpy from the model (no Qt, no PyVista: an import-linter contract), so a worker process
builds them (`work.frame_parts`) and the UI process only wraps them into PolyData
(`scene.scene_from`, ~1 ms). What is only drawn (display normals, the edge, envelope and
section polylines) is float32: a pixel of a 1000-pixel view of an 80 mm tool is 0.1 mm, and
float32 keeps 1e-5 mm there. The closed body mesh keeps the model's float64 points
(`SceneArrays.mesh`); the body's and the envelope's indices are int32 (well under 2³¹ points),
which halves the bytes a frame carries from the worker process.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..model.design.keyed import cached_on
from ..model.design.tool import ToolDesign
from ..model.edges import curves as edges
from ..model.edges import envelope
from ..model.end import cutting_edges
from ..model.end import sections as end_section
from ..model.errors import DesignError
from ..model.mesh import body as solid
from ..model.mesh import ground as end_mesh

EDGE_POINTS = 300  # points per cutting-edge polyline
ENVELOPE_RESOLUTION = (96, 64)  # (around, along) samples of the envelope surface
# Display resolutions of the body (`mesh.body.Quality`), coarser than `mesh.body.QUALITIES`, whose
# meshes carry the model's accuracy (volume, slices). A pixel of a 1000-pixel view of an 80 mm
# tool is about 0.1 mm. Full: polygon tolerance 0.01 mm, chord sag between rings
# rho·dpsi²/8 <= 0.011 mm (rho = 6 mm), a tenth of a pixel (at 0.006 and 0.005 mm, 56 % more
# triangles to build and draw: the same picture within FXAA's noise). Preview
# (while dragging, drawn at half the pixels per side: a pixel is about 0.2 mm): 0.03 mm and
# 0.07 mm, a third of the triangles fewer than at 0.02 and 0.03 mm (the neck held half of
# them), which a software renderer draws, and the frames process builds, in proportion.
DISPLAY = {
    "preview": solid.Quality(tolerance=0.03, lag_step=0.3, meridian_step=0.2, depth_step=0.1),
    "full": solid.QUALITIES["coarse"],
}
# the fields the envelope (`envelope`: its radius and meridian) reads
ENVELOPE_FIELDS = ("diameter", "corner_radius", "taper_angle", "flute_length")
DRAWN = np.float32  # what is only drawn
INDEX = np.int32  # vertex indices of the body and the envelope


@dataclass(frozen=True)
class Lines:
    """Polylines as VTK wants them: ``points`` (N, 3) and ``lines`` [n, i0, ..., n, j0, ...]."""

    points: np.ndarray
    lines: np.ndarray


@dataclass(frozen=True)
class BodyArrays:
    """The display body of one design (`body_arrays`; tool frame, mm).

    Attributes
    ----------
    design : ToolDesign
    quality : str
        ``"preview"`` or ``"full"`` (`DISPLAY`).
    mesh : solid.BodyMesh
        The closed body at display resolution: float64 points, int32 triangles.
    body_vertices : (P,) int32 ndarray
        The display body's vertices: indices into ``mesh.points``, one per (vertex, region)
        pair (`split_by_region`).
    body_triangles : (T, 3) int32 ndarray
        Triangles over ``body_vertices``, in the order of ``mesh.triangles``.
    body_normals : (P, 3) float32 ndarray
        Unit outward normals of the display body, per region.
    """

    design: ToolDesign
    quality: str
    mesh: solid.BodyMesh
    body_vertices: np.ndarray
    body_triangles: np.ndarray
    body_normals: np.ndarray


@dataclass(frozen=True)
class LineArrays:
    """The lines and the envelope of one design (`line_arrays`; tool frame, mm).

    Attributes
    ----------
    design : ToolDesign
    cutting_edges : list of (N, 3) ndarray
        The cutting edges, one per tooth (eq. 2.4), float64.
    edges : Lines
        The cutting edges, then the end cutting edges, one polyline each.
    envelope : (points (M, 3), faces) of ndarray
        The envelope surface (quads): float32 points, int32 faces.
    section : Lines or None
        The section outline at ``section_z``; ``None`` at the end plane (nothing is left).
    section_z : float
        Height of the section outline (mm), on the tool.
    """

    design: ToolDesign
    cutting_edges: list
    edges: Lines
    envelope: tuple[np.ndarray, np.ndarray]
    section: Lines | None
    section_z: float


@dataclass(frozen=True)
class SceneArrays(LineArrays, BodyArrays):
    """What `scene.SceneData` is made of, for one design (`joined`).

    The fields of `BodyArrays`, then those of `LineArrays`.
    """


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """u × v of (3, ...) arrays, component by component: (3, ...)."""
    out = np.empty_like(u)
    out[0] = u[1] * v[2] - u[2] * v[1]
    out[1] = u[2] * v[0] - u[0] * v[2]
    out[2] = u[0] * v[1] - u[1] * v[0]
    return out


def face_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(3, T): each triangle's u × v (corner 1 - corner 0, corner 2 - corner 0), twice its area."""
    corner = points.T[:, triangles.T]  # (xyz, corner, T)
    return _cross(corner[:, 1] - corner[:, 0], corner[:, 2] - corner[:, 0])


def _side_grid(mesh: solid.BodyMesh) -> tuple[int, int]:
    """(K, M) when ``mesh`` begins with `mesh.body.side_triangles` of its K rings of M vertices.

    As `mesh.body.body_mesh` and `mesh.ground.tool_mesh` build it (checked, not assumed); else (0,
    0).
    """
    k, tri = len(mesh.ring_z), mesh.triangles
    m = int(tri[0, 2]) - 1 if len(tri) else 0
    n = 2 * m * (k - 1)
    if k < 2 or m < 3 or n > len(tri) or k * m > len(mesh.points):
        return 0, 0
    return (k, m) if np.array_equal(tri[:n], solid.side_triangles(k, m)) else (0, 0)


def mesh_face_normals(mesh: solid.BodyMesh) -> np.ndarray:
    """`face_normals` of ``mesh``, the same bits; its quads between rings without gathering.

    The corners of the quads of `mesh.body.side_triangles` are neighbours in the (K, M) grid of
    ring vertices: shifted views of it, not K·M·6 indexed reads.
    """
    k, m = _side_grid(mesh)
    n = 2 * m * (k - 1)
    out = np.empty((3, len(mesh.triangles)))
    if n:
        ring = mesh.points[: k * m].T.reshape(3, k, m)
        a, e = ring[:, :-1], ring[:, 1:]  # vertex i of ring k and of ring k + 1
        b, c = np.roll(a, -1, axis=2), np.roll(e, -1, axis=2)  # vertex i + 1
        quads = out[:, :n].reshape(3, k - 1, m, 2)
        quads[..., 0] = _cross(b - a, c - a)  # triangle (a, b, c)
        quads[..., 1] = _cross(c - a, e - a)  # triangle (a, c, e)
    out[:, n:] = face_normals(mesh.points, mesh.triangles[n:])
    return out


def vertex_normals(faces: np.ndarray, triangles: np.ndarray, n: int) -> np.ndarray:
    """Unit normals (n, 3) of the vertices: sums of the (3, T) ``faces`` of their triangles."""
    corners = triangles.T.ravel()
    normals = np.empty((n, 3))
    for j in range(3):
        normals[:, j] = np.bincount(corners, np.tile(faces[j], 3), n)
    length = np.sqrt(np.einsum("ij,ij->i", normals, normals))[:, None]
    return normals / np.where(length > 0, length, 1.0)


def point_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Unit vertex normals (N, 3): area-weighted sums of the outward face normals."""
    return vertex_normals(face_normals(points, triangles), triangles, len(points))


def display_mesh(d: ToolDesign, quality: str = "full") -> solid.BodyMesh:
    """The body at a display resolution (`DISPLAY`): ``"preview"`` while dragging, ``"full"``."""
    if quality not in DISPLAY:
        raise DesignError(
            f"display quality {quality!r} is unknown; choose one of {', '.join(DISPLAY)}", ()
        )
    return end_mesh.tool_mesh(d, DISPLAY[quality])


def split_by_region(mesh: solid.BodyMesh) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (P,), triangles (T, 3)): one vertex per (vertex, region) pair of ``mesh``.

    ``vertices`` index ``mesh.points``; the triangles are those of ``mesh`` over them, so
    sharp edges (tooth tips, end faces) stay sharp under smooth shading.
    """
    tri, regions = mesh.triangles, mesh.regions
    n_regions = len(solid.REGION_NAMES)
    key = tri * n_regions + regions[:, None]
    used = np.zeros(len(mesh.points) * n_regions, dtype=bool)
    used[key.ravel()] = True
    new_index = np.cumsum(used) - 1
    return np.flatnonzero(used) // n_regions, new_index[key]


def polylines(curves: list, closed: bool = False) -> Lines:
    """``curves`` ((n_k, 3) arrays) as one `Lines`; ``closed``: each back to its first point."""
    sizes = [len(c) for c in curves]
    starts = np.cumsum([0, *sizes])
    lines = np.concatenate(
        [
            np.concatenate([[n + closed], s + np.arange(n), [s] * closed])
            for n, s in zip(sizes, starts, strict=False)
        ]
    )
    return Lines(np.vstack(curves).astype(DRAWN), lines.astype(np.int64))


def edge_lines(d: ToolDesign, n_points: int = EDGE_POINTS) -> tuple[list, Lines]:
    """(the cutting edges, eq. 2.4; `Lines` of them and then the end cutting edges)."""
    cutting = edges.cutting_edges(d, n_points)
    return cutting, polylines(cutting + cutting_edges.end_edges(d))


@cached_on(ENVELOPE_FIELDS, maxsize=16)
def envelope_surface(d: ToolDesign, resolution=ENVELOPE_RESOLUTION) -> tuple:
    """(points (M, 3), quad faces): the envelope (torus + cone, eq. 2.1-2.2) of the fluted part.

    Read-only, cached by `ENVELOPE_FIELDS` (a drag of the helix or the flute reuses it).
    """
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
    out = points.astype(DRAWN), quads.ravel().astype(INDEX)
    for array in out:
        array.setflags(write=False)
    return out


def section_outline(d: ToolDesign, z: float) -> Lines | None:
    """The section outline at height ``z`` (mm), one closed polyline per ring at that height.

    In the gash zone the section clipped by the end's cuts (`end.sections.section_at`: the
    teeth's pieces, holes), elsewhere `section.cut.polygon_at`; ``None`` at the end plane.
    """
    rings = end_section.section_at(d, z)[0]
    if not rings:
        return None
    return polylines([np.column_stack([r, np.full(len(r), z)]) for r in rings], closed=True)


def scene_arrays(
    d: ToolDesign,
    quality: str = "full",
    section_z: float | None = None,
    edge_points: int = EDGE_POINTS,
) -> SceneArrays:
    """Build the `SceneArrays` of design ``d`` (pure numpy: runs in a worker process).

    The same as `body_arrays` and `line_arrays` joined (`joined`), which the window's frames
    compute in two processes at once.

    Parameters
    ----------
    quality : {"preview", "full"}
        Display resolution of the body (`DISPLAY`).
    section_z : float or None
        Height of the section outline (mm), clipped to the tool; ``None``: half way up the flutes.
    edge_points : int
        Points per cutting-edge polyline.
    """
    return joined(body_arrays(d, quality), line_arrays(d, section_z, edge_points))


def body_arrays(d: ToolDesign, quality: str = "full") -> BodyArrays:
    """The display body of ``d`` at ``quality`` (`DISPLAY`), split by region, with normals."""
    body = display_mesh(d, quality)
    vertices, triangles = split_by_region(body)
    # the split body's vertices are the mesh's: the same faces, summed per (vertex, region)
    normals = vertex_normals(mesh_face_normals(body), triangles, len(vertices))
    return BodyArrays(
        design=d,
        quality=quality,
        mesh=replace(body, triangles=body.triangles.astype(INDEX)),
        body_vertices=vertices.astype(INDEX),
        body_triangles=triangles.astype(INDEX),
        body_normals=normals.astype(DRAWN),
    )


def line_arrays(
    d: ToolDesign, section_z: float | None = None, edge_points: int = EDGE_POINTS
) -> LineArrays:
    """The edges, the envelope and the section outline of ``d`` (`scene_arrays`' parameters)."""
    z = d.flute_end / 2 if section_z is None else section_z
    z = float(np.clip(z, d.tip_z, d.shank_end))
    cutting, lines = edge_lines(d, edge_points)
    return LineArrays(
        design=d,
        cutting_edges=cutting,
        edges=lines,
        envelope=envelope_surface(d),
        section=section_outline(d, z),
        section_z=z,
    )


def joined(body: BodyArrays, lines: LineArrays) -> SceneArrays:
    """The `SceneArrays` of one design's `BodyArrays` and `LineArrays`."""
    if body.design != lines.design:
        raise ValueError("the body's and the lines' arrays are of different designs")
    halves = (body, lines)
    return SceneArrays(**{k: getattr(h, k) for h in halves for k in h.__dataclass_fields__})
