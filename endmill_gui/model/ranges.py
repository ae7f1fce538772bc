"""Slider ranges relative to the tool: what each numeric field can be for the current design.

A field's metadata range (`FieldInfo.minimum` .. `maximum`) holds for any design; most fields are
further bounded by the rest of the design: a corner radius below D / (2·cos α), a core below the
points B and D of the profile, a run-out at least the flute depth... `field_range` gives those
limits in closed form, from the same rules `ToolDesign` and `section.flute_check.check_profile`
apply. An open limit (a value that is itself refused) is pulled in to the last slider step inside
it. Checks that have no closed form (the flute NURBS, self-crossing) can refuse a value inside those
limits; with ``refine=True`` the profile fields' limits are then found by bisection between the
current value and the closed-form limit. The flute's control points and weights (P1-P6, w1-w6) are
bounded by those checks alone: their ranges are found by bisection from the current value (the
automatic rule's, for an automatic point) to the field's metadata limits.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .design.tool import ToolDesign
from .end import geometry as end_geometry
from .end import sizes as end_sizes
from .errors import DesignError
from .section.flute import automatic_value, profile
from .section.flute_check import CONTROL_FIELDS

Limits = tuple[float, float, bool, bool]  # lo, hi, lo open, hi open
_INF = math.inf


def _corner_radius(d: ToolDesign) -> Limits:
    """Flat: 0. Corner radius: 0 < R < R_K / cos α, R <= L. Ball: follows D."""
    if d.end_type == "flat":
        return 0.0, 0.0, False, False
    if d.is_ball:
        return d.corner_radius, d.corner_radius, False, False
    hi, hi_open = (
        (d.ball_radius, True) if d.ball_radius <= d.flute_length else (d.flute_length, False)
    )
    # the gash below the end of the flutes: h_g < L + R·(1 - sin α), where the end has teeth
    lo = (end_sizes.deepest_gash(d) - d.flute_length) / (1.0 - math.sin(d.taper_rad))
    return max(lo, 0.0), hi, True, hi_open


def _runout_radius(d: ToolDesign) -> float:
    """Largest R_K with run-out l >= flute depth (R_K + L·tan α)·(1 - c): l / (1 - c) - L·tan α."""
    return d.neck_runout_length / (1.0 - d.core_ratio) - d.flute_length * math.tan(d.taper_rad)


def _diameter(d: ToolDesign) -> Limits:
    """D > 2·R·cos α (corner radius), D <= 2·L·cos α (ball: R <= L), and the run-out rule."""
    cos_a = math.cos(d.taper_rad)
    hi = 2.0 * _runout_radius(d)
    if d.is_ball:
        return 0.0, min(hi, 2.0 * d.flute_length * cos_a), False, False
    # the gash below the end of the flutes, h_g < L + R - Ls, unless the corner is the end
    fluted = d.flute_length + d.corner_radius - d.tangency_offset
    no_end = d.corner_radius / end_geometry.MAX_CORNER
    gash_hi = max(fluted / end_sizes.deepest_gash_ratio(d), no_end)
    hi, hi_open = (gash_hi, True) if gash_hi < hi else (hi, False)
    if d.end_type == "corner-radius":
        return 2.0 * d.corner_radius * cos_a, hi, True, hi_open
    return 0.0, hi, False, hi_open


def _core_ratio(d: ToolDesign) -> Limits:
    """c >= 1 - l / (R_K + L·tan α) (run-out); r0 < |OB|, |OD| (eq. 3.5-3.7)."""
    points = profile(d).points
    below = min(np.linalg.norm(points["B"]), np.linalg.norm(points["D"])) - 1e-9
    top = d.reference_radius + d.flute_length * math.tan(d.taper_rad)
    return 1.0 - d.neck_runout_length / top, below / d.reference_radius, False, True


def _flute_length(d: ToolDesign) -> Limits:
    """L >= R; with a taper the flute depth grows with L: L <= (l / (1 - c) - R_K) / tan α.

    Where the end has teeth, the gash stays below the end of the flutes: L > h_g - R + Ls.
    """
    tan_a = math.tan(d.taper_rad)
    hi = (
        _INF
        if tan_a == 0.0
        else (_runout_radius(d) + d.flute_length * tan_a - d.reference_radius) / tan_a
    )
    gash = end_sizes.deepest_gash(d) - d.corner_radius + d.tangency_offset
    if end_geometry.has_end(d) and gash >= d.corner_radius:
        return gash, hi, True, False
    return d.corner_radius, hi, False, False


def _gash_depth(d: ToolDesign, applies: bool = True) -> Limits:
    """A gash below the end of the flutes, h < L + R - Ls, where the end has teeth."""
    if not (applies and end_geometry.has_end(d)):
        return 0.0, _INF, False, False
    fluted = d.flute_length + d.corner_radius - d.tangency_offset
    return 0.0, fluted / d.diameter, False, True


def _long_gash_depth(d: ToolDesign) -> Limits:
    """As `_gash_depth`, where some tooth cuts to the centre (else h_gL is not used)."""
    return _gash_depth(d, d.centre_teeth > 0)


def _runout(d: ToolDesign) -> Limits:
    """The run-out is at least the flute depth at the end of the flutes."""
    return d.flute_depth, _INF, False, False


def _rake_length(d: ToolDesign) -> Limits:
    """B = (R_K - l·cos α1, -l·sin α1) inside the tool circle and outside the core (eq. 3.6).

    |OB| < R_K for l < 2·R_K·cos α1; |OB| > r0 for l below the smaller root of
    l² - 2·R_K·cos α1·l + R_K² - r0² (when r0 > R_K·|sin α1|).
    """
    rk, r0, a1 = d.reference_radius, d.core_radius, math.radians(d.rake_angle)
    hi = 2.0 * rk * math.cos(a1)
    if r0 > rk * abs(math.sin(a1)):
        hi = min(hi, rk * math.cos(a1) - math.sqrt(r0**2 - (rk * math.sin(a1)) ** 2))
    return 0.0, hi / d.diameter, False, True


def _land_length(d: ToolDesign) -> Limits:
    """E = F + l·u_FE inside the tool circle: F·u_FE = -R_K·sin α2, l <= 2·R_K·sin α2 (eq. 3.3)."""
    return (
        0.0,
        2.0 * d.reference_radius * math.sin(math.radians(d.relief_angle)) / d.diameter,
        False,
        False,
    )


def _clearance_length(d: ToolDesign) -> Limits:
    """D = E + l·u_ED inside the tool circle: l <= -E·u + sqrt((E·u)² + R_K² - |E|²) (eq. 3.5)."""
    n = d.flutes
    zeta = 2 * math.pi / n - math.pi / 2 - math.radians(d.clearance_angle)
    u = np.array([math.cos(zeta), math.sin(zeta)])
    e = profile(d).points["E"] * np.array([1.0, profile(d).mirror])  # back to the thesis frame
    eu = float(e @ u)
    root = eu**2 + d.reference_radius**2 - float(e @ e)
    hi = -eu + math.sqrt(max(root, 0.0))
    return 0.0, hi / d.diameter, False, False


RULES: dict[str, Callable[[ToolDesign], Limits]] = {
    "diameter": _diameter,
    "corner_radius": _corner_radius,
    "flute_length": _flute_length,
    "core_ratio": _core_ratio,
    "rake_length_ratio": _rake_length,
    "clearance_length_ratio": _clearance_length,
    "land_length_ratio": _land_length,
    "neck_runout_length": _runout,
    "gash_depth_ratio": _gash_depth,
    "long_gash_depth_ratio": _long_gash_depth,
}
"""Field -> its limits for a design, for the fields the rest of the design bounds."""
CONTROL_POINTS = tuple(n for n in CONTROL_FIELDS if n != "core_contact_angle")
"""P1-P6 and w1-w6: only the flute NURBS checks bound them (no closed form)."""
REFINED = ("core_ratio", "rake_length_ratio", "clearance_length_ratio", "land_length_ratio",
           *CONTROL_POINTS)  # fmt: skip
"""Fields whose limits the flute NURBS checks set or undercut (see `field_range`)."""
_BISECTIONS = 10


def _valid(d: ToolDesign, name: str, value: float) -> bool:
    try:
        d.with_changes(**{name: value})
    except DesignError:
        return False
    return True


def current(d: ToolDesign, name: str) -> float | None:
    """The field's value; for an automatic control point, the automatic rule's value."""
    value = getattr(d, name)
    if value is None and ToolDesign.field_info(name).auto:
        return automatic_value(d, name)
    return value


def _last_valid(d: ToolDesign, name: str, limit: float, step: float) -> float:
    """The last slider step from the current value toward ``limit`` that gives a valid design."""
    value = current(d, name)
    if value == limit or _valid(d, name, limit):
        return limit
    good, bad = value, limit
    for _ in range(_BISECTIONS):
        mid = (good + bad) / 2
        good, bad = (mid, bad) if _valid(d, name, mid) else (good, mid)
    inward = math.floor if limit > value else math.ceil
    snapped = round(inward(good / step) * step, 12)
    return snapped if _valid(d, name, snapped) else good


def field_range(d: ToolDesign, name: str, refine: bool = False) -> tuple[float, float]:
    """The range a slider of field ``name`` offers for design ``d`` (its unit).

    The field's metadata range, narrowed by the design's own limits (`RULES`); an open limit
    is pulled in to the last step of the field's slider inside it; the range always holds the
    current value (an automatic point's `current`). ``refine`` narrows the `REFINED` fields
    further to the last valid step (about 20 design checks per field, ~3 ms each: not for
    every step of a drag); without it the control points keep their metadata range.

    Returns
    -------
    (lo, hi) : tuple of float
    """
    info = ToolDesign.field_info(name)
    lo, hi = info.minimum, info.maximum
    if name in RULES:
        rule_lo, rule_hi, lo_open, hi_open = RULES[name](d)
        step = info.step
        if lo_open:
            rule_lo = (math.floor(rule_lo / step + 1e-9) + 1) * step
        if hi_open:
            rule_hi = (math.ceil(rule_hi / step - 1e-9) - 1) * step
        rule_lo += 1e-12 * abs(rule_lo)  # a closed limit holds to rounding only
        rule_hi -= 1e-12 * abs(rule_hi)
        lo, hi = max(lo, rule_lo), min(hi, rule_hi)
    value = current(d, name)
    if value is not None:
        lo, hi = min(lo, value), max(hi, value)
    if refine and name in REFINED:
        lo, hi = (_last_valid(d, name, limit, info.step) for limit in (lo, hi))
    return float(lo), float(hi)
