"""Named designs: the thesis's worked examples and the common tool shapes.

The thesis (Du, 2011) gives its flute profiles at the tip radius Rs; here every profile is given
at the reference radius R_K = Rs + R·cos α, so the thesis's lengths are scaled by R_K / Rs.
"""

from __future__ import annotations

import math
from typing import Any


def _profile(rk: float, **overrides: Any) -> dict[str, Any]:
    """The default flute profile scaled to reference radius ``rk`` (mm)."""
    s = rk / 6.0  # the default design has R_K = 6 mm
    base = {
        "core_radius": 3.6 * s,
        "rake_length": 1.0 * s,
        "clearance_length": 1.2 * s,
        "land_length": 0.5 * s,
    }
    base.update(overrides)
    return base


def _rk(rs: float, r: float, alpha_deg: float) -> float:
    return rs + r * math.cos(math.radians(alpha_deg))


_T42_SCALE = _rk(5.0, 3.0, 3.0) / 5.0  # Table 4.2 profile is given at Rs = 5 mm

PRESETS: dict[str, dict[str, Any]] = {
    "default": {},
    # Table 2.1: fillet tapered end mill used for the B-spline conversion study (Table 2.3).
    "thesis-table-2.1": {
        "fillet_center_radius": 7.0,
        "corner_radius": 3.0,
        "flute_length": 40.0,
        "taper_angle": 4.0,
        "helix_angle": 40.0,
        "shank_radius": 13.0,
        **_profile(_rk(7.0, 3.0, 4.0)),
    },
    # Table 4.2: symmetric 4-flute fillet tapered end mill, inertia along z.
    "thesis-table-4.2": {
        "fillet_center_radius": 5.0,
        "corner_radius": 3.0,
        "flute_length": 40.0,
        "taper_angle": 3.0,
        "helix_angle": 30.0,
        "flutes": 4,
        "core_radius": 1.8 * _T42_SCALE,
        "core_contact_angle": 8.0,
        "rake_angle": 8.0,
        "relief_angle": 12.0,
        "clearance_angle": 30.0,
        "rake_length": 0.8 * _T42_SCALE,
        "land_length": 0.6 * _T42_SCALE,
        "clearance_length": 1.0 * _T42_SCALE,
        "shank_radius": 10.5,  # R_L = 10.09 mm: the shank is not narrower than the flutes
        "neck_runout_length": 10.0,  # at least the 6.45 mm flute depth
    },
    # Table 4.3: flat 4-flute end mill of radius 10 mm, gash, flank and neck sections.
    "thesis-table-4.3": {
        "fillet_center_radius": 10.0,
        "corner_radius": 0.0,
        "flute_length": 30.0,
        "helix_angle": 30.0,
        "flutes": 4,
        "core_radius": 7.0,
        "core_contact_angle": 10.0,
        "rake_angle": 12.0,
        "relief_angle": 12.0,
        "clearance_angle": 30.0,
        "rake_length": 1.5,
        "clearance_length": 2.0,
        "land_length": 1.0,
        "neck_runout_length": 10.0,
        "shank_radius": 10.0,
        "shank_length": 40.0,
    },
    "flat": {
        "fillet_center_radius": 5.0,
        "corner_radius": 0.0,
        "flute_length": 22.0,
        "helix_angle": 38.0,
        "flutes": 3,
        "shank_radius": 5.0,
        "shank_length": 40.0,
        "neck_runout_length": 5.0,
        **_profile(5.0, core_contact_angle=15.0),
    },
    "ball": {
        "fillet_center_radius": 0.0,
        "corner_radius": 5.0,
        "flute_length": 20.0,
        "helix_angle": 30.0,
        "flutes": 2,
        "edge_law": "constant-lead",
        "shank_radius": 5.0,
        "shank_length": 40.0,
        "neck_runout_length": 5.0,
        **_profile(5.0, core_radius=2.5),
    },
    "bull-nose": {
        "fillet_center_radius": 4.0,
        "corner_radius": 1.0,
        "flute_length": 20.0,
        "helix_angle": 35.0,
        "flutes": 4,
        "shank_radius": 5.0,
        "shank_length": 40.0,
        "neck_runout_length": 5.0,
        **_profile(5.0),
    },
    "tapered-ball": {
        "fillet_center_radius": 0.0,
        "corner_radius": 2.0,
        "flute_length": 30.0,
        "taper_angle": 3.0,
        "helix_angle": 30.0,
        "flutes": 3,
        "edge_law": "constant-lead",
        "shank_radius": 4.0,
        "shank_length": 40.0,
        "neck_runout_length": 4.0,
        **_profile(_rk(0.0, 2.0, 3.0), core_radius=1.1, core_contact_angle=15.0),
    },
}
