"""The tool mesh with its end ground: the swept body minus the end's cut volumes (manifold3d).

Only the tip zone takes part in the boolean, and at a coarser resolution than the rest of the
body, so that it stays quick:

1. Ring T is the first ring of `mesh.body.sweep` above `end.geometry.zone_top`. The tip zone
   is a subset of the body's rings below it (`tip_rings`) and ring T itself, each with a subset
   of the ring's vertices (`ring_subset`: the reference polygon simplified within
   `tip_tolerance`, every face's ends and the tooth tips kept), closed by a triangulated cap
   at the tip and on ring T.
2. That closed mesh minus the union of every `end.geometry.Cut` (the convex hull of its
   vertices; the union is built once per set of cut planes). The top cap lies above every
   cut, so the coarse ring T comes out of the boolean unchanged; the cap is dropped.
3. The rest of the body (fine rings T + 1 up) is joined on by a band of triangles from the
   coarse ring T to the fine ring T + 1: each coarse edge fans over the fine vertices between
   its ends.

Every triangle keeps its face label: a body triangle its `mesh.body.REGION_NAMES` label, a cut's
face its cut's kind (`REGION_OF_KIND`). Where cut planes meet at an end edge the boolean can
leave slivers of material (about 1e-6 mm³) apart from the tool: only the largest piece is kept.
"""

from __future__ import annotations

import functools
import itertools
import math

import manifold3d
import mapbox_earcut as earcut
import numpy as np

from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..edges import envelope
from ..end import geometry as end_geometry
from ..end import slices as cut_slices
from ..errors import DesignError
from ..section import flute
from . import body as solid

REGION_OF_KIND = {
    "land": solid.END_LAND,
    "clearance": solid.END_CLEARANCE,
    "gash": solid.GASH,
    "front": solid.GASH,
    "centre": solid.END_CLEARANCE,
}
# The tip zone's resolution relative to the body's: its sections are simplified within
# `solid.Quality.tip_tolerance` mm (or the body's polygon tolerance where that is coarser),
# and it keeps as few of the body's rings as hold its meridian within the same tolerance of
# the chords and its lag-angle steps within TIP_LAG_STEP (rad; the chord sag of the swept
# faces, ρ·Δψ²/8, stays below 0.013 mm at ρ = 10 mm). The cut faces are exact planes at any
# resolution; only the swept faces the cuts leave get coarser.
TIP_LAG_STEP = 0.1
# how far (mm) the full mesh's tip zone lies from the model's surface (`end.sections`'s
# sections): not `tip_tolerance`, which bounds the kept rings' polygons and the meridian's
# chords only. Between the kept rings the swept faces are chords over lag steps of up to
# `TIP_LAG_STEP` (their twist and sag, up to 0.05 mm at the outer radius of a Ø20 tool), and
# at the corner next to the tooth tips the coarse rings miss the cuts' corners by up to
# 0.08 mm (the bull-nose preset).
TIP_DEVIATION = 0.08


def tip_tolerance(q: solid.Quality) -> float:
    """The polygon tolerance and meridian sag (mm) of the tip zone at resolution ``q``."""
    return max(q.tip_tolerance, q.tolerance)


def tip_rings(d: ToolDesign, q: solid.Quality, z: np.ndarray) -> np.ndarray:
    """Indices of the rings at heights ``z`` (mm, from the tip up to ring T) the tip zone keeps.

    The first and the last, and between them as few as keep each step's lag angle within
    `TIP_LAG_STEP` and the envelope's meridian within `tip_tolerance` of its chord (the
    distance in the meridian plane of every skipped ring's envelope point, torus or cone):
    the vertices ride on scaled copies of the meridian, so theirs sag less.
    """
    r, psi = envelope.radius(d, z).tolist(), edges.lag_angle(d, z).tolist()
    zs, tol = z.tolist(), tip_tolerance(q)
    out, a = [0], 0
    for b in range(2, len(zs)):
        dr, dz = r[b] - r[a], zs[b] - zs[a]
        chord = math.hypot(dr, dz)
        sag = max(abs((r[j] - r[a]) * dz - (zs[j] - zs[a]) * dr) for j in range(a + 1, b))
        if abs(psi[b] - psi[a]) > TIP_LAG_STEP or sag > tol * chord:
            a = b - 1
            out.append(a)
    out.append(len(zs) - 1)
    return np.array(out)


