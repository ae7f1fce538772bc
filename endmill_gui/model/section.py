"""The cross-section actually cut at any height z of the tool (thesis ch. 4.4-4.5).

Three zones along z (all in mm, tool frame):

- fluted part, -R <= z <= L - Ls: the reference section scaled by S(z) = r(z)/R_K and turned
  by ψ(z) (thesis eq. 4.27-4.28 and 4.37);
- neck, L - Ls < z < L - Ls + run-out: the grinding wheel lifts out of the flute. Its depth
  falls along the wheel's arc, d(u) = d0 - Rw + sqrt(Rw² - u²) with u the height above the
  flutes, d0 the flute depth at the end of the flutes and Rw = (l² + d0²) / (2 d0) the wheel
  radius that makes the run-out length l. Each section point keeps its place within the
  profile: its depth below the outer circle is scaled by g = d(u)/d0, the outer radius blends
  linearly from R_L to the shank radius, and its polar angle blends (by 1 - g) toward an
  angle that grows evenly with arc length within each gap, so that at g = 0 the section is
  the shank circle. ψ keeps turning at the end-of-flute rate;
- shank: the circle of the shank radius.

Every section of one design has the same vertices in the same order (the mesh sweeps them).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from . import edges, envelope, flute
from .design import ToolDesign
from .errors import DesignError


def wheel_radius(d: ToolDesign) -> float:
    """Radius Rw (mm) of the grinding wheel whose arc makes the run-out length."""
    depth = flute_depth_at_end(d)
    return (d.neck_runout_length**2 + depth**2) / (2 * depth)


def flute_depth_at_end(d: ToolDesign) -> float:
    """Flute depth d0 = S·(R_K - r0) (mm) at the end of the flutes."""
    return d.top_radius / d.reference_radius * (d.reference_radius - d.core_radius)


def depth_fraction(d: ToolDesign, z) -> np.ndarray:
    """g(z): flute depth relative to its depth at the end of the flutes, 1 .. 0 (neck)."""
    u = np.clip(np.asarray(z, dtype=float) - d.flute_end, 0.0, d.neck_runout_length)
    depth, rw = flute_depth_at_end(d), wheel_radius(d)
    return np.clip((depth - rw + np.sqrt(np.maximum(rw**2 - u**2, 0.0))) / depth, 0.0, 1.0)


def outer_radius(d: ToolDesign, z) -> np.ndarray:
    """Radius (mm) of the circle that bounds the section: r(z), then R_L → shank radius."""
    z = np.asarray(z, dtype=float)
    blend = np.clip((z - d.flute_end) / d.neck_runout_length, 0.0, 1.0)
    neck = d.top_radius + (d.shank_radius - d.top_radius) * blend
    return np.where(z <= d.flute_end, envelope.radius(d, z), neck)


@functools.lru_cache(maxsize=32)
def _polar_reference(d: ToolDesign, tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reference section in polar form: ρ/R_K, angle φ and the even-by-arc-length angle."""
    poly = flute.reference_polygon(d, tol)
    rho = np.hypot(poly[:, 0], poly[:, 1]) / d.reference_radius
    phi = np.unwrap(np.arctan2(poly[:, 1], poly[:, 0]))
    step = np.linalg.norm(np.diff(poly, axis=0, append=poly[:1]), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(step)[:-1]])
    per_gap = len(poly) // d.flutes  # every gap has the same vertex count
    gap = np.arange(len(poly)) // per_gap
    start = arc[gap * per_gap]
    length = np.add.reduceat(step, np.arange(0, len(poly), per_gap))
    spacing = 2 * math.pi / d.flutes
    even = spacing * (gap + (arc - start) / length[gap])
    for a in (rho, phi, even):
        a.setflags(write=False)
    return rho, phi, even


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
    z = np.atleast_1d(np.asarray(z, dtype=float))
    lo, hi = d.tip_z, d.shank_end
    if z.size and (z.min() < lo - 1e-9 or z.max() > hi + 1e-9):
        raise DesignError(f"z must lie on the tool, {lo:g} .. {hi:g} mm", ())
    rho, phi, even = _polar_reference(d, tol)
    g = depth_fraction(d, z)[:, None]
    radius = outer_radius(d, z)[:, None] * (1.0 - (1.0 - rho[None]) * g)
    angle = even[None] + g * (phi[None] - even[None])
    angle = angle + edges.lag_angle(d, np.minimum(z, d.neck_end))[:, None]
    return np.stack([radius * np.cos(angle), radius * np.sin(angle)], axis=-1)


def polygon_at(d: ToolDesign, z: float, tol: float = flute.PROFILE_TOLERANCE) -> np.ndarray:
    """The section cut at height ``z`` (mm): (M, 2) in mm, counter-clockwise, not closed.

    In the fluted part this is the reference section scaled by S(z) and turned by ψ(z)
    (eq. 4.37); in the neck the partial flute; on the shank the full circle (module docstring).
    At a ball tip (z = -R, Rs = 0) the section shrinks to the axis point.
    """
    return rings(d, [z], tol)[0]
