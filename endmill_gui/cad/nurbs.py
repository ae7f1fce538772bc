"""B-spline data in numpy and its OpenCascade counterparts (curves, surfaces, faces).

A `Spline` is one direction of a tensor-product B-spline: degree, distinct knots and their
multiplicities (OCC's form). Surfaces are built from a pole grid (nu, nv, 3) and optional
weights (nu, nv); two surfaces whose boundary rows have the same poles, weights and knots
meet exactly along that boundary.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
from OCP.collections import Array1_double, Array1_gp_Pnt, Array1_int, Array2_double, Array2_gp_Pnt
from OCP.Geom import Geom_BSplineCurve, Geom_BSplineSurface
from OCP.gp import gp_Pnt
from OCP.TopoDS import TopoDS_Face
from scipy.interpolate import BSpline, make_interp_spline

_KNOT_MERGE = 1e-12  # knots closer than this (relative to the span) are one knot


@dataclass(frozen=True)
class Spline:
    """One direction of a B-spline: ``degree``, distinct ``knots`` and ``mults``."""

    degree: int
    knots: np.ndarray
    mults: np.ndarray

    @classmethod
    def from_full(cls, degree: int, t: np.ndarray) -> Spline:
        """From a full (repeated) knot vector such as scipy's ``BSpline.t``."""
        span = t[-1] - t[0]
        knots, mults = [t[0]], [1]
        for value in t[1:]:
            if value - knots[-1] <= _KNOT_MERGE * span:
                mults[-1] += 1
            else:
                knots.append(value)
                mults.append(1)
        return cls(degree, np.array(knots), np.array(mults))

    @classmethod
    def bezier(cls, degree: int, pieces: int = 1) -> Spline:
        """``pieces`` Bézier pieces joined at the integer knots 1 .. pieces - 1 (C0)."""
        mults = np.full(pieces + 1, degree)
        mults[[0, -1]] = degree + 1
        return cls(degree, np.arange(pieces + 1, dtype=float), mults)


def interpolation(x: np.ndarray, y: np.ndarray, degree: int = 3) -> tuple[Spline, np.ndarray]:
    """Interpolating B-spline through ``y`` (len(x), ...) at increasing ``x`` (not-a-knot).

    Returns the spline and its coefficients (poles), shape (len(x), ...).
    """
    degree = min(degree, len(x) - 1)
    b = make_interp_spline(x, y, k=degree, axis=0)
    return Spline.from_full(degree, b.t), np.asarray(b.c)


def evaluate(spline: Spline, poles: np.ndarray, x) -> np.ndarray:
    """Values of the polynomial B-spline with these poles (n, ...) at ``x``."""
    full = np.repeat(spline.knots, spline.mults)
    return BSpline(full, poles, spline.degree, axis=0)(x)


def joined(parts: list[tuple[Spline, np.ndarray]]) -> tuple[Spline, np.ndarray]:
    """Clamped splines of one degree end to end (each starts where the previous ends) as one.

    The joints get knot multiplicity = degree (C0 in the parameter; the geometry is as smooth
    as the parts meet). Poles are concatenated, the shared end pole taken once.
    """
    first, poles = parts[0]
    knots, mults, all_poles = list(first.knots), list(first.mults), [poles]
    for spline, more in parts[1:]:
        mults[-1] = spline.degree
        knots.extend(spline.knots[1:])
        mults.extend(spline.mults[1:])
        all_poles.append(more[1:])
    return Spline(first.degree, np.array(knots), np.array(mults)), np.concatenate(all_poles)


def _array1(values, kind):
    out = kind(1, len(values))
    for i, v in enumerate(values, start=1):
        out.SetValue(i, v)
    return out


def _points1(poles: np.ndarray) -> Array1_gp_Pnt:
    out = Array1_gp_Pnt(1, len(poles))
    for i, p in enumerate(poles.tolist(), start=1):
        out.SetValue(i, gp_Pnt(*p))
    return out


def curve(spline: Spline, poles: np.ndarray, weights: np.ndarray | None = None):
    """A `Geom_BSplineCurve` from poles (n, 3) and optional weights (n,)."""
    knots = _array1(spline.knots.tolist(), Array1_double)
    mults = _array1([int(m) for m in spline.mults], Array1_int)
    if weights is None:
        return Geom_BSplineCurve(_points1(poles), knots, mults, spline.degree)
    w = _array1(np.asarray(weights, float).tolist(), Array1_double)
    return Geom_BSplineCurve(_points1(poles), w, knots, mults, spline.degree)


def surface(u: Spline, v: Spline, poles: np.ndarray, weights: np.ndarray | None = None):
    """A `Geom_BSplineSurface` from a pole grid (nu, nv, 3) and optional weights (nu, nv)."""
    nu, nv = poles.shape[:2]
    grid = Array2_gp_Pnt(1, nu, 1, nv)
    for i, row in enumerate(poles.tolist(), start=1):
        for j, p in enumerate(row, start=1):
            grid.SetValue(i, j, gp_Pnt(*p))
    args = [
        _array1(u.knots.tolist(), Array1_double),
        _array1(v.knots.tolist(), Array1_double),
        _array1([int(m) for m in u.mults], Array1_int),
        _array1([int(m) for m in v.mults], Array1_int),
        u.degree,
        v.degree,
    ]
    if weights is None:
        return Geom_BSplineSurface(grid, *args)
    w = Array2_double(1, nu, 1, nv)
    for i, row in enumerate(np.asarray(weights, float).tolist(), start=1):
        for j, value in enumerate(row, start=1):
            w.SetValue(i, j, value)
    return Geom_BSplineSurface(grid, w, *args)


def face(u: Spline, v: Spline, poles: np.ndarray, weights=None, tol: float = 1e-7) -> TopoDS_Face:
    """The whole B-spline surface as a face; a boundary row that is one point degenerates."""
    maker = BRepBuilderAPI_MakeFace(surface(u, v, poles, weights), tol)
    if not maker.IsDone():
        raise RuntimeError(f"OpenCascade could not make a face ({maker.Error()})")
    return maker.Face()
