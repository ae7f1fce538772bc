"""The cross-section actually cut at any height z of the tool (thesis ch. 4.4-4.5).

Three zones along z (all in mm, tool frame):

- fluted part, -R <= z <= L - Ls: the reference section scaled by S(z) = r(z)/R_K and turned
  by ψ(z) (thesis eq. 4.27-4.28 and 4.37);
- neck, L - Ls < z < L - Ls + run-out: the grinding wheel lifts out of the flute; the section
  is the fluted section united with a disk that grows from the core to the outer circle
  (`neck`, which also proves it simple); ψ keeps turning at the end-of-flute rate;
- shank: the circle of the shank radius.

Every section of one design has the same vertices in the same order (the mesh sweeps them).
A similar copy of a simple polygon is simple, so the fluted sections are simple when the
reference section is (`section.flute_check.check_profile`); `section.neck.check` proves the neck's.

`properties` gives the area, centroid and second moments of a polygon exactly by Green's
theorem (DESIGN.md); `properties_stack` does the same for many polygons with one vertex count
at once and returns a record array with the same field names; `rings_properties` adds the
exact circle arcs of the neck and shank sections.
"""

from __future__ import annotations

import cmath
import math
from typing import NamedTuple

import numpy as np

from ..design.keyed import cached_on
from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..errors import DesignError, check_count, format_range
from . import flute, neck


def rings(d: ToolDesign, z, tol: float = flute.PROFILE_TOLERANCE) -> np.ndarray:
    """Sections at many heights at once, (len(z), M, 2) in mm, with matching vertices.

    Parameters
    ----------
    d : ToolDesign
    z : (K,) array_like
        Heights in mm within ``[-R, shank end]``.
    tol : float
        Polygon tolerance of the reference section (mm).
    """
    z = _heights(d, z)
    radius, angle, _, _ = _polar(d, z, tol)
    angle = angle + edges.lag_angle(d, np.minimum(z, d.neck_end))[:, None]
    return np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)


def _heights(d: ToolDesign, z) -> np.ndarray:
    """``z`` as a 1-D float array; raises `DesignError` unless every height is on the tool."""
    z = np.atleast_1d(np.asarray(z, dtype=float))
    lo, hi = d.tip_z, d.shank_end
    if z.size and (not np.isfinite(z).all() or z.min() < lo - 1e-9 or z.max() > hi + 1e-9):
        raise DesignError(f"z must lie on the tool, {format_range(lo, hi, 'mm')}", ())
    return z


def _polar(d: ToolDesign, z: np.ndarray, tol: float) -> tuple[np.ndarray, ...]:
    """The sections at ``z`` (K,) before the lag-angle turn, in polar form (mm, rad).

    Returns the radius (K, M) mm, the angle (K, M), the mask (K, M) of vertices on the
    neck's disk circle and that circle's radius (K,) mm.
    """
    relative, angle, on_circle = neck.polar_rings(d, z, tol)
    outer = neck.outer_radius(d, z)
    return outer[:, None] * relative, angle, on_circle, outer * neck.disk_radius(d, z)


# every field but the helix: the sections before their lag-angle turn do not depend on it
UNTURNED_FIELDS = tuple(n for n in ToolDesign.field_names() if n != "helix_angle")


def unturned_rings(
    d: ToolDesign, z, tol: float = flute.PROFILE_TOLERANCE
) -> tuple[np.ndarray, np.ndarray]:
    """`rings` before the lag-angle turn, and the turn: what the helix changes is the turn alone.

    Returns the rings (K, M, 2) mm, read-only and cached on `UNTURNED_FIELDS` and ``z``, and
    the turn ψ (K,) rad: `rings` is each ring turned counter-clockwise by its ψ (to rounding).
    """
    z = _heights(d, z)
    return _unturned_rings(d, z.tobytes(), tol), edges.lag_angle(d, np.minimum(z, d.neck_end))


