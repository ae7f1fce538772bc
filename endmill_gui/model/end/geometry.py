"""The end of the tool: end cutting edges, their flank faces, the gash and the centre.

Every end feature is what a grinding wheel removes, a `Cut`: a bounded convex polyhedron
given as the planes a·p <= b (tool frame, mm) it lies inside. The mesh (`solid`), the
sections (`clipped_section`) and the B-rep export all apply the same `cuts(d)`.

Per tooth k at the tooth angle θ_k (`edges.curves.tooth_angles`) a radial frame: u toward the
tooth tip A at the end of the tool, v the cutting direction (the rake face's side:
clockwise seen from +z for a right-hand tool), x' = p·u, y' = p·v. With x_A = |A| (Rs),
z0 = -R the end of the tool and δ the dish angle, the end cutting edge is "on centre": the
line y' = 0, z = z_e(x') = z0 + (x_A - x')·tan δ, from A to the axis (centre-cutting teeth)
or to the centre-gap radius; near A, where the side rake face (radial rake α1) leans
behind that line, the edge follows the rake face (`end.cutting_edges`). The wedges "behind" and
"ahead" are bounded by the radial mid-gap planes at ±π/n from θ_k, moved `OVERLAP` · D past
them so that the cuts of neighbouring teeth overlap (not for OpenCascade). Cuts of tooth k:

- ``land``: below the primary relief plane z = z_e(x') - y'·tan β1, behind the edge
  (-π/n <= angle <= 0 from the tooth, toward the mid-gap); bounded ahead by the gash face
  (not the edge's plane y' = 0), so that below the edge, outside the core, no wedge of
  material hangs between the two; for a negative gash rake, whose face leans back behind
  the edge below it, by y' = 0 (the gash takes what lies ahead of its face there; bounded
  by the face, the land left a sliver below the edge in the column about the axis, where
  no gash enters, on every tooth, the slivers meeting on the axis);
- ``clearance``: below the secondary plane z = z_e + b1·tan β1 + (-y' - b1)·tan β2 there,
  so the land is b1 wide, measured square to the edge;
- ``gash``: ahead of the gash face y' = -(z - z_e)·tan γ (axial rake γ), behind the mid-gap
  plane at π/n ahead, below z0 + h_g and below the floor z = z0 + h_g - (r0 - x')/tan φ
  (φ from the axis, r0 the core radius at the end), not beyond x' = x_A and not within
  the column x' < W about the axis (`end.sizes.web_stop`): the gash wheel enters from the flute,
  reaching h_g up it at the core, and its floor runs down toward the centre. A
  centre-cutting (long) tooth's gash reaches its own depth h_gL (`end.sizes.EndSizes.gash_of`): with
  2 of 4 long teeth gashed deeper the end is two-fold;
- ``front``: ahead of the edge within the core radius below the plane
  z = z_e(x') + y'·tan β2, so that nothing ahead of the edge stands below it where the gash
  floor has run out;
- ``centre``: for the teeth that do not cut to the centre, behind the edge within the
  centre-gap radius (8 chords of the circle from the edge's end to the mid-gap plane, so
  that no side ends a fraction of a side from the edge) up to the gash depth, and not within the
  column's half-width W >= w of the axis (x' >= W): a centre hole there, so that only the
  centre-cutting teeth reach the axis. The web keeps the material at the centre one
  piece: centre cuts ending on the axis would leave the teeth's material meeting itself
  along the axis (two opposite holes of a 2-of-4 end: a line on four faces, which no
  solid can have); with them and the gashes stopped at x' = W the centre-cutting teeth are
  joined by a column about the axis, as on a ground tool. W is the web w where the gash
  floors meet the axis below the end edges, wider where they meet it above them
  (`end.sizes.web_stop`: the gash face leans back from the edge as it rises). With no
  centre-cutting tooth there is one centre hole for all (`centre_hole`): the whole
  centre-gap polygon up to the gash depth, since per-tooth holes would meet on the axis.
  The teeth that do not cut to the centre stop at least `MIN_GAP` · D short of it
  (`check`). The column's walls are about W² in area: w = `end.sizes.WEB` · D keeps them above
  1e-3 mm² on the presets.

Every cut is also bounded by the tip zone's box (`zone_top`). A ball end, and a corner-radius
end with a large corner (R > `MAX_CORNER` · D), has no end teeth (`has_end`): the corner is
the end, and its cuts are `end.ball`'s (a ground centre, and the corner's flank pieces of
`end.corner`), so that the tip is not a singular point.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..design.keyed import cached_on
from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..edges import envelope
from ..errors import DesignError
from . import slices as cut_slices
from .sizes import MIN_GAP, deepest_gash, sizes

KINDS = ("land", "clearance", "gash", "front", "centre")
_CENTRE_SIDES = 16  # sides of the polygon that stands for the centre-gap circle
_MARGIN = 0.05  # box margin, a fraction of D
# the cuts of neighbouring teeth overlap by this fraction of D across their common mid-gap
# plane: in a mesh boolean, cuts that only touched there (their planes a rounding error
# apart) would leave a wall of zero thickness standing between them. OpenCascade's exact
# booleans want the opposite: the same plane exactly (`cuts(d, overlap=0.0)`), since slabs
# of overlap that thin break them.
OVERLAP = 1e-6
MAX_CORNER = 0.1  # R / D above which the corner is the end: no end teeth (`end.ball`)


@dataclass(frozen=True)
class Cut:
    """A convex volume a grinding wheel removes: the points p with ``normals @ p <= offsets``.

    Attributes
    ----------
    kind : str
        One of `KINDS`.
    tooth : int
        The tooth it belongs to.
    normals : (P, 3) ndarray of float
        Outward unit normals of its planes.
    offsets : (P,) ndarray of float
        Plane offsets (mm).
    """

    kind: str
    tooth: int
    normals: np.ndarray
    offsets: np.ndarray

    def contains(self, points: np.ndarray, tol: float = 0.0) -> np.ndarray:
        """Whether each point (N, 3) lies inside the cut (within ``tol`` mm)."""
        return (np.asarray(points) @ self.normals.T <= self.offsets + tol).all(axis=1)

    def slice_at(self, z: float) -> np.ndarray | None:
        """The cut's section at height ``z``: a convex polygon (M, 2), counter-clockwise.

        ``None`` when the plane z misses the cut (or only touches it). `end.slices` slices
        many cuts at many heights at once.
        """
        s = cut_slices.slices(cut_slices.polyhedra([self.normals], [self.offsets]), [z])
        return s.points if len(s.level) else None


def cutting_side(d: ToolDesign) -> float:
    """+1 when the rake faces look counter-clockwise (seen from +z, left hand), else -1."""
    return 1.0 if d.hand == "left" else -1.0


def centre_cutting(d: ToolDesign) -> np.ndarray:
    """Whether each tooth's end edge runs to the axis: ``centre_teeth`` evenly spaced teeth."""
    k = np.arange(d.flutes)
    return (k * d.centre_teeth) % d.flutes < d.centre_teeth


