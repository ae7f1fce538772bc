"""The tool mesh with its end ground: the swept body minus the end's cut volumes (manifold3d).

Only the tip zone takes part in the boolean, and at a coarser resolution than the rest of the
body, so that it stays quick:

1. Ring T is the first ring of `solid.body_mesh` above `end_geometry.zone_top`. The tip zone
   is every `tip_stride`-th ring of the body below it and ring T itself, each with a subset
   of the ring's vertices (`ring_subset`: the reference polygon simplified within
   `tip_tolerance`, every face's ends and the tooth tips kept), closed by a triangulated cap
   at the tip and on ring T.
2. That closed mesh minus the union of every `end_geometry.Cut` (the convex hull of its
   vertices; the union is built once per set of cut planes). The top cap lies above every
   cut, so the coarse ring T comes out of the boolean unchanged; the cap is dropped.
3. The rest of the body (fine rings T + 1 up) is joined on by a band of triangles from the
   coarse ring T to the fine ring T + 1: each coarse edge fans over the fine vertices between
   its ends.

Every triangle keeps its face label: a body triangle its `solid.REGION_NAMES` label, a cut's
face its cut's kind (`REGION_OF_KIND`). Where cut planes meet at an end edge the boolean can
leave slivers of material (about 1e-6 mm³) apart from the tool: only the largest piece is kept.
"""

from __future__ import annotations

import functools
import itertools

import manifold3d
import mapbox_earcut as earcut
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from . import end_geometry, flute, solid
from .design import ToolDesign
from .errors import DesignError

REGION_OF_KIND = {
    "land": solid.END_LAND,
    "clearance": solid.END_CLEARANCE,
    "gash": solid.GASH,
    "front": solid.GASH,
    "centre": solid.END_CLEARANCE,
}
# The tip zone's resolution relative to the body's: its sections are simplified within
# TIP_TOLERANCE mm (or the body's polygon tolerance where that is coarser), and it keeps
# every `tip_stride`-th of the body's rings, so that its lag-angle steps stay at most
# TIP_LAG_STEP (rad; the chord sag of the swept faces, ρ·Δψ²/8, stays below 0.013 mm at
# ρ = 10 mm). The cut faces are exact planes at any resolution; only the swept faces the cuts
# leave get coarser.
TIP_TOLERANCE = 0.005
TIP_LAG_STEP = 0.1


def tip_tolerance(q: solid.Quality) -> float:
    """The polygon tolerance (mm) of the tip zone for a body of resolution ``q``."""
    return max(TIP_TOLERANCE, q.tolerance)


def tip_stride(q: solid.Quality) -> int:
    """Every how many of the body's rings the tip zone keeps at resolution ``q``."""
    return max(1, int(TIP_LAG_STEP / q.lag_step + 1e-9))


@functools.lru_cache(maxsize=8)
def _triples(count: int) -> np.ndarray:
    """All index triples of ``count`` planes, (C, 3)."""
    return np.array(list(itertools.combinations(range(count), 3)))


