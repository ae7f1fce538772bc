"""The ball's end: its S-shaped edges, the ground centre (chisel and web) and its clearance.

(A corner-radius end with R > `end.geometry.MAX_CORNER`·D is ground the same way, its centre
the end's flat of radius Rs at z = -R, with neither dish nor gash.)

A ball's fluted body is the section scaled by r(z)/R_K down to the tip, so its teeth, flutes
and core all shrink into the single point (0, 0, -R), and its edges H(z) (`edges`) run over
the ball into that point; two opposite ones, seen from the end, form the S the ball is known
for (ψ grows from 0 at the tip, so each edge bends away from the straight line through the
centre the other way). A ball cannot be ground that way: the flutes cannot reach the axis
and the flanks of a ball have no relief at the tip (the swept land falls away radially,
which near the tip is along the ball's surface). Its cuts (`cuts`):

- the centre: the ball is ground within the centre radius r_c = ``ball_centre_ratio``·D/2,
  where the edges reach the height z_c = -√(R² - r_c²) (`centre_z`). Every tooth's edge
  runs on from its point A_c at z_c straight to the axis (y' = 0, z = z_c in the frame of
  the tooth turned to A_c: x' toward A_c, y' the cutting direction); behind it the end land
  (z <= z_c - y'·tan β1) and the end clearance (through the land's back line at b1, at β2)
  are cut away (planes holding the chisel's line and the first flank piece's land and
  clearance lines, `end.corner.station`, so that the ball's flank goes on from them), ahead
  of it everything below z_c + y'·tan β2 and below the land's back height z_c + b1·tan β1
  (the chisel's other face, as the ``front`` cut of a flat end), each within the tooth's
  wedge (to the mid-gap planes at π/n) and within the meridian plane through A_c. So the
  tip is no longer a point: the edges meet on the axis along a straight chisel of length
  2·r_c (two teeth), and the web, the core between the flutes there, is 2·r0·r_c/R_K thick
  (`web_thickness`). The ball stands r_c²/(2R) off the ideal sphere at the centre;
- the ball's clearance: `end.corner.flank_cuts` from A_c up to the ball/cone tangency, the
  end's relief, clearance and land width blending into the side's.

The end edges (`end_edges`) are the chisel halves, from A_c (where they meet the ball's
side edges) to the axis; where the line y' = 0 lies ahead of the rake face just inside A_c
they follow the rake face, as a flat end's do (`end.cutting_edges.end_edges`).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..design.tool import ToolDesign
from ..edges import curves as edges
from . import corner as corner_end
from . import cutting_edges
from . import geometry as end_geometry
from . import sizes as end_sizes

_MARGIN = 0.05  # reach below the tip, a fraction of D


def centre_radius(d: ToolDesign) -> float:
    """r_c (mm): radius of the ground centre, ``ball_centre_ratio``·D/2 (a corner's: Rs)."""
    if not d.is_ball:
        return d.fillet_center_radius
    return 0.5 * d.ball_centre_ratio * d.diameter


def centre_z(d: ToolDesign) -> float:
    """z_c (mm): height of the chisel, where the envelope's radius is r_c (a corner's: -R)."""
    reach, r = centre_radius(d) - d.fillet_center_radius, d.corner_radius
    return -math.sqrt((r - reach) * (r + reach))


def lowest_z(d: ToolDesign) -> float:
    """z (mm) of the ground tool's lowest material: z_c on a ball, else the tip -R.

    Below it the sections are empty (a ball's ground centre stands r_c²/(2R) off its tip).
    """
    return centre_z(d) if d.is_ball else d.tip_z


def flank_start(d: ToolDesign) -> float:
    """η_c (rad): the meridian angle of A_c, where the flank pieces start (z_c = R·sin η_c)."""
    return math.asin(centre_z(d) / d.corner_radius)


def flank_pieces(d: ToolDesign) -> int:
    """How many flank pieces each tooth has (`end.corner.meridian_angles`)."""
    return len(corner_end.meridian_angles(d, flank_start(d))) - 1


def web_thickness(d: ToolDesign) -> float:
    """Core diameter between the flutes at the chisel, 2·r0·r_c/R_K (mm)."""
    return 2.0 * d.core_radius * centre_radius(d) / d.reference_radius


def _centre_point(d: ToolDesign) -> np.ndarray:
    """A_c: tooth 0's edge point at z_c (mm)."""
    return edges.edge_points(d, [centre_z(d)])[0]


def _frame(d: ToolDesign, angle: float) -> tuple[np.ndarray, np.ndarray]:
    """u toward A_c and the cutting direction v, for a tooth turned to ``angle``."""
    u = np.array([math.cos(angle), math.sin(angle), 0.0])
    v = end_geometry.cutting_side(d) * np.array([-math.sin(angle), math.cos(angle), 0.0])
    return u, v


@functools.lru_cache(maxsize=16)
def _tooth_cuts(d: ToolDesign, overlap: float) -> tuple:
    """(kind, normals, offsets) of tooth 0's centre cuts (module docstring)."""
    e = end_sizes.sizes(d)
    a_c = _centre_point(d)
    angle = math.atan2(a_c[1], a_c[0])
    z_c = float(a_c[2])
    u, v = _frame(d, angle)
    up = np.array([0.0, 0.0, 1.0])
    first = corner_end.station(d, flank_start(d), 0.0)
    meridian = first.m
    c, s = math.cos(math.pi / d.flutes), math.sin(math.pi / d.flutes)
    bound = [
        (meridian, float(meridian @ a_c)),  # the flank pieces go on beyond it
        (-up, -(d.tip_z - _MARGIN * d.diameter)),
    ]
    # the wedges reach ``overlap``·D past their neighbours' planes (`end.geometry.OVERLAP`)
    over = overlap * d.diameter
    behind = [(v, over), (-s * u - c * v, over)]
    ahead = [(-v, over), (-s * u + c * v, over)]

    def plane(normal: np.ndarray, offset: float) -> tuple[np.ndarray, float]:
        length = float(np.linalg.norm(normal))
        return normal / length, offset / length

    def holding(direction: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, float]:
        """The plane through ``point`` holding u and ``direction``, cut side down."""
        n = np.cross(u, direction)
        n = n if n[2] < 0 else -n
        return plane(-n, float(-n @ point))

    planes = {  # the first flank piece's land and clearance go on from the same lines
        "land": [holding(first.land, a_c), *behind],
        "clearance": [holding(first.clear, first.q), *behind],
        "front": [  # the chisel's face ahead, as shallow as its land's back
            plane(-e.clearance * v + up, z_c),
            (up, z_c + e.land * e.relief),
            *ahead,
        ],
    }
    return tuple((kind, *corner_end.bounded(d, pl + bound)) for kind, pl in planes.items())


def cuts(d: ToolDesign, overlap: float) -> list[end_geometry.Cut]:
    """The ball's cut volumes: the centre's per tooth, then the flank pieces (docstring).

    ``overlap``: as in `end.geometry.cuts`.
    """
    out = []
    for k, theta in enumerate(edges.tooth_angles(d)):
        c, s = math.cos(theta), math.sin(theta)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        for kind, normals, offsets in _tooth_cuts(d, overlap):
            out.append(end_geometry.Cut(kind, k, normals @ turn.T, offsets))
    return out + corner_end.flank_cuts(d, flank_start(d), overlap)


def end_edges(d: ToolDesign, n_points: int = 40) -> list[np.ndarray]:
    """The chisel halves, one (n_points, 3) array per tooth (mm), from A_c to the axis."""
    e = end_sizes.sizes(d)
    a_c = _centre_point(d)
    u, v = _frame(d, math.atan2(a_c[1], a_c[0]))
    r_c = centre_radius(d)
    x = np.linspace(r_c, 0.0, n_points)
    pts = x[:, None] * u[None, :]
    pts[:, 2] = a_c[2]
    pts[0] = a_c
    reach = np.maximum(e.land, x * math.sin(math.pi / d.flutes))
    pts[1:] = cutting_edges.onto_body(d, pts[1:], v, reach[1:])
    return [edges.turned(pts, float(theta)) for theta in edges.tooth_angles(d)]
