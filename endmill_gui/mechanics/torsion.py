"""St Venant torsion of the tool's sections: J and the largest shear stress per unit torque.

The torsion constant of a non-circular section needs the warping function, a Poisson problem
on the section: `sectionproperties` solves it by finite elements (`torsion`, about 2 s for a
flute section, cached per section *shape*: every fluted section of a design is the reference
section scaled by S(z) = r(z)/R_K, so J = J_ref·S⁴ and τ/T = (τ/T)_ref/S³). The shank is the
circle, J = π r⁴/2 and τ/T = 2/(π r³). In the neck the flute runs out: there J is taken as the
polar moment of the actual section times the ratio J/Ip, blended from the flute section's to
the circle's 1 with the flute depth fraction g(z), and the torsional modulus J/τ likewise;
that blend is our approximation.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

from ..model import flute, inertia, neck
from ..model.design import ToolDesign

POLYGON_TOLERANCE = 3e-3  # mm at R_K = 1: the section polygon handed to the FE mesher
MESH_CELLS = 50  # largest triangle = area / MESH_CELLS


class Torsion(NamedTuple):
    """Torsion properties of one section: J (mm⁴) and τ_max / T (1/mm³)."""

    j: float
    shear_per_torque: float


def torsion(polygon) -> Torsion:
    """J and the largest shear stress per unit torque of a polygon (sectionproperties FE).

    Parameters
    ----------
    polygon : (M, 2) array_like
        Vertices in mm, counter-clockwise, not closed.
    """
    from sectionproperties.analysis.section import Section
    from sectionproperties.pre.geometry import Geometry
    from shapely import Polygon

    shape = Polygon(np.asarray(polygon, dtype=float))
    geometry = Geometry(shape)
    geometry.create_mesh(mesh_sizes=[shape.area / MESH_CELLS])
    sec = Section(geometry)
    sec.calculate_geometric_properties()
    sec.calculate_warping_properties()
    stress = sec.calculate_stress(mzz=1.0).get_stress()[0]
    return Torsion(float(sec.get_j()), float(np.max(np.abs(stress["sig_zxy_mzz"]))))


@functools.lru_cache(maxsize=32)
def _unit_torsion(key: bytes, count: int) -> Torsion:
    return torsion(np.frombuffer(key, dtype=float).reshape(count, 2))


def reference_torsion(d: ToolDesign) -> Torsion:
    """`torsion` of the reference section at R_K; computed once per section shape."""
    rk = d.reference_radius
    # the finite elements' seeds on the straight faces as at the model's own tolerance
    unit = flute.reference_polygon(d, POLYGON_TOLERANCE * rk, rk / flute.FACE_EDGES) / rk
    t = _unit_torsion(np.ascontiguousarray(unit).tobytes(), len(unit))
    return Torsion(t.j * rk**4, t.shear_per_torque / rk**3)


def along_z(d: ToolDesign, z, ref: Torsion | None = None) -> tuple[np.ndarray, np.ndarray]:
    """J (mm⁴) and τ_max/T (1/mm³) at heights ``z`` (mm) along the tool (module docstring)."""
    z = np.atleast_1d(np.asarray(z, dtype=float))
    ref = reference_torsion(d) if ref is None else ref
    rec = inertia.along_z(d, z)
    polar = (rec.ix + rec.iy) - rec.area * (rec.cx**2 + rec.cy**2)
    ref_props = inertia.reference_properties(d)
    ratio = ref.j / (ref_props.ix + ref_props.iy)
    g = neck.depth_fraction(d, z)
    scale = neck.outer_radius(d, np.minimum(z, d.flute_end)) / d.reference_radius
    j = np.where(rec.zone == inertia.FLUTED, ref.j * scale**4, polar * (1 + (ratio - 1) * g))
    rs = d.shank_radius
    j = np.where(rec.zone == inertia.SHANK, math.pi * rs**4 / 2, j)
    # torsional modulus W = T / τ_max: W_ref·S³ on the flutes, π r³/2 on the shank
    end_modulus = (d.top_radius / d.reference_radius) ** 3 / ref.shear_per_torque
    shank_modulus = math.pi * rs**3 / 2
    modulus = np.where(
        rec.zone == inertia.FLUTED,
        scale**3 / ref.shear_per_torque,
        shank_modulus + (end_modulus - shank_modulus) * g,
    )
    return j, 1.0 / modulus
