"""The whole tool as one OpenCascade solid with named faces (B-rep for STEP and IGES).

1. Faces: the B-spline patches of `faces` (fluted part exact in the profile direction) and of
   `neck` (the same sweep over the neck and a cap inside the shank), a planar tip face bounded
   by the fluted faces' lowest rows (a ball's faces close at the apex instead) and a planar
   face on the cap's top rows.
2. Sewing into one shell, then one solid, oriented outward: the sweep.
3. The solid of revolution of the neck's disk, the shank and the end face (`neck.meridian`),
   fused on with an OCC boolean, with a fuzzy value of `NECK_FUZZY` of the tolerance where
   the exact one fails; the face names follow the boolean's history (`_follow`).
4. Checks (`check`): BRepCheck valid, one solid, one shell, every edge on two faces (a
   degenerate edge at a ball's apex on one), positive volume.

5. The end ground (`end.grind`, when the design has end teeth): the end's cut volumes cut
   away below the tip zone's top (`booleans.cut_regions`), names through their history.
"""

from __future__ import annotations

import functools
from collections.abc import Generator
from dataclasses import dataclass

import numpy as np
from OCP.BRep import BRep_Tool
from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import (
    BRepBuilderAPI_MakeEdge,
    BRepBuilderAPI_MakeFace,
    BRepBuilderAPI_MakeSolid,
    BRepBuilderAPI_MakeWire,
    BRepBuilderAPI_Sewing,
)
from OCP.BRepCheck import BRepCheck_Analyzer
from OCP.BRepGProp import BRepGProp
from OCP.BRepPrimAPI import BRepPrimAPI_MakeRevol
from OCP.collections import (
    IndexedDataMap_TopoDS_Shape_List_TopoDS_Shape_TopTools_ShapeMapHasher as EdgeFaceMap,
)
from OCP.collections import List_TopoDS_Shape as ShapeList
from OCP.gp import gp_Ax1, gp_Dir, gp_Pnt
from OCP.GProp import GProp_GProps
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_SHELL, TopAbs_SOLID
from OCP.TopExp import TopExp, TopExp_Explorer
from OCP.TopoDS import TopoDS, TopoDS_Shape

from ..model.design.tool import ToolDesign
from ..model.end import geometry as end_geometry
from ..model.errors import DesignError
from ..model.mesh.body import END_FACE, NECK, REGION_NAMES, SHANK, TIP
from . import DEFAULT_TOLERANCE, TOLERANCE_RANGE, faces, neck, nurbs

SEWING_TOLERANCE = 1e-4  # mm: faces closer than this are sewn
# of the tolerance: the fuzzy value of the neck's fuse where the exact one fails (`build`)
NECK_FUZZY = 0.4
_VOLUME_EPS = 1e-7  # relative error of BRepGProp's adaptive integration per face (its fixed
# Gauss rule is 0.8 % off on the rational flute faces)


@dataclass(frozen=True)
class ToolSolid:
    """The tool's B-rep.

    Attributes
    ----------
    shape : TopoDS_Solid
        One closed solid, outward oriented, in mm.
    faces : list of TopoDS_Face
        Its faces.
    regions : list of int
        Region of each face (index into `mesh.body.REGION_NAMES`).
    names : list of str
        Name of each face (`faces.Patch.name`, ``"neck"`` (the disk), ``"shank"``, ``"tip"``,
        ``"end face"``), all different.
    tolerance : float
        Largest distance from the model's sections the faces were built for (mm).
    """

    shape: TopoDS_Shape
    faces: list
    regions: list[int]
    names: list[str]
    tolerance: float

    @functools.cached_property
    def volume(self) -> float:
        """Volume (mm³) by OCC's `BRepGProp`."""
        return volume(self.shape)


def _row_curve(patch: faces.Patch, row: int):
    weights = None if patch.weights is None else patch.weights[:, row]
    return nurbs.curve(patch.u, patch.poles[:, row], weights)