@cached_on(UNTURNED_FIELDS, maxsize=8)
def _unturned_rings(d: ToolDesign, z: bytes, tol: float) -> np.ndarray:
    """`unturned_rings`' rings at the heights whose float64 bytes are ``z``."""
    radius, angle, _, _ = _polar(d, np.frombuffer(z), tol)
    out = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)
    out.setflags(write=False)
    return out


def polygon_at(d: ToolDesign, z: float, tol: float = flute.PROFILE_TOLERANCE) -> np.ndarray:
    """The section cut at height ``z`` (mm): (M, 2) in mm, counter-clockwise, not closed.

    In the fluted part this is the reference section scaled by S(z) and turned by ψ(z)
    (eq. 4.37); in the neck the fluted section united with the growing disk (`neck`); on the
    shank the full circle. At a ball tip (z = -R, Rs = 0) the section shrinks to the axis
    point.
    """
    return rings(d, [z], tol)[0]


def rings_properties(d: ToolDesign, z, tol: float = flute.PROFILE_TOLERANCE) -> np.recarray:
    """`properties_stack` of `rings`, with the neck's and shank's circle arcs taken exactly.

    An edge whose two vertices lie on the disk's circle (radius c·r) stands for the arc
    between them: the circular segment between chord and arc is added in closed form
    (sector minus the origin triangle Green's theorem counts). So the shank's section is
    the exact circle, π r⁴/4, and the neck hands over to it without a jump.

    Green's sums are taken of the sections before their lag-angle turn (cached, as
    `unturned_rings`) and turned: ∫z dA by e^{iψ}, ∫z² dA by e^{2iψ}, z = x + iy; the area
    and the polar moment do not change.
    """
    z = _heights(d, z)
    # every shank section is the same circle: build it once
    unique, index = np.unique(np.minimum(z, d.neck_end), return_inverse=True)
    first, second, polar, twice_area = _unturned_sums(d, unique.tobytes(), tol)
    turn = np.exp(1j * edges.lag_angle(d, unique))
    sums = [(first * turn)[index], (second * (turn * turn))[index], polar[index], twice_area[index]]
    finite = all(np.isfinite(v).all() for v in sums)
    if not (finite and (sums[3].real > 0.0).all()):
        _refuse(finite)
    return np.rec.fromarrays(_principal(*sums, np), names=PROPERTY_FIELDS)


@cached_on(UNTURNED_FIELDS, maxsize=8)
def _unturned_sums(d: ToolDesign, z: bytes, tol: float) -> tuple[np.ndarray, ...]:
    """`_green_sums` (with the exact arcs) of the unturned sections at the heights ``z`` (bytes)."""
    heights = np.frombuffer(z)
    radius, angle, on_circle, disk = _polar(d, heights, tol)
    poly = np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)
    with np.errstate(all="ignore"):
        sums = list(_green_sums(poly))
    arc = on_circle & np.roll(on_circle, -1, axis=1)
    k, i = np.nonzero(arc)
    if k.size:
        flat = np.ascontiguousarray(poly).view(np.complex128)[..., 0]
        z0, z1 = flat[k, i], flat[k, (i + 1) % flat.shape[1]]
        r = disk[k]
        ua, ub = z0 / np.abs(z0), z1 / np.abs(z1)
        sweep = np.angle(z1 / z0)  # small and positive: the circle runs counter-clockwise
        w = z0.conj() * z1
        s01 = z0 + z1
        correction = (  # sector z0 → z1 minus the origin triangle `_edge_sums` counts
            2 * r**3 * (ub - ua) / 1j - w.imag * s01,
            3 * r**4 * (ub**2 - ua**2) / 2j - w.imag * (s01 * s01 - z0 * z1),
            3 * r**4 * sweep - w.imag * (np.abs(s01) ** 2 - w.real),
            r**2 * sweep - w.imag,
        )
        for j, c in enumerate(correction):
            c = np.asarray(c, dtype=complex)
            sums[j] = sums[j] + np.bincount(k, c.real, len(heights))
            sums[j] = sums[j] + 1j * np.bincount(k, c.imag, len(heights))
    for v in sums:
        v.setflags(write=False)
    return tuple(sums)


