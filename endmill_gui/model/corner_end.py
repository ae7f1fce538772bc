"""The corner's flank: the end's relief carried up the corner (torus) edge to the side's.

The end cuts of `end_geometry` are planes made for a flat end. Over a corner of radius R
their land and clearance planes, which rise behind the end edge, would grind the corner
edge itself just above its lowest point A (behind A the lagging corner edge stays low while
the planes rise: on a Ø10 tool with R = 3 by 0.08 mm over its lowest 0.5 mm), so that the
edge the tool cuts with would leave the end edge with a gap. Here the end's land and
clearance stop at the meridian plane through A (the corner's outward normal plane there,
x' <= x_A), and the corner's own flank is ground by pieces that follow the corner edge from
A (or, for a ball, from the ground centre, `ball_end`) up to the torus/cone tangency, the
way a wheel follows the corner profile. Each piece i covers the corner edge between
meridian angles η_i and η_(i+1) of the torus (z = R·sin η):

- between the two meridian planes through the edge points P_i and P_(i+1) (normal: the
  meridian's tangent there), so neighbouring pieces share a face and leave no gap;
- behind the edge: beyond the plane through the chord P_i P_(i+1) that holds the
  envelope's normal n at the piece's middle M, and within the mid-gap plane π/n behind;
- ``land``: outside the relief plane that holds the chord and the direction
  b = -v - n·tan β (v the cutting direction at M: the plane falls away from the envelope
  behind the edge at β, measured in the cutting direction as the end relief is),
  moved outward until every sampled point of the corner edge lies on or inside it, so
  that the edge itself is never ground;
- ``clearance``: outside the plane that holds the chord's direction and b for the
  clearance angle, through the land plane's line a land width behind the edge;
- not farther out than the envelope at M plus a margin.

Along the corner the relief, clearance and land width blend linearly in η from the end's
(β1, β2, b1) at the start to the side's (α2, α3 and the land EF's length at that height) at
the tangency, where the pieces fall onto the swept side flank: so the end flank runs into
the side flank without a step. At A a piece's land plane meets the end's land plane on the
plane x' = x_A (both rise by tan β1 per unit behind the edge there): the end edge runs on
into the corner edge at A with no gap. (Corners larger than `end_geometry.MAX_CORNER`·D
have a ground centre instead of end teeth, `ball_end`, and the same flank.) The gash stops
where the core reaches the end edge's outer end (`gash_top`), so that it does not tunnel
under the corner.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from . import edges, end_geometry, envelope
from .design import ToolDesign

FACET_SAG = 5e-4  # a piece's largest sag R·Δη²/8 along the corner, a fraction of D
MAX_PIECES = 14  # pieces per tooth along the corner
_MARGIN = 0.05  # outward reach beyond the envelope, a fraction of D


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def meridian_angles(d: ToolDesign, start: float) -> np.ndarray:
    """Meridian angles η (rad) of the piece boundaries, from ``start`` to the tangency -α."""
    top = -d.taper_rad
    step = math.sqrt(8.0 * FACET_SAG * d.diameter / d.corner_radius)
    count = int(np.clip(math.ceil((top - start) / step), 2, MAX_PIECES))
    return np.linspace(start, top, count + 1)


def _meridian(eta: float, psi: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit meridian tangent (up the corner) and outward normal of the torus at (η, ψ)."""
    radial = np.array([math.cos(psi), math.sin(psi), 0.0])
    up = np.array([0.0, 0.0, 1.0])
    return -math.sin(eta) * radial + math.cos(eta) * up, math.cos(eta) * radial + math.sin(eta) * up


def _edge(d: ToolDesign, eta: np.ndarray) -> np.ndarray:
    """Tooth 0's corner edge at meridian angles ``eta`` (N, 3), mm."""
    return edges.edge_points(d, d.corner_radius * np.sin(np.asarray(eta, dtype=float)))