def _planar_face(patches: list[faces.Patch], row: int):
    """A planar face bounded by the iso-curves ``row`` (0 or -1) of ``patches``, in order."""
    wire = BRepBuilderAPI_MakeWire()
    for patch in patches:
        wire.Add(BRepBuilderAPI_MakeEdge(_row_curve(patch, row)).Edge())
    if not wire.IsDone():
        raise RuntimeError("OpenCascade could not close the wire of a planar face")
    maker = BRepBuilderAPI_MakeFace(wire.Wire(), True)
    if not maker.IsDone():
        raise RuntimeError("OpenCascade could not make a planar face")
    return maker.Face()


def shapes(shape, kind) -> list:
    """The sub-shapes of ``shape`` of one `TopAbs_ShapeEnum` kind, in explorer order."""
    out, explorer = [], TopExp_Explorer(shape, kind)
    while explorer.More():
        out.append(explorer.Current())
        explorer.Next()
    return out


def volume(shape, eps: float | None = _VOLUME_EPS) -> float:
    """Volume (mm³) of a shape by `BRepGProp`, adaptive to ``eps`` (None: fixed Gauss rule)."""
    props = GProp_GProps()
    if eps is None:
        BRepGProp.VolumeProperties_s(shape, props)
    else:
        BRepGProp.VolumeProperties_s(shape, props, eps)
    return props.Mass()


def sewn_solid(sewing, what: str) -> TopoDS_Shape:
    """The one shell ``sewing`` sews (its faces added) as a solid, oriented outward.

    `DesignError` saying ``what`` sewed several shells (or none).
    """
    sewing.Perform()
    shells = shapes(sewing.SewedShape(), TopAbs_SHELL)
    if len(shells) != 1:
        raise DesignError(f"{what} sewed {len(shells)} shells, not one closed shell", ())
    made = BRepBuilderAPI_MakeSolid(TopoDS.Shell(shells[0])).Solid()
    if volume(made, eps=None) < 0:
        made.Reverse()
    return made


def tool_solid(
    d: ToolDesign, tolerance: float = DEFAULT_TOLERANCE, end_cuts: bool = True
) -> ToolSolid:
    """The whole tool as one checked, named OCC solid (module docstring).

    Parameters
    ----------
    d : ToolDesign
    tolerance : float
        Largest distance (mm) of the faces from the model's sections, `TOLERANCE_RANGE`.
    end_cuts : bool
        Whether to grind the end (step 5; nothing to grind without end teeth); False gives
        the swept body with its flat or corner end, as the thesis's sections have it.

    Raises
    ------
    DesignError
        For a tolerance out of range, or if OCC's checks fail (`check`).
    """
    steps = build(d, tolerance, end_cuts)
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return done.value