def zone_top(d: ToolDesign) -> float:
    """Top of the tip zone (mm): no cut reaches above it."""
    e = sizes(d)
    rise = e.outer * e.dish + e.land * e.relief + d.top_radius * 2.0 * e.clearance
    top = e.z0 + max(deepest_gash(d), rise) + _MARGIN * d.diameter
    if not has_end(d):  # the ball's (or large corner's) flank pieces
        from .corner import flank_top

        top = max(top, flank_top(d))
    return top


def _box(d: ToolDesign) -> tuple[np.ndarray, np.ndarray]:
    """Planes of the tip zone's box, outside the tool's radius and below its end."""
    r = max(d.top_radius, d.reference_radius) * (1.0 + _MARGIN) + _MARGIN * d.diameter
    bottom = d.tip_z - _MARGIN * d.diameter
    normals = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
    return normals, np.array([r, r, r, r, zone_top(d), -bottom])


@dataclass(frozen=True)
class _Frame:
    """A tooth's frame: x' = p·u, y' = p·v (module docstring)."""

    u: np.ndarray
    v: np.ndarray

    def plane(self, cu: float, cv: float, cz: float, b: float) -> tuple[np.ndarray, float]:
        """The half-space cu·x' + cv·y' + cz·z <= b as a unit normal and offset."""
        n = cu * self.u + cv * self.v + np.array([0.0, 0.0, cz])
        length = float(np.linalg.norm(n))
        return n / length, b / length


def edge_frame(d: ToolDesign, theta: float) -> tuple[_Frame, float]:
    """The radial frame of the tooth at ``theta`` and x_A = |A| (mm), the edge's outer end."""
    u = np.array([math.cos(theta), math.sin(theta), 0.0])
    v = cutting_side(d) * np.array([-math.sin(theta), math.cos(theta), 0.0])
    return _Frame(u, v), float(envelope.radius(d, d.tip_z))


def _behind(d: ToolDesign, f: _Frame, overlap: float) -> list:
    """The wedge from the edge's plane (y' <= 0) back to the mid-gap plane at π/n."""
    c, s = math.cos(math.pi / d.flutes), math.sin(math.pi / d.flutes)
    return [f.plane(0.0, 1.0, 0.0, 0.0), f.plane(-s, -c, 0.0, overlap * d.diameter)]


