"""The ground end in the B-rep: the end's cut volumes as OCC solids, cut from the tool.

Each `end_geometry.Cut` (none for a ball end) becomes a planar convex polyhedron
(`cut_solid`); all are fused into one tool (`end_tool`; cut one region at a time, the land
cuts leave the gash sectors meeting along the axis, an edge on six faces) and cut away in
one boolean below the tip zone's top (`grind`, `body.cut_regions` with ``below``). A face's
region follows its cut's kind (`end_mesh.REGION_OF_KIND`) through the booleans' history:
trimmed faces keep their names, the faces the cuts leave get their region's name (``end
land 1``, ``gash 2``, ...).
"""

from __future__ import annotations

import numpy as np
from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeFace,
    BRepBuilderAPI_MakePolygon,
    BRepBuilderAPI_Sewing,
)
from OCP.collections import List_TopoDS_Shape as ShapeList
from OCP.gp import gp_Pnt
from OCP.TopAbs import TopAbs_FACE
from OCP.TopoDS import TopoDS_Shape

from ..model import end_geometry, end_mesh
from ..model.design import ToolDesign
from ..model.errors import DesignError
from .body import SEWING_TOLERANCE, ToolSolid, sewn_solid, shapes
from .booleans import cut_regions

SPLIT_MARGIN = 0.01  # the split plane's height above `end_geometry.zone_top`, a fraction of D


def cut_solid(c: end_geometry.Cut) -> TopoDS_Shape | None:
    """A `end_geometry.Cut` as a closed OCC solid of planar faces (mm), ``None`` if flat.

    Its corners are `end_mesh.cut_vertices` (merged closer than 1e-7 mm); a face per plane
    that holds three or more of them, its corners ordered by angle around their centroid.
    Neighbouring cuts share their planes exactly, which OCC's booleans take well (grown
    cuts, overlapping in slabs of 1e-5 mm, break them).
    """
    corners = end_mesh.cut_vertices(c)
    if len(corners) < 4:
        return None
    unique: list[np.ndarray] = []
    for p in corners:
        if not any(np.linalg.norm(p - q) < 1e-7 for q in unique):
            unique.append(p)
    pts = np.array(unique)
    scale = 1e-7 * (1.0 + np.abs(c.offsets).max())
    sewing = BRepBuilderAPI_Sewing(SEWING_TOLERANCE)
    n_faces = 0
    for normal, offset in zip(c.normals, c.offsets, strict=True):
        on = pts[np.abs(pts @ normal - offset) <= scale]
        if len(on) < 3:
            continue
        centre = on.mean(axis=0)
        e1 = on[np.argmax(np.linalg.norm(on - centre, axis=1))] - centre
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(normal, e1)
        rel = on - centre
        ring = on[np.argsort(np.arctan2(rel @ e2, rel @ e1))]  # counter-clockwise about n
        polygon = BRepBuilderAPI_MakePolygon()
        for x, y, z in ring:
            polygon.Add(gp_Pnt(float(x), float(y), float(z)))
        polygon.Close()
        maker = BRepBuilderAPI_MakeFace(polygon.Wire(), True)
        if maker.IsDone():
            sewing.Add(maker.Face())
            n_faces += 1
    if n_faces < 4:
        return None
    return sewn_solid(sewing, f"an end cut ({c.kind})")


def end_tool(d: ToolDesign) -> tuple[TopoDS_Shape, list]:
    """The end's cuts fused into one OCC shape (mm), and (face, region) of its faces.

    Every face of the fused shape comes from a cut, whose kind gives its region
    (`end_mesh.REGION_OF_KIND`); a piece of a cut's face is listed with that face's region.
    """
    exact = end_geometry.cuts(d, overlap=0.0)  # neighbours share their mid-gap planes exactly
    made = [(cut_solid(c), end_mesh.REGION_OF_KIND[c.kind]) for c in exact]
    made = [(s, r) for s, r in made if s is not None]
    if not made:
        raise DesignError("the end's cuts are all flat", ())
    face_regions = [(f, r) for s, r in made for f in shapes(s, TopAbs_FACE)]
    if len(made) == 1:
        return made[0][0], face_regions
    args, rest = ShapeList(), ShapeList()
    args.Append(made[0][0])
    for s, _ in made[1:]:
        rest.Append(s)
    op = BRepAlgoAPI_Fuse()
    op.SetArguments(args)
    op.SetTools(rest)
    op.Build()
    if not op.IsDone():
        raise DesignError("OpenCascade could not fuse the end's cuts", ())
    pieces = [(p, r) for f, r in face_regions for p in op.Modified(f)]
    return op.Shape(), face_regions + pieces


def grind(solid: ToolSolid, d: ToolDesign) -> ToolSolid:
    """``solid`` (the swept tool of ``d``) with its end ground: `end_tool` cut away, checked.

    Only the tip zone takes part (`cut_regions` with ``below``); for the rare design where
    OCC's boolean on that part leaves a face out (seen: 2 flutes, a 0.17° gash rake, ten
    free edges where the gash face meets the rake face) the whole solid is cut instead,
    about three times slower. ``solid`` itself when the design has no end teeth.
    """
    if not end_geometry.cuts(d):
        return solid
    tool, face_regions = end_tool(d)
    below = end_geometry.zone_top(d) + SPLIT_MARGIN * d.diameter
    try:
        return cut_regions(solid, tool, face_regions, below=below)
    except DesignError:
        return cut_regions(solid, tool, face_regions)