def build(
    d: ToolDesign, tolerance: float = DEFAULT_TOLERANCE, end_cuts: bool = True
) -> Generator[tuple[float, str], None, ToolSolid]:
    """`tool_solid` step by step: yields (fraction done, what comes next), returns the solid.

    A caller that stops iterating (a cancelled export) leaves nothing behind.
    """
    lo, hi = TOLERANCE_RANGE
    if not (lo <= tolerance <= hi):
        raise DesignError(f"the CAD tolerance ({tolerance:g} mm) must be {lo:g} .. {hi:g} mm", ())
    # 1. faces
    yield 0.0, "Fitting the faces"
    fluted, pieces = faces.fluted_patches(d, tolerance)
    upper = neck.sweep_patches_above(d, pieces, tolerance)
    patches = fluted + upper
    built = []
    for i, p in enumerate(patches):
        if i % d.flutes == 0:
            yield 0.1 + 0.3 * i / len(patches), f"Making face {i + 1} of {len(patches)}"
        built.append((nurbs.face(p.u, p.v, p.poles, p.weights), p.region, p.name))
    if not d.is_ball:
        built.append((_planar_face(fluted, 0), TIP, REGION_NAMES[TIP]))
    built.append((_planar_face(upper, -1), NECK, "neck cap"))
    # 2. sewing, solid
    yield 0.4, f"Sewing {len(built)} faces"
    sewing = BRepBuilderAPI_Sewing(SEWING_TOLERANCE)
    for face, _, _ in built:
        sewing.Add(face)
    sweep = sewn_solid(sewing, "OpenCascade")
    named = [(TopoDS.Face(sewing.Modified(f)), region, name) for f, region, name in built]
    # 3. the revolution of disk and shank, fused on; names follow the boolean
    yield 0.5, "Fusing the neck's disk and the shank"
    revolved, revolved_named = _revolution(d, tolerance)
    try:
        fused, kept, regions, names = _neck_fuse(sweep, revolved, named + revolved_named)
    except DesignError:  # OCC found no intersection (seen: a 2-flute tapered ball, 2 solids)
        try:
            fused, kept, regions, names = _neck_fuse(
                sweep, revolved, named + revolved_named, NECK_FUZZY * tolerance
            )
        except DesignError as error:
            raise DesignError(
                f"OpenCascade could not fuse the neck's disk on the flutes ({error}); change the "
                "neck run-out length or the shank diameter a little, or export the mesh",
                _NECK_FIELDS,
            ) from error
    yield 0.7, "Checking the solid"
    result = ToolSolid(fused, kept, regions, names, tolerance)
    # 5. the end's cuts
    if end_cuts and end_geometry.has_end(d):
        from . import end  # it builds on this module's booleans and checks

        yield 0.8, "Grinding the end: land, clearance, gash"
        result = end.grind(result, d)
    return result


# what a designer moves when OpenCascade cannot fuse the neck: the disk's own fields
_NECK_FIELDS = ("neck_runout_length", "shank_diameter")


def _neck_fuse(sweep, revolved, named: list, fuzzy: float = 0.0):
    """The sweep and the revolution fused and checked: (solid, faces, regions, names).

    ``fuzzy`` (mm): OCC's fuzzy value (0: exact).
    """
    op, args, tools = BRepAlgoAPI_Fuse(), ShapeList(), ShapeList()
    args.Append(sweep)
    tools.Append(revolved)
    op.SetArguments(args)
    op.SetTools(tools)
    if fuzzy > 0.0:
        op.SetFuzzyValue(fuzzy)
    op.Build()
    fused = one_solid(op, "fuse the neck's disk on the sweep", "the neck's fuse")
    kept, regions, names = _follow(op, named)
    check(fused, expected_faces=len(kept))
    return fused, kept, regions, names


def one_solid(op, doing: str, what: str):
    """The one solid a boolean ``op`` made; `DesignError` if it failed or made several."""
    if not op.IsDone():
        raise DesignError(f"OpenCascade could not {doing}", ())
    solids = shapes(op.Shape(), TopAbs_SOLID)
    if len(solids) != 1:
        raise DesignError(f"{what} leaves {len(solids)} solids, not one", ())
    return solids[0]