def tooth_cuts(
    d: ToolDesign, k: int, theta: float, to_centre: bool, overlap: float = OVERLAP
) -> list[Cut]:
    """The cuts of tooth ``k`` at tooth angle ``theta`` (module docstring).

    ``overlap``: how far (a fraction of D) they reach past the mid-gap planes (`OVERLAP`).
    """
    e = sizes(d)
    f, x_a = edge_frame(d, theta)
    edge_height = e.z0 + x_a * e.dish  # z_e(x') = edge_height - x'·tan δ
    behind = _behind(d, f, overlap)
    c, s = math.cos(math.pi / d.flutes), math.sin(math.pi / d.flutes)
    ahead = f.plane(-s, c, 0.0, overlap * d.diameter)  # behind the mid-gap plane at π/n ahead
    core = d.core_radius * envelope.radius(d, d.tip_z) / d.reference_radius
    gash = e.gash_of(to_centre)
    lean = max(e.rake, 0.0)  # the land's front: the gash face, or y' = 0 for a negative rake
    planes = {
        "land": [  # behind the gash face (ahead of the edge below it: no wedge hangs there)
            f.plane(e.dish, e.relief, 1.0, edge_height),
            f.plane(-lean * e.dish, 1.0, lean, lean * edge_height + overlap * d.diameter),
            behind[1],
        ],
        "clearance": [
            f.plane(e.dish, e.clearance, 1.0, edge_height + e.land * (e.relief - e.clearance)),
            *behind,
        ],
        "gash": [  # ahead of the face: -y' - tanγ·(z - z_e(x')) <= 0
            f.plane(-e.rake * e.dish, -1.0, -e.rake, -e.rake * edge_height),
            f.plane(-e.gash_slope, 0.0, 1.0, e.z0 + gash - core * e.gash_slope),
            f.plane(0.0, 0.0, 1.0, e.z0 + gash),
            f.plane(1.0, 0.0, 0.0, x_a),  # not beyond the edge's outer end
            f.plane(-1.0, 0.0, 0.0, -e.stop),  # x' >= W: the column stays (`web_stop`)
            ahead,
        ],
        "front": [  # nothing ahead of the edge below it: z <= z_e(x') + y'·tan β2
            f.plane(e.dish, -e.clearance, 1.0, edge_height),
            f.plane(0.0, -1.0, 0.0, 0.0),
            f.plane(1.0, 0.0, 0.0, core),  # within the core, where the flute is not
            ahead,
        ],
    }
    if not to_centre and e.gap > 0.0 and d.centre_teeth > 0:
        # chords of the centre-gap circle from the edge's end (x' = r_gap, y' = 0) back to
        # the mid-gap plane: no side meets the edge's plane a fraction of a side from its end
        corners = np.linspace(0.0, math.pi / d.flutes, _CENTRE_SIDES // 2 + 1)
        half = 0.5 * (corners[1] - corners[0])
        sides = [
            f.plane(math.cos(a), -math.sin(a), 0.0, e.gap * math.cos(half))
            for a in corners[:-1] + half
        ]
        top = e.z0 + e.gash_depth
        web = f.plane(-1.0, 0.0, 0.0, -e.stop)  # x' >= W: the web stays (module docstring)
        planes["centre"] = [*sides, web, f.plane(0.0, 0.0, 1.0, top), *behind]
    box_n, box_b = _box(d)
    out = []
    for kind, pl in planes.items():
        normals = np.vstack([np.array([n for n, _ in pl]), box_n])
        offsets = np.concatenate([[b for _, b in pl], box_b])
        out.append(Cut(kind, k, normals, offsets))
    return out


def centre_hole(d: ToolDesign) -> Cut:
    """The one centre hole of an end without a centre-cutting tooth (module docstring).

    The centre-gap polygon (16 sides about the circle of radius r_gap) up to the gash depth;
    it is counted as tooth 0's.
    """
    e = sizes(d)
    a = np.linspace(0.0, 2.0 * math.pi, _CENTRE_SIDES, endpoint=False)
    sides = np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])
    box_n, box_b = _box(d)
    normals = np.vstack([sides, [[0.0, 0.0, 1.0]], box_n])
    offsets = np.concatenate([np.full(len(a), e.gap), [e.z0 + e.gash_depth], box_b])
    return Cut("centre", 0, normals, offsets)


def has_end(d: ToolDesign) -> bool:
    """Whether the tool has end teeth: not a ball, and R <= `MAX_CORNER` · D.

    The others' ends are a ground centre and flank (`end.ball`).
    """
    return not d.is_ball and d.corner_radius <= MAX_CORNER * d.diameter


def cuts(d: ToolDesign, overlap: float = OVERLAP) -> list[Cut]:
    """All cut volumes of the end (module docstring); without `has_end`, `end.ball.cuts`.

    ``overlap``: how far (a fraction of D) neighbouring teeth's cuts reach past their common
    mid-gap plane: `OVERLAP` for the mesh and the sections, 0 for OpenCascade (`OVERLAP`).
    """
    return list(_cuts(d, overlap))


