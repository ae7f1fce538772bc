"""St Venant torsion of the tool's sections: J and the largest shear stress per unit torque.

The torsion constant of a non-circular section needs the warping function, a Poisson problem
on the section: `sectionproperties` solves it by finite elements (`torsion`, seconds a
section). Every section of a design is one of a few shapes scaled, so the finite elements run
once per shape and are cached on its polygon (any design of the same shape finds them):

- fluted part: the reference section scaled by S(z) = r(z)/R_K, so J = J_ref·S⁴ and
  τ/T = (τ/T)_ref/S³ (`reference_torsion`);
- neck: the section at z is the neck shape of disk radius c(z) (`section.neck.disk_rings`) scaled to
  the outer radius r_o(z). The shapes at the flute depth fractions `NECK_DEPTHS` are solved
  (`neck_torsion`); between them, and the fluted section (g = 1) and the circle (g = 0), J/Ip
  and the torsional modulus W/r_o³ (W = T/τ_max) are interpolated linearly in √g (a shallow
  groove weakens the circle like √g), and J = (J/Ip)·Ip(z), W = (W/r_o³)·r_o(z)³ (`along_z`);
- shank: the circle, J = π r⁴/2 and τ/T = 2/(π r³).

Where the flute meets the neck's disk the section has a re-entrant corner (235–250° inside):
there the elastic shear stress of a sharp corner is infinite and a finite-element peak only
grows as the mesh is refined. The neck's finite elements round those corners to the fillet
`WHEEL_EDGE_RADIUS` (the grinding wheel's edge radius, which the design does not give), so
J and the peak converge; the fillet adds about 0.1 % to J.

The unit shapes' solutions are kept on disk as well (`kept`): a shape solved by any process
before is not solved again.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..model import inertia
from ..model.design.tool import ToolDesign
from ..model.section import cut as section
from ..model.section import flute, neck
from . import kept

POLYGON_TOLERANCE = 3e-3  # mm at R_K = 1: the section polygon handed to the FE mesher
MESH_CELLS = 50  # largest triangle = area / MESH_CELLS
NECK_DEPTHS = (0.15, 0.4, 0.65, 0.8, 0.9, 0.97)  # flute depth fractions g solved in the neck
WHEEL_EDGE_RADIUS = 0.025  # at an outer radius of 1: the fillet of the neck's corners
FILLET_SEGMENTS = 8  # segments of a fillet's quarter circle
REENTRANT_TURN = math.radians(10.0)  # corners turning back by more are filleted


class Torsion(NamedTuple):
    """Torsion properties of one section.

    Attributes
    ----------
    j : float
        Torsion constant J (mm⁴).
    shear_per_torque : float
        τ_max / T (1/mm³).
    peak : tuple of float
        Where τ_max sits (x, y) in the section's own frame (mm).
    """

    j: float
    shear_per_torque: float
    peak: tuple[float, float] = (math.nan, math.nan)


def torsion(polygon, cells: int = MESH_CELLS) -> Torsion:
    """J, the largest shear stress per unit torque and its place (sectionproperties FE).

    Parameters
    ----------
    polygon : (M, 2) array_like or shapely.Polygon
        Vertices in mm, counter-clockwise, not closed; or the polygon itself.
    cells : int
        Largest triangle = area / ``cells`` (the boundary's own segments refine further).
    """
    from sectionproperties.analysis.section import Section
    from sectionproperties.pre.geometry import Geometry
    from shapely import Polygon

    shape = polygon if isinstance(polygon, Polygon) else Polygon(np.asarray(polygon, float))
    geometry = Geometry(shape)
    geometry.create_mesh(mesh_sizes=[shape.area / cells])
    sec = Section(geometry)
    sec.calculate_geometric_properties()
    sec.calculate_warping_properties()
    stress = np.abs(sec.calculate_stress(mzz=1.0).get_stress()[0]["sig_zxy_mzz"])
    peak = int(np.argmax(stress))
    x, y = sec.mesh["vertices"][peak]
    return Torsion(float(sec.get_j()), float(stress[peak]), (float(x), float(y)))


def filleted(polygon, radius: float, segments: int = FILLET_SEGMENTS):
    """The polygon (M, 2) with its re-entrant corners rounded to fillets of ``radius`` (mm).

    A morphological closing (grown by ``radius``, shrunk back) fills each corner that turns
    back by more than `REENTRANT_TURN` with a fillet tangent to both sides; it is taken
    near those corners only, so the rest of the boundary keeps its vertices. Vertices closer
    than a quarter of a fillet segment to the previous one are dropped (they would only
    force needless tiny triangles). Returns a shapely Polygon.
    """
    import shapely
    from shapely import Polygon

    poly = np.asarray(polygon, dtype=float)
    before = poly - np.roll(poly, 1, axis=0)
    after = np.roll(poly, -1, axis=0) - poly
    turn = np.arctan2(
        before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0], (before * after).sum(axis=1)
    )
    corners = poly[turn < -REENTRANT_TURN]
    shape = Polygon(poly)
    if not len(corners):
        return shape
    closing = shape.buffer(radius, quad_segs=segments).buffer(-radius, quad_segs=segments)
    near = shapely.union_all(
        shapely.buffer(shapely.points(corners), 3 * radius, quad_segs=segments)
    )
    rounded = shape.union(closing.intersection(near))
    ring = np.asarray(rounded.exterior.coords)[:-1]
    gap = 0.25 * radius * (math.pi / 2) / segments
    keep = [0]
    for i in range(1, len(ring)):
        if np.hypot(*(ring[i] - ring[keep[-1]])) > gap:
            keep.append(i)
    if np.hypot(*(ring[keep[-1]] - ring[0])) <= gap:  # the closing edge
        keep.pop()
    return Polygon(ring[keep])


@functools.cache
def _solver() -> str:
    """The solver's identity: this module's source and the version of sectionproperties (`kept`)."""
    return kept.identity(Path(__file__), metadata.version("sectionproperties"))


def _kept(kind: bytes, key: bytes, solve: Callable[[], Torsion]) -> Torsion:
    """``solve()`` of a unit shape (``kind``, its polygon's bytes ``key``), kept on disk."""

    def flat() -> list[float]:
        t = solve()
        return [t.j, t.shear_per_torque, *t.peak]

    j, shear, x, y = kept.solution(kind + key, _solver(), flat)
    return Torsion(j, shear, (x, y))


def _unit(key: bytes, count: int) -> np.ndarray:
    return np.frombuffer(key, dtype=float).reshape(count, 2)


@functools.lru_cache(maxsize=32)
def _unit_torsion(key: bytes, count: int) -> Torsion:
    return _kept(b"section", key, lambda: torsion(_unit(key, count)))


@functools.lru_cache(maxsize=64)
def _unit_neck_torsion(key: bytes, count: int) -> Torsion:
    return _kept(b"neck", key, lambda: torsion(filleted(_unit(key, count), WHEEL_EDGE_RADIUS)))


def reference_torsion(d: ToolDesign) -> Torsion:
    """`torsion` of the reference section at R_K; computed once per section shape."""
    rk = d.reference_radius
    # the finite elements' seeds on the straight faces as at the model's own tolerance
    unit = flute.reference_polygon(d, POLYGON_TOLERANCE * rk, rk / flute.FACE_EDGES) / rk
    t = _unit_torsion(np.ascontiguousarray(unit).tobytes(), len(unit))
    return Torsion(t.j * rk**4, t.shear_per_torque / rk**3, (t.peak[0] * rk, t.peak[1] * rk))


def neck_polygons(d: ToolDesign, depths=NECK_DEPTHS) -> np.ndarray:
    """The neck shapes at flute depth fractions ``depths`` (K,), outer radius 1: (K, M, 2).

    Unturned (`section.neck.disk_rings`, disk radius c = 1 − (1 − r0/R_K)·g); the section at a
    height z of depth fraction g is this shape scaled by the outer radius and turned by ψ.
    """
    g = np.asarray(depths, dtype=float)
    c = 1.0 - (1.0 - d.core_radius / d.reference_radius) * g
    radius, angle, _ = neck.disk_rings(d, c, POLYGON_TOLERANCE * d.reference_radius)
    return np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)


class NeckTorsion(NamedTuple):
    """The neck's torsion at flute depth fractions g, from the circle (0) to the flutes (1).

    Attributes
    ----------
    g : (K + 2,) ndarray
        0, `NECK_DEPTHS` ascending, 1.
    j_ratio : (K + 2,) ndarray
        J / Ip of each shape (Ip its polar moment about the centroid).
    modulus : (K + 2,) ndarray
        Torsional modulus W = T/τ_max at an outer radius of 1 (W/r_o³).
    peak : (K + 2, 2) ndarray
        Where τ_max sits in each shape at an outer radius of 1 (NaN for the circle).
    """

    g: np.ndarray
    j_ratio: np.ndarray
    modulus: np.ndarray
    peak: np.ndarray


def _neck_shape(d: ToolDesign, depth: float) -> tuple[Torsion, float]:
    """`torsion` of the neck shape at depth fraction ``depth`` (cached) and its polar moment."""
    poly = neck_polygons(d, [depth])[0]
    t = _unit_neck_torsion(np.ascontiguousarray(poly).tobytes(), len(poly))
    p = section.properties(poly)
    return t, p.ix + p.iy - p.area * (p.cx**2 + p.cy**2)


def neck_torsion(d: ToolDesign) -> NeckTorsion:
    """`NeckTorsion` of ``d``: each neck shape solved once (cached on its polygon)."""
    ref = reference_torsion(d)
    rk = d.reference_radius
    g, ratio, modulus, peak = [0.0], [1.0], [math.pi / 2], [(math.nan, math.nan)]
    for depth in sorted(NECK_DEPTHS):
        t, ip = _neck_shape(d, depth)
        g.append(float(depth))
        ratio.append(t.j / ip)
        modulus.append(1.0 / t.shear_per_torque)
        peak.append(t.peak)
    p = inertia.reference_properties(d)
    g.append(1.0)
    ratio.append(ref.j / (p.ix + p.iy - p.area * (p.cx**2 + p.cy**2)))
    modulus.append(1.0 / (ref.shear_per_torque * rk**3))
    peak.append((ref.peak[0] / rk, ref.peak[1] / rk))
    return NeckTorsion(*(np.array(v, dtype=float) for v in (g, ratio, modulus, peak)))


def solve_sections(d: ToolDesign, stop: Callable[[], bool]) -> bool:
    """Solve (and cache) every finite-element section of ``d``, one at a time.

    ``stop()`` is asked before each (seconds apart for a new shape); ``False`` if it turned
    true: the sections solved so far stay cached, so a later call goes on from there.
    """
    if stop():
        return False
    reference_torsion(d)
    for depth in NECK_DEPTHS:
        if stop():
            return False
        _neck_shape(d, depth)
    return True


def along_z(d: ToolDesign, z, ref: Torsion | None = None) -> tuple[np.ndarray, np.ndarray]:
    """J (mm⁴) and τ_max/T (1/mm³) at heights ``z`` (mm) along the tool (module docstring)."""
    z = np.atleast_1d(np.asarray(z, dtype=float))
    ref = reference_torsion(d) if ref is None else ref
    rec = inertia.along_z(d, z)
    zone = rec.zone
    scale = neck.outer_radius(d, np.minimum(z, d.flute_end)) / d.reference_radius
    j = ref.j * scale**4
    modulus = scale**3 / ref.shear_per_torque
    in_neck = zone == inertia.NECK
    if in_neck.any():
        polar = (rec.ix + rec.iy) - rec.area * (rec.cx**2 + rec.cy**2)
        table = neck_torsion(d)
        g = neck.depth_fraction(d, z[in_neck])
        outer = neck.outer_radius(d, z[in_neck])
        root, nodes = np.sqrt(g), np.sqrt(table.g)
        j[in_neck] = polar[in_neck] * np.interp(root, nodes, table.j_ratio)
        modulus[in_neck] = outer**3 * np.interp(root, nodes, table.modulus)
    rs = d.shank_radius
    shank = zone == inertia.SHANK
    j[shank] = math.pi * rs**4 / 2
    modulus[shank] = math.pi * rs**3 / 2
    return j, 1.0 / modulus