def _plane(normal: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, float]:
    """The half-space normal·p <= normal·point."""
    return normal, float(normal @ point)


@dataclass(frozen=True)
class Station:
    """A piece boundary on tooth 0's corner edge, at meridian angle η.

    The edge point P, the meridian tangent m, the land's and the clearance's directions
    behind the edge (in the meridian plane through P, one unit against the cutting
    direction: -v - n·tan β) and the land's back point Q = P + b·(land direction), b the
    land width.
    """

    p: np.ndarray
    m: np.ndarray
    land: np.ndarray
    clear: np.ndarray
    q: np.ndarray


def station(d: ToolDesign, eta: float, g: float) -> Station:
    """The `Station` at meridian angle ``eta`` with blend ``g`` (module docstring)."""
    e = end_geometry.sizes(d)
    p = _edge(d, [eta])[0]
    psi = math.atan2(p[1], p[0])
    m, normal = _meridian(eta, psi)
    v = end_geometry.cutting_side(d) * np.array([-math.sin(psi), math.cos(psi), 0.0])
    relief = math.tan(math.radians((1 - g) * d.end_relief_angle + g * d.relief_angle))
    clearance = math.tan(math.radians((1 - g) * d.end_clearance_angle + g * d.clearance_angle))
    scale = float(envelope.radius(d, p[2])) / d.reference_radius
    width = (1 - g) * e.land + g * d.land_length * scale
    land = -v - normal * relief
    return Station(p, m, land, -v - normal * clearance, p + width * land)


def _outward(normal: np.ndarray, towards: np.ndarray) -> np.ndarray:
    return normal if normal @ towards > 0 else -normal


def _piece(d: ToolDesign, a: Station, b: Station) -> list[tuple[str, list]]:
    """The planes of the cuts of tooth 0's piece between stations ``a`` and ``b``.

    The land is one plane through P_a, P_b holding the land direction at the middle; the
    clearance is the ruled surface from the line (Q_a, clearance direction at a) to that at
    b, as two triangles split by the diagonal from Q_a to F_b (F = Q + D·direction), so that
    neighbouring pieces' clearances meet on their common meridian plane without a step.
    """
    mid_eta = _eta_of(d, 0.5 * (a.p[2] + b.p[2]))
    mid = _edge(d, [mid_eta])[0]
    psi = math.atan2(mid[1], mid[0])
    _, normal = _meridian(mid_eta, psi)
    v = end_geometry.cutting_side(d) * np.array([-math.sin(psi), math.cos(psi), 0.0])
    chord = _unit(b.p - a.p)
    behind = _outward(_unit(np.cross(chord, normal)), -v)
    c, s = math.cos(math.pi / d.flutes), math.sin(math.pi / d.flutes)
    radial = np.array([math.cos(psi), math.sin(psi), 0.0])
    common = [
        _plane(-behind, a.p),  # behind the edge
        (-s * radial - c * v, 0.0),  # within the mid-gap plane behind
        _plane(-a.m, a.p),
        _plane(b.m, b.p),
        _plane(normal, mid + _MARGIN * d.diameter * normal),
    ]
    n_land = _outward(_unit(np.cross(chord, 0.5 * (a.land + b.land))), normal)
    reach = d.diameter
    fa, fb = a.q + reach * a.clear, b.q + reach * b.clear
    n_1 = _outward(_unit(np.cross(b.q - a.q, fb - a.q)), normal)
    n_2 = _outward(_unit(np.cross(fb - a.q, fa - a.q)), normal)
    split = _unit(np.cross(fb - a.q, normal))  # the diagonal's plane, toward b's side
    split = _outward(split, b.q - a.q)
    return [
        ("land", [_plane(-n_land, a.p), *common]),
        ("clearance", [_plane(-n_1, a.q), _plane(-split, a.q), *common]),
        ("clearance", [_plane(-n_2, a.q), _plane(split, a.q), *common]),
    ]