def planes_key(d: ToolDesign) -> tuple:
    """`end.slices.planes_key` of `cuts`: what their slices and solids depend on, hashable."""
    c = cuts(d)
    return cut_slices.planes_key([cut.normals for cut in c], [cut.offsets for cut in c])


# every field the cuts of an end with end teeth (`has_end`) read: the end's own, the sizes
# (the edge's outer end, the corner, the core) and the tip zone's box (`zone_top`, `_box`:
# the radius at the end of the flutes)
END_CUT_FIELDS = (
    "diameter", "corner_radius", "taper_angle", "flute_length", "flutes", "hand", "core_ratio",
    "dish_angle", "end_relief_angle", "end_clearance_angle", "end_land_ratio",
    "centre_gap_ratio", "centre_teeth", "gash_depth_ratio", "long_gash_depth_ratio",
    "gash_angle", "gash_rake_angle",
)  # fmt: skip


def _cuts(d: ToolDesign, overlap: float) -> tuple[Cut, ...]:
    """`cuts`, read-only, built once per set of the fields they read.

    An end with end teeth reads `END_CUT_FIELDS` only (a drag of the helix or the flute
    reuses them); a ball's or large corner's follows the cutting edge: once per design.
    """
    return _end_cuts(d, overlap) if has_end(d) else _corner_cuts(d, overlap)


@cached_on(END_CUT_FIELDS, maxsize=32)
def _end_cuts(d: ToolDesign, overlap: float) -> tuple[Cut, ...]:
    """The cuts of an end with end teeth (`has_end`), read-only."""
    centre = centre_cutting(d)
    out = tuple(
        cut
        for k, theta in enumerate(edges.tooth_angles(d))
        for cut in tooth_cuts(d, k, float(theta), bool(centre[k]), overlap)
    )
    if not centre.any() and sizes(d).gap > 0.0:
        out += (centre_hole(d),)
    return _read_only(out)


@functools.lru_cache(maxsize=32)
def _corner_cuts(d: ToolDesign, overlap: float) -> tuple[Cut, ...]:
    """The cuts of an end without end teeth (`end.ball.cuts`), read-only."""
    from .ball import cuts as ball_cuts

    return _read_only(tuple(ball_cuts(d, overlap)))


def _read_only(cuts: tuple[Cut, ...]) -> tuple[Cut, ...]:
    """``cuts`` with their arrays made read-only (they are shared by a cache)."""
    for cut in cuts:
        cut.normals.setflags(write=False)
        cut.offsets.setflags(write=False)
    return cuts


def check(d: ToolDesign) -> None:
    """The end geometry's buildability; raises `DesignError` naming the fields to change."""
    e = sizes(d)
    if d.end_clearance_angle < d.end_relief_angle:
        raise DesignError(
            f"end_clearance_angle (β2) = {d.end_clearance_angle:g}° is below end_relief_angle "
            f"(β1) = {d.end_relief_angle:g}°: the secondary clearance must fall away at least "
            "as steeply as the land",
            ("end_clearance_angle", "end_relief_angle"),
        )
    if not has_end(d):
        return
    half_pitch = 0.5 * e.outer * math.sin(math.pi / d.flutes)
    if e.land >= half_pitch:
        raise DesignError(
            f"end_land_ratio: the end land ({e.land:.3f} mm) is wider than the tooth behind "
            f"the middle of the end edge ({half_pitch:.3f} mm); make it narrower",
            ("end_land_ratio", "flutes", "diameter", "corner_radius"),
        )
    if centre_cutting(d).sum() < d.flutes and e.gap < MIN_GAP * d.diameter:
        raise DesignError(
            f"centre_gap_ratio: the {d.flutes - centre_cutting(d).sum()} teeth that do not cut "
            f"to the centre must stop short of it; a centre gap of "
            f"{e.gap:.3f} mm is below {MIN_GAP * d.diameter:.3f} mm ({MIN_GAP:g} × D)",
            ("centre_gap_ratio", "centre_teeth"),
        )
    if e.gap >= 0.5 * e.outer:
        raise DesignError(
            f"centre_gap_ratio: the centre gap ({e.gap:.3f} mm) must stay below half the end "
            f"edge's outer radius ({e.outer:.3f} mm)",
            ("centre_gap_ratio", "corner_radius"),
        )
    fluted = d.flute_end - d.tip_z
    depths = {"gash_depth_ratio": ("the gash", e.gash_depth)}
    if d.centre_teeth > 0:
        depths["long_gash_depth_ratio"] = ("the long teeth's gash", e.long_gash_depth)
    for name, (what, depth) in depths.items():
        if depth >= fluted:
            raise DesignError(
                f"{name}: {what} ({depth:.3f} mm) reaches above the flutes ({fluted:.3f} mm "
                "long); make it shallower",
                (name, "flute_length"),
            )
