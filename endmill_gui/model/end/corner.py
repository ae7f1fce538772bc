"""The flank where the corner is the end (a ball, R > `end.geometry.MAX_CORNER`·D): pieces.

Where the corner is the end (`end.geometry.has_end` false), the swept body's flank has no
relief at the tip: its land falls away radially, which at the bottom of the corner is along
the envelope. Its flank is ground by a few convex pieces per tooth that follow the corner
(torus or ball) edge from the ground centre (`end.ball`) up to the torus/cone tangency, the
way a wheel follows the corner profile. Each piece i covers the corner edge between
meridian angles η_i and η_(i+1) (z = R·sin η):

- between the two meridian planes through the edge points P_i and P_(i+1) (normal: the
  meridian's tangent there), moved `end.geometry.OVERLAP`·D past them where two pieces
  meet (not at the ground centre, nor at the tangency), so that neighbouring pieces overlap
  and leave neither a gap nor, in a mesh boolean, a wall of zero thickness (OpenCascade's
  cuts, at overlap 0, share the plane exactly);
- behind the edge: beyond the plane through the chord P_i P_(i+1) that holds the
  envelope's normal n at the piece's middle M, and within the mid-gap plane π/n behind;
- ``land``: outside the relief plane that holds the chord and the direction
  b = -v - n·tan β (v the cutting direction at M: the plane falls away from the envelope
  behind the edge at β, measured in the cutting direction as the end relief is), moved
  outward until every sampled point of the corner edge lies on or inside it, so that the
  edge itself is never ground;
- ``clearance``: outside the plane that holds the chord's direction and b for the
  clearance angle, through the land plane's line a land width behind the edge;
- not farther out than the envelope at M plus a margin.

Along the corner the relief, clearance and land width blend linearly in η from the end's
(β1, β2, b1) at the start to the side's (α2, α3 and the land EF's length at that height) at
the tangency, where the pieces fall onto the swept side flank without a step. The pieces are
as few as the chord tolerance allows (`meridian_angles`): a chord's sag R·Δη²/8 is material
the flat piece leaves standing on the ideal flank, and it stays within the end land's own
drop b1·tan β1 (so that the land still falls away behind the edge), with at most
`MAX_PIECES` per tooth.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..edges import envelope
from . import geometry as end_geometry
from . import sizes as end_sizes

MAX_PIECES = 6  # pieces per tooth along the corner (each is 2 cuts: the mesh's cost)
_MARGIN = 0.05  # outward reach beyond the envelope, a fraction of D


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def meridian_angles(d: ToolDesign, start: float) -> np.ndarray:
    """Meridian angles η (rad) of the piece boundaries, from ``start`` to the tangency -α.

    Evenly spaced, as few as keep a chord's sag R·Δη²/8 within the end land's drop
    b1·tan β1 (module docstring), 2 to `MAX_PIECES`.
    """
    top = -d.taper_rad
    e = end_sizes.sizes(d)
    step = math.sqrt(8.0 * e.land * e.relief / d.corner_radius)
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
    e = end_sizes.sizes(d)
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


def _piece(
    d: ToolDesign, a: Station, b: Station, overlap: float, past: tuple[float, float] = (0.0, 0.0)
) -> list[tuple[str, list]]:
    """The planes of the cuts of tooth 0's piece between stations ``a`` and ``b``.

    ``past``: how far (mm) it reaches past the meridian planes through P_a and P_b, so that
    neighbouring pieces overlap (`_tooth0_planes`).

    The land is the plane through P_a, P_b holding the mean of their land directions, the
    clearance the plane through Q_a, Q_b holding the mean of their clearance directions
    (neighbouring pieces' clearances meet at Q on their common meridian plane; away from it
    they step by their directions' difference). One plane each, no slivers: a ruled
    clearance split into two triangles left slices too thin for shapely's overlay.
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
        (-s * radial - c * v, overlap * d.diameter),  # within the mid-gap plane behind
        _plane(-a.m, a.p - past[0] * a.m),  # between the meridian planes through P_a, P_b
        _plane(b.m, b.p + past[1] * b.m),
        _plane(normal, mid + _MARGIN * d.diameter * normal),
    ]
    n_land = _outward(_unit(np.cross(chord, 0.5 * (a.land + b.land))), normal)
    n_clear = _outward(_unit(np.cross(b.q - a.q, 0.5 * (a.clear + b.clear))), normal)
    return [
        ("land", [_plane(-n_land, a.p), *common]),
        ("clearance", [_plane(-n_clear, a.q), *common]),
    ]


def _eta_of(d: ToolDesign, z: float) -> float:
    """The torus's meridian angle η at height ``z`` (mm), z = R·sin η."""
    return math.asin(max(-1.0, min(1.0, z / d.corner_radius)))


@functools.lru_cache(maxsize=16)
def _tooth0_planes(d: ToolDesign, start: float, overlap: float) -> tuple:
    """(kind, normals, offsets) of tooth 0's flank pieces from meridian angle ``start``."""
    eta = meridian_angles(d, start)
    stations = [station(d, h, (h - eta[0]) / (eta[-1] - eta[0])) for h in eta]
    # neighbouring pieces overlap by ``overlap``·D across their common meridian plane (in a
    # mesh boolean, pieces that only touched there would leave a wall of zero thickness, as
    # across the mid-gap planes); the first keeps the ground centre's plane exactly, the
    # last the tangency's
    reach = overlap * d.diameter
    last = len(stations) - 2
    return tuple(
        (kind, *bounded(d, planes))
        for i, (a, b) in enumerate(zip(stations[:-1], stations[1:], strict=True))
        for kind, planes in _piece(d, a, b, overlap, (reach * (i > 0), reach * (i < last)))
    )


def bounded(d: ToolDesign, planes: list) -> tuple[np.ndarray, np.ndarray]:
    """Normals and offsets of ``planes`` ((normal, offset) pairs) and the tip zone's box.

    The box (`end.geometry`'s, up to `end.geometry.zone_top`) keeps every cut bounded, so
    that its corners are its polyhedron (a 2-flute tool's mid-gap plane bounds nothing
    behind the edge).
    """
    box_n, box_b = end_geometry._box(d)
    normals = np.vstack([np.array([n for n, _ in planes]), box_n])
    return normals, np.concatenate([[o for _, o in planes], box_b])


def flank_cuts(d: ToolDesign, start: float, overlap: float) -> list[end_geometry.Cut]:
    """The flank pieces of every tooth (module docstring) from meridian angle ``start``.

    ``overlap``: how far (a fraction of D) they reach past the mid-gap plane behind
    (`end.geometry.OVERLAP`).
    """
    out = []
    for k, theta in enumerate(edges.tooth_angles(d)):
        c, s = math.cos(theta), math.sin(theta)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        for kind, normals, offsets in _tooth0_planes(d, start, overlap):
            out.append(end_geometry.Cut(kind, k, normals @ turn.T, offsets))
    return out


def flank_top(d: ToolDesign) -> float:
    """Highest z (mm) a flank piece reaches: the tangency plus the outward margin."""
    return -d.tangency_offset + 2.0 * _MARGIN * d.diameter
