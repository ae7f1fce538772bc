"""Sections in the tip zone: the fluted section minus the z-slices of the end's cut volumes.

Below `end_geometry.zone_top` the section at height z is `section.polygon_at` (the fluted
section) with every `end_geometry.Cut`'s slice at z (a convex polygon) taken away, by
shapely. The result may fall apart into several pieces (the teeth, once the gash has cut
through the core) and may have holes; its properties are Green's theorem summed over the
rings (`section.rings_properties_sum`). Above the tip zone it is the fluted section itself.

Neighbouring cuts share planes (a gash and the next tooth's land meet on the mid-gap
plane), so their slices share edges up to rounding: the difference can leave zero-width
spikes and rings along them, which are no material. The result is snapped to a grid of
`GRID` mm (GEOS's valid-output precision), which drops them.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from . import end_geometry, flute, section
from .design import ToolDesign
from .errors import DesignError

GRID = 1e-9  # mm: the clipped section's precision grid (module docstring)


def is_clipped(d: ToolDesign, z: float) -> bool:
    """Whether the end's cuts clip the section at height ``z`` (mm): below `zone_top`."""
    return z < end_geometry.zone_top(d) and bool(end_geometry.cuts(d))


def shape_at(d: ToolDesign, z: float, tol: float = flute.PROFILE_TOLERANCE):
    """The section at height ``z`` (mm) as a shapely (Multi)Polygon, after the end cuts."""
    body = Polygon(section.polygon_at(d, z, tol))
    if not is_clipped(d, z):
        return body
    slices = [c.slice_at(z) for c in end_geometry.cuts(d)]
    holes = [Polygon(s) for s in slices if s is not None]
    if not holes:
        return body
    return shapely.set_precision(body.difference(shapely.union_all(holes)), GRID)


def rings_at(d: ToolDesign, z: float, tol: float = flute.PROFILE_TOLERANCE) -> list[np.ndarray]:
    """The boundary rings (M, 2) of `shape_at`: outer ones counter-clockwise, holes clockwise."""
    shape = shape_at(d, z, tol)
    out = []
    for piece in getattr(shape, "geoms", [shape]):
        if piece.is_empty or piece.geom_type != "Polygon":
            continue
        piece = orient(piece, 1.0)
        for ring in (piece.exterior, *piece.interiors):
            out.append(np.asarray(ring.coords)[:-1, :2])
    return out


def properties_at(d: ToolDesign, z: float, tol: float = flute.PROFILE_TOLERANCE):
    """`section.SectionProperties` of the section at ``z`` with the end cuts applied.

    Raises `DesignError` where nothing of the tool is left at ``z`` (below the end edges).
    """
    rings = rings_at(d, z, tol)
    if not rings:
        raise DesignError(f"no material is left of the section at z = {z:g} mm", ())
    return section.rings_properties_sum(rings)


def section_at(
    d: ToolDesign, z: float, tol: float = flute.PROFILE_TOLERANCE
) -> tuple[list[np.ndarray], section.SectionProperties | None]:
    """The section the tool has at height ``z`` (mm): its boundary rings and properties.

    Where the end's cuts clip it (`is_clipped`) the rings of `rings_at` (several pieces,
    holes clockwise) and their summed properties; elsewhere `section.polygon_at` and
    `section.properties`. Where nothing of the tool is left (the end plane) no rings and
    ``None``.
    """
    if not is_clipped(d, z):
        polygon = section.polygon_at(d, z, tol)
        return [polygon], section.properties(polygon)
    rings = rings_at(d, z, tol)
    return rings, (section.rings_properties_sum(rings) if rings else None)