def _revolution(d: ToolDesign, tolerance: float) -> tuple[TopoDS_Shape, list]:
    """The solid of revolution of the neck's disk, the shank and the end face, named.

    Its meridian (x, z) runs from a point on the axis below the disk's start up the cone to
    `neck.meridian`, along it, up the shank and back along the end face to the axis.
    """
    spline, rz = neck.meridian(d, tolerance)
    poles = np.column_stack([rz[:, 0], np.zeros(len(rz)), rz[:, 1]])
    r0, z0 = rz[0]

    def line(a, b):
        return BRepBuilderAPI_MakeEdge(gp_Pnt(a[0], 0, a[1]), gp_Pnt(b[0], 0, b[1])).Edge()

    shank, top = (d.shank_radius, d.neck_end), (d.shank_radius, d.shank_end)
    axis, start = (0.0, d.shank_end), (0.0, z0 - 0.5 * r0)  # a 63° cone into the core
    meridian = [
        (BRepBuilderAPI_MakeEdge(nurbs.curve(spline, poles)).Edge(), NECK, REGION_NAMES[NECK]),
        (line(shank, top), SHANK, REGION_NAMES[SHANK]),
        (line(top, axis), None, ""),  # the end face: OCC lists no face generated by it
        (line(axis, start), None, ""),  # the axis sweeps no face
        (line(start, (r0, z0)), NECK, "neck cone"),
    ]
    wire = BRepBuilderAPI_MakeWire()
    for i, (edge, region, name) in enumerate(meridian):
        wire.Add(edge)
        meridian[i] = (wire.Edge(), region, name)  # as it went in (vertices shared)
    face = BRepBuilderAPI_MakeFace(wire.Wire(), True).Face()
    revol = BRepPrimAPI_MakeRevol(face, gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)))
    named = []
    for edge, region, name in meridian:
        if region is not None:
            found = revol.Generated(edge)
            named.extend(
                (TopoDS.Face(f), region, name) for f in found if f.ShapeType() == TopAbs_FACE
            )
    rest = [
        f for f in shapes(revol.Shape(), TopAbs_FACE) if not any(f.IsSame(g) for g, _, _ in named)
    ]
    if len(rest) != 1:
        raise DesignError(f"OpenCascade revolved {len(named) + len(rest)} faces, not 4", ())
    named.append((TopoDS.Face(rest[0]), END_FACE, REGION_NAMES[END_FACE]))
    return revol.Shape(), named


def _follow(op, named: list) -> tuple[list, list[int], list[str]]:
    """Faces, regions and names of a boolean's result, following ``named`` (face, region, name).

    Deleted faces are dropped, a trimmed face keeps its name, a split one gets ``.1``, ``.2``...
    """
    kept, regions, names = [], [], []
    for face, face_region, name in named:
        if op.IsDeleted(face):
            continue
        pieces = list(op.Modified(face)) or [face]
        for k, piece in enumerate(pieces, start=1):
            kept.append(TopoDS.Face(piece))
            regions.append(face_region)
            names.append(name if len(pieces) == 1 else f"{name}.{k}")
    return kept, regions, names


def edge_face_counts(shape) -> np.ndarray:
    """Number of faces on each non-degenerate edge of ``shape`` (2 everywhere when closed)."""
    edge_faces = EdgeFaceMap()
    TopExp.MapShapesAndAncestors_s(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces)
    counts = []
    for i in range(1, edge_faces.Extent() + 1):
        edge = TopoDS.Edge(edge_faces.FindKey(i))
        if BRep_Tool.Degenerated_s(edge):
            continue
        counts.append(edge_faces.FindFromIndex(i).Size())
    return np.array(counts, dtype=int)


def check(shape, expected_faces: int | None = None) -> None:
    """Raise `DesignError` unless ``shape`` is one valid closed solid (module docstring, 3)."""
    problems = []
    if not BRepCheck_Analyzer(shape).IsValid():
        problems.append("BRepCheck finds it invalid")
    solids = len(shapes(shape, TopAbs_SOLID))
    if solids != 1:
        problems.append(f"{solids} solids")
    shells = len(shapes(shape, TopAbs_SHELL))
    if shells != 1:
        problems.append(f"{shells} shells")
    counts = edge_face_counts(shape)
    if (counts != 2).any():
        problems.append(f"{int((counts != 2).sum())} edges not shared by two faces")
    n_faces = len(shapes(shape, TopAbs_FACE))
    if expected_faces is not None and n_faces != expected_faces:
        problems.append(f"{n_faces} faces instead of {expected_faces}")
    if volume(shape, eps=None) <= 0:  # the sign: the Gauss rule is enough
        problems.append("no positive volume")
    if problems:
        raise DesignError("the CAD solid is not sound: " + ", ".join(problems), ())
