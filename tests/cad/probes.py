"""Independent probes of an OCC shape: its section by a plane z = const, sampled."""

from __future__ import annotations

import numpy as np
from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.BRepAlgoAPI import BRepAlgoAPI_Section
from OCP.GCPnts import GCPnts_UniformAbscissa
from OCP.gp import gp_Dir, gp_Pln, gp_Pnt
from OCP.TopAbs import TopAbs_EDGE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS


def section_points(shape, z: float, spacing: float = 2e-3) -> np.ndarray:
    """Points (N, 2) every ``spacing`` mm along the curves where the plane z cuts ``shape``."""
    cut = BRepAlgoAPI_Section(shape, gp_Pln(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)))
    cut.Build()
    out = []
    explorer = TopExp_Explorer(cut.Shape(), TopAbs_EDGE)
    while explorer.More():
        curve = BRepAdaptor_Curve(TopoDS.Edge(explorer.Current()))
        sampler = GCPnts_UniformAbscissa(curve, spacing)
        for i in range(1, sampler.NbPoints() + 1):
            p = curve.Value(sampler.Parameter(i))
            out.append((p.X(), p.Y(), p.Z()))
        explorer.Next()
    pts = np.array(out).reshape(-1, 3)
    return pts[:, :2]


def distance_to_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Distance (mm) of each point (N, 2) to the closed polygon (M, 2)."""
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    ab = b - a
    out = np.empty(len(points))
    for start in range(0, len(points), 2048):
        p = points[start : start + 2048, None, :]
        t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
        out[start : start + 2048] = np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(1)
    return out


def polygon_area(points: np.ndarray) -> float:
    """Shoelace area of a closed polygon (M, 2)."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
