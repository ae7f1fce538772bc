"""The end cutting edges as B-splines, for export like the side edges (`edges.spline`).

Each distinct end edge (a centre-cutting one and, if any, one that stops at the centre gap;
the other teeth are turned copies) is sampled densely (`end.cutting_edges.end_edges`, `SAMPLES`
points), parameterised by chord length u in [0, 1] from the corner inward, and fitted by a
clamped least-squares B-spline (degree 3), doubling the interior knots until every sample lies
within the tolerance. Where the edge leaves the rake face for the straight line on centre
(`end.cutting_edges.end_edges`: just inside the corner A), and where it comes back to it, it has
a corner: a knot of multiplicity 3 at the first sample past it lets the spline turn; the
knots are uniform between those. The first and last control points are the edge's ends (a
clamped spline passes through them), so the spline starts exactly where the side or corner
edge ends.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, make_lsq_spline

from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..errors import DesignError
from . import cutting_edges
from . import geometry as end_geometry

SAMPLES = 1000  # points of each end edge the fit runs through
DEGREE = 3
_MAX_INNER = 256  # interior knots at most


@dataclass(frozen=True)
class EndEdgeFit:
    """One tooth's end cutting edge as a B-spline over u in [0, 1] (mm).

    Attributes
    ----------
    tooth : int
    spline : scipy.interpolate.BSpline
        Vector-valued (3,), clamped: spline(0) is the edge's outer end, spline(1) its inner.
    max_error : float
        Largest distance (mm) of the dense samples from the spline at their parameters.
    """

    tooth: int
    spline: BSpline
    max_error: float

    @property
    def n_control_points(self) -> int:
        """Number of control points."""
        return len(self.spline.c)


def _fit(points: np.ndarray, tol: float) -> tuple[BSpline, float]:
    """A clamped cubic B-spline through ``points`` (N, 3) within ``tol`` mm (module docstring).

    ``points`` are tooth 0's edge: its straight part lies on y = 0.
    """
    step = np.linalg.norm(np.diff(points, axis=0), axis=1)
    u = np.concatenate([[0.0], np.cumsum(step)]) / step.sum()
    u[-1] = 1.0  # exactly, against rounding
    on_line = np.abs(points[:, 1]) <= 1e-9 * (1.0 + np.abs(points).max())
    joints = u[np.flatnonzero(on_line[1:] != on_line[:-1]) + 1]  # the first sample of a run
    breaks = [0.0, *joints[(joints > 0.0) & (joints < 1.0)], 1.0]
    # long polyline segments (the one from A onto the rake face) get samples along them, so
    # that every piece between breaks has data to fit
    count = np.ceil(step / (step.sum() / len(points))).astype(int)
    t = np.concatenate([np.arange(c) / c for c in count])
    start = np.repeat(np.arange(len(step)), count)
    points = np.vstack(
        [points[start] + t[:, None] * (points[start + 1] - points[start]), points[-1:]]
    )
    u = np.concatenate([u[start] + t * (u[start + 1] - u[start]), [1.0]])
    inner = 1
    while True:
        uniform = [np.linspace(a, b, inner + 2)[1:-1] for a, b in itertools.pairwise(breaks)]
        knots = np.concatenate(
            [np.zeros(DEGREE + 1), *uniform, np.repeat(breaks[1:-1], DEGREE), np.ones(DEGREE + 1)]
        )
        knots.sort()
        spline = make_lsq_spline(u, points, knots, DEGREE)
        spline.c[0], spline.c[-1] = points[0], points[-1]  # the ends exactly
        error = float(np.linalg.norm(spline(u) - points, axis=1).max())
        if error <= tol:
            return spline, error
        if inner >= _MAX_INNER:
            raise DesignError(
                f"spline_tolerance: the end edges need more than {_MAX_INNER} knots for "
                f"{tol:g} mm (best {error:.2g} mm); allow a larger tolerance",
                ("spline_tolerance",),
            )
        inner *= 2


def fit(d: ToolDesign, tol: float | None = None) -> list[EndEdgeFit]:
    """The end cutting edges as B-splines, one per tooth; empty without end teeth.

    Parameters
    ----------
    d : ToolDesign
    tol : float, optional
        Largest distance (mm) of the spline from the edge; the design's ``spline_tolerance``
        by default.
    """
    tol = d.spline_tolerance if tol is None else tol
    curves = cutting_edges.end_edges(d, SAMPLES)
    if not curves:
        return []
    centre = end_geometry.centre_cutting(d)
    angles = edges.tooth_angles(d)
    fitted = {}  # tooth 0's-frame spline of each distinct edge (centre cutting or not)
    out = []
    for k, (curve, to_centre) in enumerate(zip(curves, centre, strict=True)):
        if bool(to_centre) not in fitted:
            back = edges.turned(curve, -float(angles[k]))
            fitted[bool(to_centre)] = _fit(back, tol)
        spline, error = fitted[bool(to_centre)]
        control = edges.turned(spline.c, float(angles[k]))
        out.append(EndEdgeFit(k, BSpline(spline.t, control, DEGREE), error))
    return out