def cut_vertices(cut: end_geometry.Cut) -> np.ndarray:
    """Corners (N, 3) of a cut's convex polyhedron (`end.slices.polyhedra`)."""
    return cut_slices.polyhedra([cut.normals], [cut.offsets]).vertices


def _cut_key(d: ToolDesign) -> tuple:
    """A hashable key of ``d``'s cut volumes (their kinds and planes, exactly)."""
    kinds = (c.kind for c in end_geometry.cuts(d))
    return tuple((k, *plane) for k, plane in zip(kinds, end_geometry.planes_key(d), strict=True))


def _cut_solids(d: ToolDesign) -> tuple[manifold3d.Manifold | None, dict[int, str]]:
    """The union of the cuts' manifolds and the kind of each cut's original id.

    Cached by the cuts' planes, not the design: a drag of a field the end does not depend
    on (the helix, the flute's control points, the lengths) reuses the union.
    """
    return _cut_union(_cut_key(d))


@functools.lru_cache(maxsize=8)
def _cut_union(key: tuple) -> tuple[manifold3d.Manifold | None, dict[int, str]]:
    """`_cut_solids` of the cuts ``key`` describes (`_cut_key`)."""
    shapes = cut_slices.polyhedra_of(tuple((n, b) for _, n, b in key))
    solids, kinds = [], {}
    for k, (kind, *_) in enumerate(key):
        points = shapes.vertices[shapes.owner == k]
        if len(points) < 4:
            continue
        solid_ = manifold3d.Manifold.hull_points(points).as_original()
        solids.append(solid_)
        kinds[solid_.original_id()] = kind
    if not solids:
        return None, kinds
    union = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add)
    union.num_tri()  # evaluate now, once
    return union, kinds