# --- section properties (Green's theorem) -----------------------------------------------------
_ISOTROPY = 1e-10  # i1 - i2 below this fraction of (i1 + i2) leaves the principal angle at 0


class SectionProperties(NamedTuple):
    """Area properties of one cross-section (mm, mm², mm⁴, rad), an immutable record.

    Attributes
    ----------
    area : float
        Area A (mm²).
    cx, cy : float
        Centroid (mm).
    ix, iy, ixy : float
        ∫y² dA, ∫x² dA and ∫xy dA about the tool axis (the origin), mm⁴ (thesis eq. 4.5-4.7).
    i1, i2 : float
        Principal second moments about the centroid, i1 >= i2 (mm⁴); the tool bends most
        easily about the i2 axis.
    angle : float
        Direction of the i1 axis (rad, counter-clockwise from +x, in (-π/2, π/2]); the i2
        axis is perpendicular to it. 0 when the section is isotropic (i1 = i2 to 1e-10
        relative, as every section with n >= 3 flutes is), where any direction is principal.
    """

    area: float
    cx: float
    cy: float
    ix: float
    iy: float
    ixy: float
    i1: float
    i2: float
    angle: float

    @classmethod
    def from_moments(cls, area, sx, sy, ix, iy, ixy) -> SectionProperties:
        """Properties from the area, first moments (sx = ∫x dA, sy = ∫y dA) and second moments.

        The centroidal and principal moments follow as in `properties` (`_principal`).
        """
        sums = (6 * complex(sx, sy), 12 * complex(iy - ix, 2 * ixy), 12 * (ix + iy), 2 * area)
        return cls(*map(float, _principal(*sums, math)))


PROPERTY_FIELDS = SectionProperties._fields


def _principal(first, second, polar, twice_area, lib) -> tuple:
    """The `PROPERTY_FIELDS` from the rows of `_green_sums` (complex numbers or arrays).

    Works on Python numbers (``lib`` = `math`) and on arrays (``lib`` = `numpy`) alike. The
    centroidal moments follow by the parallel-axis theorem, the principal ones from Mohr's
    circle: the moment about the axis at angle φ through the centroid is
    mean + half·cos 2φ - ixyc·sin 2φ, the largest at 2φ = atan2(-ixyc, half).
    """
    area = twice_area.real / 2
    cx, cy = first.real / (6 * area), first.imag / (6 * area)
    polar, difference = polar.real / 12, second.real / 12
    ix, iy, ixy = (polar - difference) / 2, (polar + difference) / 2, second.imag / 24
    ixc, iyc, ixyc = ix - area * cy * cy, iy - area * cx * cx, ixy - area * cx * cy
    mean, half = (ixc + iyc) / 2, (ixc - iyc) / 2
    radius = lib.hypot(half, ixyc)
    angle = 0.5 * lib.atan2(-ixyc, half) * (radius > _ISOTROPY * mean)
    angle = angle + lib.pi * (angle <= -lib.pi / 2)
    return area, cx, cy, ix, iy, ixy, mean + radius, mean - radius, angle


def _green_sums(polygons: np.ndarray) -> tuple:
    """`_edge_sums` of closed polygons (..., M, 2): edge i runs from vertex i to vertex i + 1."""
    z0 = np.ascontiguousarray(polygons).view(np.complex128)[..., 0]
    z1 = np.empty_like(z0)  # the next vertex, cyclically (cheaper than closing by concatenate)
    z1[..., :-1] = z0[..., 1:]
    z1[..., -1] = z0[..., 0]
    return _edge_sums(z0, z1)


