"""The end's sizes: its fields as lengths (mm) and slopes, and the column the cuts leave.

`sizes` turns a design's end fields into an `EndSizes` (`end.geometry` builds the cuts from
it): the edge's outer end, the dish, relief and clearance slopes, the land, the centre gap,
the gash depths and slopes, and the half-width of the column about the axis that no gash or
centre cut enters (`web_stop`). Slopes of planes that meet and nearly coincide are made to
coincide (`SAME_SLOPE`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..design.tool import ToolDesign
from ..edges import envelope

WEB = 0.007  # web half-width w at the centre, a fraction of D (at most half the centre gap)
COLUMN_CORNER = 0.8  # the column's corner on a mid-gap plane, at most this share of r_gap
MIN_GAP = 0.004  # the least centre-gap radius, a fraction of D, of teeth stopping short of the axis
# an end plane's slope (a tangent) within this of the slope of a plane it meets is that one:
# the gash face's rake and the edge's plane y' = 0 of the land and front cuts, the clearance
# and the land's relief. Planes so close to coinciding make OpenCascade's booleans cut the end
# wrong (seen: rakes 1e-5 to 3e-4 degrees from 0, clearance 6e-5 degrees above the relief)
SAME_SLOPE = 1e-4


@dataclass(frozen=True)
class EndSizes:
    """The end geometry's sizes in mm and radians (from the design's fields)."""

    outer: float  # Rs: the edge's outer end (mm)
    z0: float  # end of the tool, -R (mm)
    dish: float  # tan δ
    relief: float  # tan β1
    clearance: float  # tan β2, tan β1 within `SAME_SLOPE` of it
    land: float  # b1 (mm)
    gap: float  # centre-gap radius (mm)
    web: float  # web half-width w (mm), the least of `stop`
    stop: float  # half-width W >= w (mm) of the column no gash or centre cut enters (`web_stop`)
    gash_depth: float  # h_g (mm), of the teeth that do not cut to the centre
    long_gash_depth: float  # h_gL (mm), of the centre-cutting (long) teeth
    gash_slope: float  # 1 / tan φ
    rake: float  # tan γ, 0 within `SAME_SLOPE` of it

    def gash_of(self, to_centre: bool) -> float:
        """The gash depth (mm) of a tooth that cuts to the centre (h_gL) or not (h_g)."""
        return self.long_gash_depth if to_centre else self.gash_depth


def sizes(d: ToolDesign) -> EndSizes:
    """The `EndSizes` of a design."""
    t = math.tan
    gap = d.centre_gap_ratio * d.diameter
    # the column's corner on a mid-gap plane, W / cos(π/n) from the axis, within
    # `COLUMN_CORNER` · r_gap: at r_gap (W half the gap with three teeth) the next tooth's
    # centre hole closes to a line there, on the gash's corner, an edge on four faces; with
    # two teeth the column's walls run along the mid-gap plane
    corner = math.cos(math.pi / d.flutes) if d.flutes > 2 else 1.0
    most = gap * min(0.5, COLUMN_CORNER * corner)
    # no centre-cutting tooth, no material to join: one centre hole (`centre_hole`)
    web = min(WEB * d.diameter, most) * (d.centre_teeth > 0)
    dish, gash_slope = t(math.radians(d.dish_angle)), 1.0 / t(math.radians(d.gash_angle))
    rake = _snapped(t(math.radians(d.gash_rake_angle)), 0.0)
    relief = t(math.radians(d.end_relief_angle))
    x_a = float(envelope.radius(d, d.tip_z))
    core = d.core_radius * x_a / d.reference_radius
    return EndSizes(
        outer=d.fillet_center_radius,
        z0=d.tip_z,
        dish=dish,
        relief=relief,
        clearance=_snapped(t(math.radians(d.end_clearance_angle)), relief),
        land=d.end_land_ratio * d.diameter,
        gap=gap,
        web=web,
        stop=web_stop(
            web,
            rise=deepest_gash(d) - core * gash_slope - x_a * dish,
            slope=gash_slope + dish,
            lean=max(rake, 0.0),
            pitch=math.tan(math.pi / d.flutes),
            most=most,
        ),
        gash_depth=d.gash_depth_ratio * d.diameter,
        long_gash_depth=d.long_gash_depth_ratio * d.diameter,
        gash_slope=gash_slope,
        rake=rake,
    )


def _snapped(slope: float, to: float) -> float:
    """``slope``, or ``to`` when within `SAME_SLOPE` of it."""
    return to if abs(slope - to) < SAME_SLOPE else slope


def web_stop(web: float, rise: float, slope: float, lean: float, pitch: float, most: float):
    """Half-width W (mm) of the column about the axis that no gash or centre cut enters.

    Where the gash floor meets the axis ``rise`` mm above the end edges' meeting point
    (z0 + h_g - r0/tan φ - x_A·tan δ) it has cut the teeth apart there, and at the height
    h above the edge the gash face leans back from it by h·tan γ (``lean`` = tan γ, 0 for a
    negative rake): a tooth's sector keeps its corner at the axis, joined to the column,
    only if the lean at the column's side (h = rise + W·``slope``, slope = 1/tan φ + tan δ)
    stays within W·tan(π/n) (``pitch``). So W = (w + lean·rise/pitch) / (1 - lean·slope/pitch)
    with the web ``web`` (w) the least, and ``most`` (`sizes`: half the centre gap, less with
    three teeth) the most. Without a web (no centre-cutting tooth) 0.
    """
    if web <= 0.0 or rise <= 0.0:
        return web
    shrink = 1.0 - lean * slope / pitch
    if shrink <= 0.0:
        return most
    return min(max(web, (web + lean * rise / pitch) / shrink), most)


def deepest_gash_ratio(d: ToolDesign) -> float:
    """The deepest gash of the end's teeth, a multiple of D: h_gL only where a tooth is long."""
    if d.centre_teeth > 0:
        return max(d.gash_depth_ratio, d.long_gash_depth_ratio)
    return d.gash_depth_ratio


def deepest_gash(d: ToolDesign) -> float:
    """The deepest gash of the end's teeth (mm), `deepest_gash_ratio` · D."""
    return deepest_gash_ratio(d) * d.diameter
