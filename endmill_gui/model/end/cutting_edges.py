"""The end cutting edges: on centre, and on the rake face just inside the corner A.

Tooth k's end edge runs on its radial frame's line y' = 0, z = z_e(x') (`end.geometry`) from A
to the axis or the centre-gap radius. Just inside A, ahead of a positive-rake side rake face,
that line lies in the flute: there the edge is where the land plane meets the rake face,
found by sampling along the land and bisecting (`onto_body`).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..design.keyed import cached_on
from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..section import flute
from .geometry import centre_cutting, edge_frame, has_end
from .sizes import sizes

_SEARCH = 16  # samples along the land looking for the rake face behind an end-edge point
_REFINEMENTS = 5  # rounds of as many samples again placing it on the rake face (16⁻⁶ of the reach)


def _inside_body(d: ToolDesign, points: np.ndarray) -> np.ndarray:
    """Whether each point (N, 3) of the fluted part lies inside its section (`polygon_at`).

    The fluted section at z is the reference section scaled by S(z) and turned by ψ(z)
    (eq. 4.37): the points are turned and scaled back onto the reference section instead.
    """
    import shapely

    from ..section import neck

    z = points[:, 2]
    back = d.reference_radius / neck.outer_radius(d, z)
    turn = np.exp(-1j * edges.lag_angle(d, z)) * back
    q = (points[:, 0] + 1j * points[:, 1]) * turn
    return shapely.contains_xy(_reference_ring(d), q.real, q.imag)


@cached_on(flute.SECTION_FIELDS, maxsize=16)
def _reference_ring(d: ToolDesign):
    """The reference section (`section.flute.reference_polygon`) as a prepared shapely Polygon."""
    import shapely

    ring = shapely.Polygon(flute.reference_polygon(d, flute.PROFILE_TOLERANCE))
    shapely.prepare(ring)
    return ring


def onto_body(d: ToolDesign, p: np.ndarray, v: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """Points ``p`` (N, 3) moved behind (-v) on the land plane onto the fluted body.

    Each moves at most ``reach`` (N,) mm.
    Per point the first of `_SEARCH` samples inside the section, then `_REFINEMENTS` rounds
    that sample the bracket again as finely (all points at once, one `_inside_body` call a
    round: its cost is per call, not per point), keeping the first sample inside; a point
    itself where it lies on the body or no sample does.
    """
    relief = sizes(d).relief
    fractions = np.linspace(0.0, 1.0, _SEARCH + 1)[:, None]

    def inside(p: np.ndarray, t: np.ndarray) -> np.ndarray:
        q = p - t[..., None] * v
        q[..., 2] = p[:, 2] + t * relief
        return _inside_body(d, q.reshape(-1, 3)).reshape(t.shape)

    steps = fractions * reach[None, :]  # (S + 1, N)
    hit = inside(p, steps)
    first = np.argmax(hit, axis=0)  # the first sample inside (0: p itself)
    cols = np.flatnonzero((first > 0) & hit.any(axis=0))
    out = p.copy()
    if not cols.size:
        return out
    p_sub = p[cols]
    lo, hi = steps[first[cols] - 1, cols], steps[first[cols], cols]
    every = np.arange(cols.size)
    for _ in range(_REFINEMENTS):  # lo outside, hi inside
        grid = lo[None, :] + fractions * (hi - lo)[None, :]
        hit = inside(p_sub, grid[1:-1])
        j = 1 + np.argmax(np.vstack([hit, np.ones((1, cols.size), bool)]), axis=0)
        lo, hi = grid[j - 1, every], grid[j, every]
    out[cols] = p_sub - hi[:, None] * v
    out[cols, 2] = p_sub[:, 2] + hi * relief
    return out


def end_edges(d: ToolDesign, n_points: int = 40) -> list[np.ndarray]:
    """The end cutting edges, one (n_points, 3) array per tooth (mm), from the corner inward.

    Tooth k's runs on y' = 0, z = z_e(x') from A (the side or corner edge's end at z = -R)
    to the axis or the centre-gap radius; where that line lies in the flute (just inside A,
    ahead of a positive-rake side rake face) the edge is where the land plane meets the
    rake face, found by bisection along the land. Without `has_end`: `end.ball.end_edges`.
    """
    return list(_end_edges(d, n_points))


@functools.lru_cache(maxsize=16)
def _end_edges(d: ToolDesign, n_points: int) -> tuple[np.ndarray, ...]:
    """`end_edges`, read-only, once per design (the preview and the full frame share them)."""
    if not has_end(d):
        from .ball import end_edges as ball_edges

        return tuple(ball_edges(d, n_points))
    e = sizes(d)
    f, x_a = edge_frame(d, 0.0)  # tooth 0's; the others are turned copies
    kinds = sorted(set(centre_cutting(d).tolist()))  # to the centre or to the gap
    x = np.array([np.linspace(x_a, 0.0 if to_centre else e.gap, n_points) for to_centre in kinds])
    pts = x[..., None] * f.u
    pts[..., 2] = e.z0 + (x_a - x) * e.dish
    reach = np.maximum(e.land, x * math.sin(math.pi / d.flutes))  # within the wedge
    # both kinds' points moved at once (one `_inside_body` call a round for all of them)
    moved = onto_body(d, pts[:, 1:].reshape(-1, 3), f.v, reach[:, 1:].ravel())
    pts[:, 1:] = moved.reshape(len(kinds), n_points - 1, 3)
    variants = dict(zip(kinds, pts, strict=True))
    out = tuple(
        edges.turned(variants[bool(c)], float(theta))
        for c, theta in zip(centre_cutting(d), edges.tooth_angles(d), strict=True)
    )
    for curve in out:
        curve.setflags(write=False)
    return out
