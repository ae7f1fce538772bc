"""The tool mesh with its end ground: the swept body minus the end's cut volumes (manifold3d).

Only the tip zone takes part in the boolean, so that it stays quick: the rings of
`solid.body_mesh` up to the first ring at or above `end_geometry.zone_top` (ring K), closed
by a cap on ring K, minus every `end_geometry.Cut` (the convex hull of its vertices). The cap
lies above every cut, so ring K comes out of the boolean unchanged; the cap is dropped and
the rest of the body (from ring K up) is joined on again. Every triangle keeps its face
label: a body triangle its `solid.REGION_NAMES` label, a cut's face its cut's kind
(`REGION_OF_KIND`). Where cut planes meet at an end edge the boolean can leave slivers of
material (about 1e-6 mm³) apart from the tool: only the largest piece is kept.
"""

from __future__ import annotations

import functools
import itertools

import manifold3d
import numpy as np

from . import end_geometry, solid
from .design import ToolDesign
from .errors import DesignError

REGION_OF_KIND = {
    "land": solid.END_LAND,
    "clearance": solid.END_CLEARANCE,
    "gash": solid.GASH,
    "front": solid.GASH,
    "centre": solid.END_CLEARANCE,
}


def cut_vertices(cut: end_geometry.Cut) -> np.ndarray:
    """Corners (N, 3) of a cut's convex polyhedron: the feasible triple plane intersections."""
    n, b = cut.normals, cut.offsets
    triples = np.array(list(itertools.combinations(range(len(n)), 3)))
    a = n[triples]
    solvable = np.abs(np.linalg.det(a)) > 1e-9
    x = np.linalg.solve(a[solvable], b[triples[solvable]][..., None])[..., 0]
    scale = 1e-7 * (1.0 + np.abs(b).max())
    return x[(x @ n.T <= b + scale).all(axis=1)]


@functools.lru_cache(maxsize=8)
def _cut_solids(d: ToolDesign) -> tuple[list, list[str]]:
    """Manifolds of the cuts (each its own original id) and their kinds."""
    solids, kinds = [], []
    for cut in end_geometry.cuts(d):
        corners = cut_vertices(cut)
        if len(corners) < 4:
            continue
        solids.append(manifold3d.Manifold.hull_points(corners).as_original())
        kinds.append(cut.kind)
    return solids, kinds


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


def tool_mesh(d: ToolDesign, quality: str | solid.Quality = "preview") -> solid.BodyMesh:
    """`solid.body_mesh` with the end's cuts applied (module docstring), in mm.

    ``ring_z`` and ``tooth_tips`` describe the rings from ring K up (the tip zone's rings are
    no longer rings); without end geometry this is `solid.body_mesh` itself.
    """
    body = solid.body_mesh(d, quality)
    solids, kinds = _cut_solids(d)
    if not solids:
        return body
    m = body.points.shape[0]
    k_rings = len(body.ring_z)
    ring_size = (body.points.shape[0] - 1) // k_rings
    top = int(np.searchsorted(body.ring_z, end_geometry.zone_top(d)))
    if top >= k_rings - 2:
        raise DesignError("the gash reaches above the flutes", ("gash_depth_ratio",))
    n_side = 2 * ring_size * (k_rings - 1)
    n_tip = len(body.triangles) - n_side - ring_size
    lower_sides = body.triangles[: 2 * ring_size * top]
    tip = body.triangles[n_side : n_side + n_tip]
    cap = solid.cap_triangles(d, solid.quality_of(quality).tolerance) + top * ring_size
    lower = np.vstack([lower_sides, tip, cap])
    lower_regions = np.concatenate(
        [body.regions[: len(lower_sides)], body.regions[n_side : n_side + n_tip]]
    )
    used = np.unique(lower)
    index = np.full(m, -1)
    index[used] = np.arange(len(used))
    base = _manifold(body.points[used], index[lower])
    result = manifold3d.Manifold.batch_boolean([base, *solids], manifold3d.OpType.Subtract)
    pieces = result.decompose()
    if len(pieces) > 1:  # slivers where cut planes meet at an edge: the tool is one piece
        result = max(pieces, key=lambda piece: piece.volume())
    out = result.to_mesh64()
    pts = np.asarray(out.vert_properties)[:, :3]
    tri = np.asarray(out.tri_verts, dtype=np.int64)
    run_index = np.asarray(out.run_index) // 3
    run_id = np.asarray(out.run_original_id)
    run_of_tri = np.searchsorted(run_index, np.arange(len(tri)), side="right") - 1
    origin = run_id[run_of_tri]
    face = np.asarray(out.face_id, dtype=np.int64)
    kind_of_id = {s.original_id(): REGION_OF_KIND[k] for s, k in zip(solids, kinds, strict=True)}
    from_body = ~np.isin(origin, list(kind_of_id))  # a mesh's own id is set on output only
    keep = ~(from_body & (face >= len(lower_regions)))  # the cap goes
    regions = np.empty(len(tri), dtype=np.int8)
    regions[from_body] = lower_regions[np.minimum(face[from_body], len(lower_regions) - 1)]
    for original, region in kind_of_id.items():
        regions[origin == original] = region
    tri, regions = tri[keep], regions[keep]
    # ring K's vertices come back unchanged: join them to the upper body's
    ring_k = body.points[top * ring_size : (top + 1) * ring_size]
    on_ring = pts[:, 2] == body.ring_z[top]
    lookup = {tuple(p): i for i, p in enumerate(ring_k)}
    matched = np.array([lookup.get(tuple(p), -1) for p in pts[on_ring]])
    if (matched < 0).any() or len(matched) != ring_size:
        raise DesignError("the end's cuts reach the top of the tip zone", ())
    upper_points = body.points[top * ring_size :]
    new = ~on_ring
    remap = np.empty(len(pts), dtype=np.int64)
    remap[on_ring] = matched
    remap[new] = len(upper_points) + np.arange(new.sum())
    upper = body.triangles[2 * ring_size * top : n_side]
    upper = np.vstack([upper, body.triangles[n_side + n_tip :]]) - top * ring_size
    upper_regions = np.concatenate(
        [body.regions[2 * ring_size * top : n_side], body.regions[n_side + n_tip :]]
    )
    return solid.BodyMesh(
        points=np.vstack([upper_points, pts[new]]),
        triangles=np.vstack([upper, remap[tri]]),
        regions=np.concatenate([upper_regions, regions]),
        ring_z=body.ring_z[top:],
        tooth_tips=body.tooth_tips[:, top:] - top * ring_size,
    )
