"""No sliver faces in the STEP solid: every face of every preset's B-rep is at least 1e-3 mm².

A face below that is a strip or a chip the end's cut planes leave between them (an unground
strip of the tip plane, a gash face ending inside a fraction of a micrometre), which a CAM
system or a mesher downstream trips on. Areas from OpenCascade's own surface integral
(`BRepGProp.SurfaceProperties_s`), independent of the model.

The end's cut planes are laid so that no such strip can exist: the column about the axis
(`end.sizes.WEB`) wide enough for its walls (about W² in area), the centre holes' sides
chords from the edge's end.
"""

from __future__ import annotations

import pytest
from OCP.BRepGProp import BRepGProp
from OCP.GProp import GProp_GProps
from probes import tool_solid

from endmill_gui.model import ToolDesign

SMALLEST = 1e-3  # mm²
NAMES = ToolDesign.preset_names()


def face_area(face) -> float:
    """Area (mm²) of an OCC face."""
    props = GProp_GProps()
    BRepGProp.SurfaceProperties_s(face, props)
    return props.Mass()


def small_faces(name: str) -> dict[str, float]:
    """The faces of preset ``name``'s solid below `SMALLEST`, by name, and their areas."""
    solid = tool_solid(ToolDesign.preset(name))
    areas = {n: face_area(f) for n, f in zip(solid.names, solid.faces, strict=True)}
    return {n: a for n, a in areas.items() if a < SMALLEST}


@pytest.mark.parametrize("name", NAMES)
def test_every_face_is_at_least_a_thousandth_of_a_square_millimetre(name):
    assert small_faces(name) == {}


def test_the_area_is_the_surface_integral_of_a_known_face():
    """The probe itself: a box's faces (OCC primitive) have their closed-form areas."""
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    explorer = TopExp_Explorer(BRepPrimAPI_MakeBox(1.0, 0.02, 0.03).Shape(), TopAbs_FACE)
    areas = []
    while explorer.More():
        areas.append(face_area(TopoDS.Face(explorer.Current())))
        explorer.Next()
    assert sorted(areas) == pytest.approx(sorted([6e-4] * 2 + [0.02] * 2 + [0.03] * 2))