def _eta_of(d: ToolDesign, z: float) -> float:
    """The torus's meridian angle η at height ``z`` (mm), z = R·sin η."""
    return math.asin(max(-1.0, min(1.0, z / d.corner_radius)))


@functools.lru_cache(maxsize=16)
def _tooth0_planes(d: ToolDesign, start: float) -> tuple:
    """(kind, normals, offsets) of tooth 0's flank pieces from meridian angle ``start``."""
    eta = meridian_angles(d, start)
    stations = [station(d, h, (h - eta[0]) / (eta[-1] - eta[0])) for h in eta]
    return tuple(
        (kind, *bounded(d, planes))
        for a, b in zip(stations[:-1], stations[1:], strict=True)
        for kind, planes in _piece(d, a, b)
    )


def bounded(d: ToolDesign, planes: list) -> tuple[np.ndarray, np.ndarray]:
    """Normals and offsets of ``planes`` ((normal, offset) pairs) and the tip zone's box.

    The box (`end_geometry`'s, up to `end_geometry.zone_top`) keeps every cut bounded, so
    that its corners are its polyhedron (a 2-flute tool's mid-gap plane bounds nothing
    behind the edge).
    """
    box_n, box_b = end_geometry._box(d)
    normals = np.vstack([np.array([n for n, _ in planes]), box_n])
    return normals, np.concatenate([[o for _, o in planes], box_b])


def flank_cuts(d: ToolDesign, start: float) -> list[end_geometry.Cut]:
    """The flank pieces of every tooth (module docstring) from meridian angle ``start``."""
    out = []
    for k, theta in enumerate(edges.tooth_angles(d)):
        c, s = math.cos(theta), math.sin(theta)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        for kind, normals, offsets in _tooth0_planes(d, start):
            out.append(end_geometry.Cut(kind, k, normals @ turn.T, offsets))
    return out


def flank_top(d: ToolDesign) -> float:
    """Highest z (mm) a flank piece reaches: the tangency plus the outward margin."""
    return -d.tangency_offset + 2.0 * _MARGIN * d.diameter


def gash_top(d: ToolDesign) -> float:
    """z (mm) where the core, r0·r(z)/R_K, reaches the end edge's outer end Rs.

    Above it a gash bounded at x' <= Rs would leave core standing outside it, over the gash:
    the end's gash stops there (``inf`` when the core stays inside Rs on the torus).
    """
    rs, r = d.fillet_center_radius, d.corner_radius
    reach = rs * d.reference_radius / d.core_radius - rs  # r(z) - Rs at that height
    if reach >= r * math.cos(d.taper_rad):
        return math.inf
    return -math.sqrt(r * r - reach * reach)


def corner_cuts(d: ToolDesign, end_cuts: list[end_geometry.Cut]) -> list[end_geometry.Cut]:
    """A corner-radius tool's cuts: ``end_cuts`` bounded (module docstring), then the flank.

    The end's land and clearance end at x' <= x_A, its gash at `gash_top`; the corner's
    flank pieces start at A.
    """
    x_a = d.fillet_center_radius
    top = gash_top(d)
    thetas = edges.tooth_angles(d)
    out = []
    for cut in end_cuts:
        theta = float(thetas[cut.tooth])
        extra = []
        if cut.kind in ("land", "clearance"):  # x' <= x_A: the corner's pieces go on
            extra.append((np.array([math.cos(theta), math.sin(theta), 0.0]), x_a))
        if cut.kind == "gash" and math.isfinite(top):
            extra.append((np.array([0.0, 0.0, 1.0]), top))
        if extra:
            cut = end_geometry.Cut(
                cut.kind,
                cut.tooth,
                np.vstack([cut.normals, [n for n, _ in extra]]),
                np.concatenate([cut.offsets, [b for _, b in extra]]),
            )
        out.append(cut)
    return out + flank_cuts(d, -math.pi / 2)