def _edge_sums(z0: np.ndarray, z1: np.ndarray) -> tuple:
    """Green's theorem summed over the edges z0 → z1 (complex arrays (..., M)).

    With z = x + iy, each edge z_i → z_{i+1} and the origin span a triangle of signed area
    c_i/2, c_i = Im w_i, w_i = conj(z_i)·z_{i+1} = (x_i x_{i+1} + y_i y_{i+1}) +
    i(x_i y_{i+1} - x_{i+1} y_i). With s_i = z_i + z_{i+1} the triangles sum to

    - first = Σ c_i s_i = 6 ∫z dA (first moments),
    - second = Σ c_i (s_i² - z_i z_{i+1}) = 12 ∫z² dA = 12 (Iy - Ix + 2i·Ixy),
    - polar = Σ c_i (|s_i|² - Re w_i) = 12 ∫|z|² dA = 12 (Ix + Iy),
    - twice_area = Σ c_i = 2A,

    i.e. the DESIGN.md formulas; all six per-edge products are summed by one matrix product.
    """
    terms = np.empty((6, *z0.shape), dtype=np.complex128)
    w = np.multiply(z0.conj(), z1, out=terms[0])
    s = np.add(z0, z1, out=terms[1])
    np.multiply(s, s, out=terms[2])
    np.multiply(z0, z1, out=terms[3])
    np.multiply(s, s.conj(), out=terms[4])
    terms[5] = 1.0
    cross = w.imag
    if cross.ndim == 1:
        sums = terms.dot(cross).tolist()  # dot: no complex copy of cross, unlike @
    else:
        sums = np.matmul(terms[..., None, :], cross[..., None])[..., 0, 0]
    cw, first, square, product, norm, twice_area = sums
    return first, square - product, norm - cw.real, twice_area


def edge_properties(z0: np.ndarray, z1: np.ndarray) -> np.recarray:
    """`properties` of K regions, each given by its boundary edges z0 → z1 (complex, (K, E)).

    Each row holds all edges of one region's rings (outer ones counter-clockwise, holes
    clockwise), in any order; null edges (z1 = z0) pad the rows and add nothing. A row of
    zero area gives NaN, no error (e.g. the clipped sections of `end.sections.properties_along`
    where nothing is left).
    """
    with np.errstate(all="ignore"):
        return np.rec.fromarrays(_principal(*_edge_sums(z0, z1), np), names=PROPERTY_FIELDS)


def _as_polygons(polygons) -> np.ndarray:
    """The polygons as a float array (..., M, 2); raises `DesignError` on a bad input."""
    try:
        polygons = np.asarray(polygons, dtype=float)
    except (TypeError, ValueError) as exc:
        raise DesignError(f"a polygon must be an (M, 2) array of numbers: {exc}", ()) from None
    if polygons.ndim < 2 or polygons.shape[-1] != 2 or polygons.shape[-2] < 3:
        raise DesignError(f"a polygon must be an (M >= 3, 2) array, got {polygons.shape}", ())
    return polygons


def _refuse(finite: bool) -> None:
    """Raise the `DesignError` of moments that are not finite or whose area is not positive."""
    if not finite:
        raise DesignError("a section polygon has non-finite or too large coordinates", ())
    raise DesignError(
        "a section polygon has zero or negative area; it must be counter-clockwise and "
        "not degenerate (at a ball tip, z = -R, the section is a point)",
        (),
    )


def properties(polygon) -> SectionProperties:
    """Area, centroid and second moments of a simple polygon by Green's theorem (exact).

    Parameters
    ----------
    polygon : (M, 2) array_like
        Vertices in mm, counter-clockwise, not closed (the last edge returns to vertex 0).

    Returns
    -------
    SectionProperties
        Moments about the tool axis and principal moments about the centroid. Ix is
        (1/12) Σ (y_i² + y_i y_{i+1} + y_{i+1}²)(x_i y_{i+1} - x_{i+1} y_i), Iy likewise, Ixy
        (1/24) Σ (x_i y_{i+1} + 2 x_i y_i + 2 x_{i+1} y_{i+1} + x_{i+1} y_i)(...).

    Raises
    ------
    DesignError
        For a clockwise or degenerate polygon (zero area) or non-finite coordinates.
    """
    return _properties(polygon, 1)


