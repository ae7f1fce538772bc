"""The ground end in the B-rep: the end's cut volumes as OCC solids, cut from the tool.

Each `end.geometry.Cut` (none for a ball end) becomes a planar convex polyhedron
(`cut_solid`); all are fused into one tool (`end_tool`; cut one region at a time, the land
cuts leave the gash sectors meeting along the axis, an edge on six faces) and cut away in
one boolean below the tip zone's top (`grind`, `body.cut_regions` with ``below``), with
fallbacks where OCC's boolean fails (`grind`). A face's
region follows its cut's kind (`mesh.ground.REGION_OF_KIND`) through the booleans' history:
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

from ..model.design.tool import ToolDesign
from ..model.end import geometry as end_geometry
from ..model.errors import DesignError
from ..model.mesh import ground as end_mesh
from .body import SEWING_TOLERANCE, ToolSolid, sewn_solid, shapes
from .booleans import cut_regions

SPLIT_MARGIN = 0.01  # the split plane's height above `end.geometry.zone_top`, a fraction of D
FUZZY_SHARE = 0.01  # of the solid's tolerance: the last way's fuzzy value (`grind`)


def cut_solid(c: end_geometry.Cut) -> TopoDS_Shape | None:
    """A `end.geometry.Cut` as a closed OCC solid of planar faces (mm), ``None`` if flat.

    Its corners are `mesh.ground.cut_vertices` (merged closer than 1e-7 mm); a face per plane
    that holds three or more of them (once for a plane given twice), its corners ordered by
    angle around their centroid.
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
    n_faces, seen = 0, []
    for normal, offset in zip(c.normals, c.offsets, strict=True):
        on = pts[np.abs(pts @ normal - offset) <= scale]
        # one face per plane: a plane given twice (the column's wall x' >= 0 and the mid-gap
        # plane of two teeth without a web) would be sewn twice, a shell of its own
        twice = any(normal @ n > 1.0 - 1e-12 and abs(offset - b) <= scale for n, b in seen)
        if len(on) < 3 or twice:
            continue
        seen.append((normal, offset))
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


def cut_solids(d: ToolDesign) -> list[tuple[TopoDS_Shape, int]]:
    """The end's cuts as OCC solids (`cut_solid`, the flat ones left out), with their regions.

    Neighbours share their mid-gap planes exactly (`end.geometry.cuts` with no overlap).
    """
    exact = end_geometry.cuts(d, overlap=0.0)
    made = [(cut_solid(c), end_mesh.REGION_OF_KIND[c.kind]) for c in exact]
    made = [(s, r) for s, r in made if s is not None]
    if not made:
        raise DesignError("the end's cuts are all flat", ())
    return made


def end_tool(
    d: ToolDesign, made: list[tuple[TopoDS_Shape, int]] | None = None
) -> tuple[TopoDS_Shape, list]:
    """The end's cuts fused into one OCC shape (mm), and (face, region) of its faces.

    Every face of the fused shape comes from a cut, whose kind gives its region
    (`mesh.ground.REGION_OF_KIND`); a piece of a cut's face is listed with that face's region.
    ``made``: the cuts' solids when `cut_solids` has made them already.
    """
    made = cut_solids(d) if made is None else made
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


# what a designer moves when OpenCascade cannot grind the end: the end's own planes
_GRIND_FIELDS = (
    "gash_depth_ratio", "long_gash_depth_ratio", "gash_angle", "gash_rake_angle",
    "end_relief_angle", "end_clearance_angle", "end_land_ratio", "dish_angle",
)  # fmt: skip


def grind(solid: ToolSolid, d: ToolDesign) -> ToolSolid:
    """``solid`` (the swept tool of ``d``) with its end ground: the cuts cut away, checked.

    OCC's boolean is tried in these ways, each the fallback of the one before, until one
    gives a sound solid (`body.check`):

    1. the fused cuts (`end_tool`) on the tip zone alone (`cut_regions` with ``below``);
    2. the fused cuts on the whole solid (seen: 2 flutes, a 0.17° gash rake, ten free edges
       where the gash face meets the rake face on the tip part; about three times slower);
    3. and 4. the cuts as separate tools in one boolean, on the tip zone, then on the whole
       solid (seen: a 2-flute end whose land and clearance share a mid-gap plane; OCC loses
       the flute's intersection with their merged face there and cuts nothing);
    5. the fused cuts on the whole solid with a fuzzy value of `FUZZY_SHARE` of the solid's
       tolerance.

    ``solid`` itself when the design has no end teeth.

    Raises
    ------
    DesignError
        When no way gives a sound solid, naming the end's fields to move (``.fields``).
    """
    if not end_geometry.cuts(d):
        return solid
    made = cut_solids(d)
    below = end_geometry.zone_top(d) + SPLIT_MARGIN * d.diameter
    fused = end_tool(d, made)
    separate = _separate(made)
    ways = (
        (fused, {"below": below}),
        (fused, {}),
        (separate, {"below": below}),
        (separate, {}),
        (fused, {"fuzzy": FUZZY_SHARE * solid.tolerance}),
    )
    for tool, options in ways:
        try:
            return cut_regions(solid, *tool, **options)
        except DesignError as error:
            last = error
    raise DesignError(
        f"OpenCascade could not grind the end into a sound solid in any of {len(ways)} ways "
        f"(the last: {last}); move the dish angle, the gash depth, gash angle or gash rake or "
        "the end's relief angles a little, or export the unground body",
        _GRIND_FIELDS,
    )


def _separate(made: list[tuple[TopoDS_Shape, int]]) -> tuple[list, list]:
    """The cuts' solids as a list of separate tools, and (face, region) of their faces."""
    return [s for s, _ in made], [(f, r) for s, r in made for f in shapes(s, TopAbs_FACE)]