def _corners(normals: np.ndarray, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Corners of K polyhedra {p : normals p <= offsets}: normals (K, P, 3), offsets (K, P).

    Returns (K, C, 3) points and a (K, C) mask of the feasible ones: every triple of planes
    solved by Cramer's rule (cross products), kept where it is regular and inside every plane.
    """
    t = _triples(normals.shape[1])
    a, b, c = (normals[:, t[:, j]] for j in range(3))
    bc, ca, ab = np.cross(b, c), np.cross(c, a), np.cross(a, b)
    det = np.einsum("kci,kci->kc", a, bc)
    off = offsets[:, t]
    regular = np.abs(det) > 1e-9
    with np.errstate(all="ignore"):
        x = (off[..., :1] * bc + off[..., 1:2] * ca + off[..., 2:] * ab) / det[..., None]
    scale = 1e-7 * (1.0 + np.abs(offsets).max(axis=1))
    side = np.einsum("kci,kpi->kcp", np.where(regular[..., None], x, 0.0), normals)
    feasible = regular & (side <= offsets[:, None, :] + scale[:, None, None]).all(axis=2)
    return x, feasible


def cut_vertices(cut: end_geometry.Cut) -> np.ndarray:
    """Corners (N, 3) of a cut's convex polyhedron: the feasible triple plane intersections."""
    x, feasible = _corners(cut.normals[None], cut.offsets[None])
    return x[0][feasible[0]]


def _cut_key(cuts: list[end_geometry.Cut]) -> tuple:
    """A hashable key of the cut volumes (their kinds and planes, exactly)."""
    return tuple((c.kind, c.normals.tobytes(), c.offsets.tobytes()) for c in cuts)


def _cut_solids(d: ToolDesign) -> tuple[manifold3d.Manifold | None, dict[int, str]]:
    """The union of the cuts' manifolds and the kind of each cut's original id.

    Cached by the cuts' planes, not the design: a drag of a field the end does not depend
    on (the helix, the flute's control points, the lengths) reuses the union.
    """
    return _cut_union(_cut_key(end_geometry.cuts(d)))


@functools.lru_cache(maxsize=8)
def _cut_union(key: tuple) -> tuple[manifold3d.Manifold | None, dict[int, str]]:
    """`_cut_solids` of the cuts ``key`` describes (`_cut_key`)."""
    by_size: dict[int, list] = {}
    for kind, normals, offsets in key:
        n, b = np.frombuffer(normals).reshape(-1, 3), np.frombuffer(offsets)
        by_size.setdefault(len(b), []).append((kind, n, b))
    solids, kinds = [], {}
    for group in by_size.values():
        x, feasible = _corners(np.stack([n for _, n, _ in group]), np.stack([b for *_, b in group]))
        for (kind, *_), points, ok in zip(group, x, feasible, strict=True):
            if ok.sum() < 4:
                continue
            solid_ = manifold3d.Manifold.hull_points(points[ok]).as_original()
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


def _tip_zone(d: ToolDesign, q: solid.Quality, body: solid.BodyMesh, top: int):
    """Step 1: the tip zone's closed mesh: points, triangles, regions and `ring_subset`.

    Every `tip_stride`-th ring of ``body`` below ring ``top``, and ring ``top``, each with
    the vertices of `ring_subset`.
    """
    keep, cap = ring_subset(d, q.tolerance, tip_tolerance(q))
    _, labels = flute.labelled_reference_polygon(d, q.tolerance)
    m = (len(body.points) - 1) // len(body.ring_z)
    rings = np.append(np.arange(0, top, tip_stride(q)), top)
    k, mc = len(rings), len(keep)
    points = body.points[(rings[:, None] * m + keep[None, :]).ravel()]
    side = solid.side_triangles(k, mc)
    triangles = np.vstack([side, cap[:, ::-1], cap + (k - 1) * mc])
    regions = np.concatenate(
        [np.tile(np.repeat(labels[keep] + solid.RAKE_FACE, 2), k - 1), [solid.TIP] * len(cap)]
    )
    return points, triangles, regions.astype(np.int8), keep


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
    """`solid.body_mesh` with the end's cuts applied (module docstring), in mm.

    ``ring_z`` and ``tooth_tips`` describe the rings from ring T + 1 up (the tip zone's rings
    are no longer rings); without end geometry this is `solid.body_mesh` itself.
    """
    q = solid.quality_of(quality)
    body = solid.body_mesh(d, q)
    cuts, kind_of_id = _cut_solids(d)
    if cuts is None:
        return body
    k_rings = len(body.ring_z)
    m = (body.points.shape[0] - 1) // k_rings
    top = int(np.searchsorted(body.ring_z, end_geometry.zone_top(d), side="right"))
    if top >= k_rings - 2:
        raise DesignError("the gash reaches above the flutes", ("gash_depth_ratio",))
    # 1. the tip zone, closed
    top_z = float(body.ring_z[top])
    top_ring = body.points[top * m : (top + 1) * m, :2]
    points, triangles, lower_regions, keep = _tip_zone(d, q, body, top)
    n_lower = len(lower_regions)
    # 2. minus the cuts
    base = _manifold(points, triangles)
    result = base - cuts
    out = result.to_mesh64()
    pts = np.asarray(out.vert_properties)[:, :3]
    tri = np.asarray(out.tri_verts, dtype=np.int64)
    main = _largest_piece(pts, tri)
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
    ring_ids = _ring_vertices(pts, top_ring[keep], top_z)
    upper_start = (top + 1) * m
    upper_points = body.points[upper_start:]
    _, labels = flute.labelled_reference_polygon(d, q.tolerance)
    band, band_regions = _band(keep, len(upper_points) + ring_ids, m, labels)
    n_side = 2 * m * (k_rings - 1)
    n_tip = len(body.triangles) - n_side - m
    upper = np.vstack(
        [body.triangles[2 * m * (top + 1) : n_side], body.triangles[n_side + n_tip :]]
    )
    upper_regions = np.concatenate(
        [body.regions[2 * m * (top + 1) : n_side], body.regions[n_side + n_tip :]]
    )
    return solid.BodyMesh(
        points=np.vstack([upper_points, pts]),
        triangles=np.vstack([upper - upper_start, band, tri + len(upper_points)]),
        regions=np.concatenate([upper_regions, band_regions, regions]),
        ring_z=body.ring_z[top + 1 :],
        tooth_tips=body.tooth_tips[:, top + 1 :] - upper_start,
    )