def symmetric_properties(tooth, n: int) -> SectionProperties:
    """`properties` of the polygon made of ``n`` copies of ``tooth`` turned by 2π/n about the axis.

    Green's theorem runs over one tooth's share of the boundary only; the other teeth's sums
    follow by turning it (eq. 4.24-4.26, as the thesis does for its element sums): the area
    and the polar moment add up n times, the first moments (∝ ∫z dA, turned by e^{2πik/n})
    cancel for n >= 2 and the deviatoric moments (∝ ∫z² dA, turned by e^{4πik/n}) for
    n >= 3, so such sections come out exactly isotropic with the centroid on the axis.

    Parameters
    ----------
    tooth : (M, 2) array_like
        Vertices in mm, counter-clockwise about the axis, from one tooth's first vertex up to,
        not including, the next tooth's (e.g. the first M/n vertices of
        `section.flute.reference_polygon`).
    n : int
        Number of teeth (n = 1: ``tooth`` is the whole polygon).

    Raises
    ------
    DesignError
        As `properties`, and for n < 1.
    """
    check_count(n, 1, "n")
    return _properties(tooth, n)


def _properties(polygon, n: int) -> SectionProperties:
    """`symmetric_properties` without the check of ``n``."""
    poly = _as_polygons(polygon)
    if poly.ndim != 2:
        raise DesignError(f"properties needs one (M, 2) polygon, got {poly.shape}", ())
    # `_green_sums` with a turned last edge, written for one polygon (no (..., M) indexing:
    # the thesis comparison calls this for every section it times)
    z0 = np.ascontiguousarray(poly).view(np.complex128).ravel()
    z1 = np.empty_like(z0)  # the next vertex; after the last, the next tooth's first
    z1[:-1] = z0[1:]
    z1[-1] = z0[0] * cmath.exp(2j * math.pi / n) if n > 1 else z0[0]
    with np.errstate(all="ignore"):  # non-finite sums are refused below
        first, second, polar, twice_area = _edge_sums(z0, z1)
    finite = math.isfinite(abs(first) + abs(second) + polar.real + twice_area.real)
    if not (finite and twice_area.real > 0.0):
        _refuse(finite)
    return SectionProperties(
        *_principal(n * first * (n == 1), n * second * (n <= 2), n * polar, n * twice_area, math)
    )


def rings_properties_sum(rings) -> SectionProperties:
    """`properties` of a region bounded by several rings: Green's sums added ring by ring.

    Parameters
    ----------
    rings : sequence of (M, 2) array_like
        Closed boundaries (not repeated at the end), in mm: outer boundaries
        counter-clockwise, holes clockwise (e.g. the pieces of a gash-zone section).

    Raises
    ------
    DesignError
        For no rings, a non-positive total area or non-finite coordinates.
    """
    if len(rings) == 0:
        raise DesignError("a section needs at least one ring", ())
    total = [0j, 0j, 0j, 0j]
    with np.errstate(all="ignore"):
        for ring in rings:
            poly = _as_polygons(ring)
            total = [t + complex(v) for t, v in zip(total, _green_sums(poly), strict=True)]
    finite = all(math.isfinite(abs(v)) for v in total)
    if not (finite and total[3].real > 0.0):
        _refuse(finite)
    return SectionProperties(*_principal(*total, math))


def properties_stack(polygons) -> np.recarray:
    """`properties` of K polygons with the same vertex count at once (e.g. `rings` output).

    Parameters
    ----------
    polygons : (K, M, 2) array_like
        Vertices in mm, each polygon counter-clockwise, not closed.

    Returns
    -------
    (K,) numpy.recarray
        Fields `PROPERTY_FIELDS` (``area``, ``cx``, ``cy``, ``ix``, ``iy``, ``ixy``, ``i1``,
        ``i2``, ``angle``), same meaning and units as `SectionProperties`.
    """
    poly = _as_polygons(polygons)
    if poly.ndim != 3:
        raise DesignError(f"properties_stack needs a (K, M, 2) array, got {poly.shape}", ())
    with np.errstate(all="ignore"):  # non-finite sums are refused below
        sums = _green_sums(poly)
    finite = all(np.isfinite(v).all() for v in sums)
    if not (finite and (sums[3].real > 0.0).all()):
        _refuse(finite)
    return np.rec.fromarrays(_principal(*sums, np), names=PROPERTY_FIELDS)