def _simplified(points: np.ndarray, tol: float) -> list[int]:
    """Douglas-Peucker: indices into the open chain ``points`` (J, 2) kept within ``tol`` mm."""
    keep = [0, len(points) - 1]
    stack = [(0, len(points) - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        chord = points[j] - points[i]
        rel = points[i + 1 : j] - points[i]
        length = np.hypot(*chord)
        dist = np.abs(rel[:, 0] * chord[1] - rel[:, 1] * chord[0]) / max(length, 1e-300)
        worst = int(np.argmax(dist))
        if dist[worst] > tol:
            k = i + 1 + worst
            keep.append(k)
            stack += [(i, k), (k, j)]
    return keep


def ring_subset(d: ToolDesign, tol: float, coarse: float) -> tuple[np.ndarray, np.ndarray]:
    """The ring vertices the tip zone keeps and a triangulation of the polygon they make.

    Returns the indices (sorted, vertex 0 first) of the reference polygon at tolerance ``tol``
    simplified within ``coarse`` mm, face by face (each face's first vertex and the tooth tips
    kept, so that every coarse edge lies on one face), and its cap triangles (T, 3) into
    them, counter-clockwise. Cached by the polygon, not the design: a drag of a field the
    section does not depend on (the helix, the lengths) reuses it.
    """
    poly, labels = flute.labelled_reference_polygon(d, tol)
    key = np.ascontiguousarray(poly, dtype=float).tobytes(), labels.astype(np.int64).tobytes()
    return _ring_subset(*key, d.flutes, coarse)


@functools.lru_cache(maxsize=16)
def _ring_subset(poly: bytes, labels: bytes, flutes: int, coarse: float) -> tuple:
    """`ring_subset` of the polygon and labels given as bytes."""
    points = np.frombuffer(poly).reshape(-1, 2)
    label = np.frombuffer(labels, dtype=np.int64)
    m = len(points)
    starts = np.flatnonzero(label != np.roll(label, 1))
    starts = np.union1d(starts, np.arange(0, m, m // flutes))
    bounds = np.append(starts, starts[0] + m)
    keep = []
    closed = np.vstack([points, points])
    for a, b in itertools.pairwise(bounds):
        keep.extend(a + i for i in _simplified(closed[a : b + 1], coarse))
    out = np.unique(np.asarray(keep) % m)
    pts = np.ascontiguousarray(points[out], dtype=np.float64)
    tri = earcut.triangulate_float64(pts, np.array([len(pts)], dtype=np.uint32))
    cap = np.asarray(tri, dtype=np.int64).reshape(-1, 3)
    out.setflags(write=False)
    cap.setflags(write=False)
    return out, cap


def _largest_piece(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Mask (T,) of the triangles in the connected piece of largest volume.

    Where cut planes meet at an end edge the boolean can leave slivers (about 1e-6 mm³)
    apart from the tool: the tool is one piece.
    """
    from scipy.sparse import coo_matrix  # on first use: importing the model stays cheap
    from scipy.sparse.csgraph import connected_components

    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]]])
    n = len(points)
    graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    if count == 1:
        return np.ones(len(triangles), dtype=bool)
    a, b, c = (points[triangles[:, i]] for i in range(3))
    volume = np.bincount(
        label[triangles[:, 0]], np.einsum("ij,ij->i", a, np.cross(b, c)), minlength=count
    )
    return label[triangles[:, 0]] == np.argmax(volume)


def _main_piece(result: manifold3d.Manifold, points: np.ndarray, triangles: np.ndarray):
    """`_largest_piece` of ``result``'s mesh (``points``, ``triangles``): all of a single piece.

    manifold3d counts the pieces of an evaluated boolean cheaply (`Manifold.decompose`); the
    graph search runs only where there are slivers to drop.
    """
    if len(result.decompose()) == 1:
        return np.ones(len(triangles), dtype=bool)
    return _largest_piece(points, triangles)


def _manifold(points: np.ndarray, triangles: np.ndarray) -> manifold3d.Manifold:
    """A manifold of a closed mesh whose face ids are the triangle indices."""
    mesh = manifold3d.Mesh64(
        vert_properties=np.ascontiguousarray(points, dtype=np.float64),
        tri_verts=np.ascontiguousarray(triangles, dtype=np.uint32),
        face_id=np.arange(len(triangles), dtype=np.uint32),
    )
    body = manifold3d.Manifold(mesh)
    if body.status() != manifold3d.Error.NoError:
        raise DesignError(f"the tip zone's mesh is not closed ({body.status()})", ())
    return body


def _tip_zone(d: ToolDesign, q: solid.Quality, s: solid.Sweep, top: int):
    """Step 1: the tip zone's closed mesh: points, triangles, regions and `ring_subset`.

    The `tip_rings` of ``s`` up to ring ``top``, each with
    the vertices of `ring_subset`.
    """
    keep, cap = ring_subset(d, q.tolerance, tip_tolerance(q))
    rings = tip_rings(d, q, s.z[: top + 1])
    k, mc = len(rings), len(keep)
    points = np.empty((k, mc, 3))
    points[..., :2] = s.rings[rings[:, None], keep[None, :]]
    points[..., 2] = s.z[rings, None]
    side = solid.side_triangles(k, mc)
    triangles = np.vstack([side, cap[:, ::-1], cap + (k - 1) * mc])
    regions = np.concatenate(
        [np.tile(np.repeat(s.labels[keep] + solid.RAKE_FACE, 2), k - 1), [solid.TIP] * len(cap)]
    )
    return points.reshape(-1, 3), triangles, regions.astype(np.int8), keep


def _ring_vertices(points: np.ndarray, ring: np.ndarray, z: float) -> np.ndarray:
    """Indices into ``points`` (N, 3) of the vertices of ``ring`` (M, 2) at height ``z``.

    Raises `DesignError` unless the points at that height are exactly the ring's.
    """
    on_ring = np.flatnonzero(points[:, 2] == z)
    wanted = ring @ np.array([1.0, 1j])
    found = points[on_ring, :2] @ np.array([1.0, 1j])
    order = np.argsort(found)
    slot = np.minimum(np.searchsorted(found[order], wanted), max(len(found) - 1, 0))
    if len(found) != len(wanted) or not np.array_equal(found[order][slot], wanted):
        raise DesignError("the end's cuts reach the top of the tip zone", ())
    return on_ring[order[slot]]


def _band(keep: np.ndarray, lower: np.ndarray, m: int, labels: np.ndarray):
    """Step 3: the band's outward triangles and their regions.

    From the coarse ring (vertex ids ``lower``, one per ``keep``) to the fine ring (ids
    0 .. m - 1): each coarse edge fans over the fine vertices between its ends.
    """
    mc = len(keep)
    fine = np.arange(m)
    owner = np.searchsorted(keep, fine, side="right") - 1
    fan = np.column_stack([lower[owner], (fine + 1) % m, fine])
    nxt = np.roll(np.arange(mc), -1)
    closing = np.column_stack([lower, lower[nxt], keep[nxt]])
    regions = np.concatenate([labels, labels[keep]]) + solid.RAKE_FACE
    return np.vstack([fan, closing]), regions.astype(np.int8)


def tool_mesh(d: ToolDesign, quality: str | solid.Quality = "preview") -> solid.BodyMesh:
    """`mesh.body.body_mesh` with the end's cuts applied (module docstring), in mm.

    ``ring_z`` and ``tooth_tips`` describe the rings from ring T + 1 up (the tip zone's rings
    are no longer rings); without end geometry this is `mesh.body.body_mesh` itself. The body
    above the tip zone is joined from `mesh.body.sweep`'s rings directly (its quads are
    `mesh.body.side_triangles`, the same for every design of the same size).
    """
    q = solid.quality_of(quality)
    cuts, kind_of_id = _cut_solids(d)
    if cuts is None:
        return solid.body_mesh(d, q)
    s = solid.sweep(d, q)
    k_rings, m = s.rings.shape[:2]
    top = int(np.searchsorted(s.z, end_geometry.zone_top(d), side="right"))
    if top >= k_rings - 2:
        raise DesignError(
            "the gash reaches above the flutes", ("gash_depth_ratio", "long_gash_depth_ratio")
        )
    # 1. the tip zone, closed
    points, triangles, lower_regions, keep = _tip_zone(d, q, s, top)
    n_lower = len(lower_regions)
    # 2. minus the cuts
    result = _manifold(points, triangles) - cuts
    out = result.to_mesh64()
    pts = np.asarray(out.vert_properties)[:, :3]
    tri = np.asarray(out.tri_verts, dtype=np.int64)
    main = _main_piece(result, pts, tri)
    run_index = np.asarray(out.run_index) // 3
    run_id = np.asarray(out.run_original_id)
    origin = run_id[np.searchsorted(run_index, np.arange(len(tri)), side="right") - 1]
    face = np.asarray(out.face_id, dtype=np.int64)
    from_body = ~np.isin(origin, list(kind_of_id))  # a mesh's own id is set on output only
    keep_tri = main & ~(from_body & (face >= n_lower))  # slivers and the top cap go
    regions = np.empty(len(tri), dtype=np.int8)
    regions[from_body] = lower_regions[np.minimum(face[from_body], n_lower - 1)]
    for original, kind in kind_of_id.items():
        regions[origin == original] = REGION_OF_KIND[kind]
    tri, regions = tri[keep_tri], regions[keep_tri]
    used = np.zeros(len(pts), dtype=bool)
    used[tri.ravel()] = True
    pts, tri = pts[used], (np.cumsum(used) - 1)[tri]
    # 3. the coarse ring T comes back unchanged: find its vertices, join the fine body on
    ring_ids = _ring_vertices(pts, s.rings[top, keep], float(s.z[top]))
    first = top + 1
    n_upper = (k_rings - first) * m + 1  # the rings above and the shank end's centre
    band, band_regions = _band(keep, n_upper + ring_ids, m, s.labels)
    return solid.BodyMesh(
        points=solid.ring_points(s, first, np.vstack([[(0.0, 0.0, d.shank_end)], pts])),
        triangles=np.vstack(
            [
                solid.side_triangles(k_rings - first, m),
                solid.shank_end_fan(s, n_upper - 1, -first * m),
                band,
                tri + n_upper,
            ]
        ),
        regions=np.concatenate(
            [
                solid.side_regions(s, first),
                np.full(m, solid.END_FACE, dtype=np.int8),
                band_regions,
                regions,
            ]
        ),
        ring_z=s.z[first:],
        tooth_tips=solid.tooth_tip_indices(d, s, first),
    )
