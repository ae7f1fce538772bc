"""What a frame of the window is made of, computed in two worker processes at once.

`frame_parts` is a pure function of an immutable `ToolDesign` snapshot (plus the quality and
the section height) that returns plain arrays and small records (`FrameParts`), which pickle.
The window computes it in two halves, each in a worker process of its own (`jobs`), away from
the UI thread's interpreter lock and beside each other: `body_part` (the display body: the
sweep, the end's boolean, the split and the normals) in the "frames" lane and `outline_part`
(the edges, the envelope, the section and its properties, the curves along z) in the
"outlines" lane; `assemble` joins them. The UI process only wraps the arrays into PolyData
(`rebuild.Frame.from_parts`). Nothing here imports Qt or PyVista (an import-linter
contract).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model import ToolDesign, inertia
from ..model.edges import curves as edges
from ..model.section import cut as section
from ..model.section import flute
from ..render import arrays
from ..render.arrays import SceneArrays

ALONG_Z_SAMPLES = 400
EDGE_SAMPLES = {"preview": 120, "full": 400}


@dataclass(frozen=True)
class FrameParts:
    """`rebuild.Frame` but its PolyData: see there for the fields (tool frame, mm).

    ``scene`` holds the viewport's arrays (`render.arrays.SceneArrays`); ``seconds`` is the
    time the worker processes spent: the longer of the two halves (`assemble`).
    """

    design: ToolDesign
    quality: str
    z: float
    scene: SceneArrays
    section: np.ndarray
    properties: Any
    placement: tuple[float, float] | None
    along_z: dict[str, np.ndarray] | None
    seconds: float


def placement_at(d: ToolDesign, z: float) -> tuple[float, float] | None:
    """(S, ψ) of the fluted section at ``z``: the tip of tooth 0 is S·R_K at angle ψ."""
    if not d.tip_z <= z <= d.flute_end:
        return None
    x, y, _ = edges.edge_points(d, [max(z, d.tip_z + 1e-9)])[0]
    return math.hypot(x, y) / d.reference_radius, math.atan2(y, x)


def placement_matrix(placement: tuple[float, float]) -> np.ndarray:
    """(2, 2) matrix S·R(ψ) that carries reference-profile points to the section (eq. 4.37)."""
    scale, turn = placement
    c, s = math.cos(turn), math.sin(turn)
    return scale * np.array([[c, -s], [s, c]])


def reference_profile_at(d: ToolDesign, placement: tuple[float, float]) -> dict:
    """Points A-F and P1-P6 of tooth 0's gap carried to a section: name -> (2,) ndarray."""
    rot = placement_matrix(placement)
    prof = flute.profile(d)
    return {k: rot @ v for k, v in {**prof.points, **prof.control}.items()}


def to_reference(placement: tuple[float, float], xy) -> np.ndarray:
    """Inverse of `reference_profile_at` for one point: section coordinates -> reference."""
    return np.linalg.solve(placement_matrix(placement), np.asarray(xy, dtype=float))


def along_z(d: ToolDesign) -> dict[str, np.ndarray]:
    """``"z"``, ``"area"`` (mm²) and ``"ix" "iy" "i1" "i2" "approx"`` (mm⁴) at 400 heights."""
    z = np.linspace(d.tip_z, d.shank_end, ALONG_Z_SAMPLES)
    z[0] = d.tip_z + 1e-6 * max(1.0, d.corner_radius)  # a ball tip's section is a point
    records = inertia.along_z(d, z)
    out = {"z": z}
    for name in ("area", "ix", "iy", "i1", "i2"):
        out[name] = np.asarray(records[name], dtype=float)
    out["approx"] = np.asarray(inertia.effective_radius_approximation(d, z), dtype=float)
    return out


@dataclass(frozen=True)
class BodyPart:
    """`body_part`: the display body's arrays and the seconds they took."""

    body: arrays.BodyArrays
    seconds: float


@dataclass(frozen=True)
class OutlinePart:
    """`outline_part`: `FrameParts` but the body (see there), and the seconds it took."""

    z: float
    lines: arrays.LineArrays
    section: np.ndarray
    properties: Any
    placement: tuple[float, float] | None
    along_z: dict[str, np.ndarray] | None
    seconds: float


def body_part(d: ToolDesign, quality: str) -> BodyPart:
    """The display body of ``d``'s frame at ``quality`` (`render.arrays.body_arrays`)."""
    start = time.perf_counter()
    body = arrays.body_arrays(d, quality)
    return BodyPart(body, time.perf_counter() - start)


def outline_part(d: ToolDesign, quality: str, z: float) -> OutlinePart:
    """Everything of ``d``'s frame at ``quality`` but the body, with the section at ``z`` (mm).

    ``z`` is clipped to the tool. A preview leaves ``along_z`` out (the curves along z follow
    on the full frame).
    """
    start = time.perf_counter()
    z = min(max(z, d.tip_z), d.shank_end)
    polygon = section.polygon_at(d, z if z > d.tip_z else d.tip_z + 1e-6)
    return OutlinePart(
        z=z,
        lines=arrays.line_arrays(d, z, EDGE_SAMPLES[quality]),
        section=polygon,
        properties=section.properties(polygon),
        placement=placement_at(d, z),
        along_z=along_z(d) if quality == "full" else None,
        seconds=time.perf_counter() - start,
    )


def assemble(body: BodyPart, outline: OutlinePart) -> FrameParts:
    """The `FrameParts` of one design's `body_part` and `outline_part`."""
    return FrameParts(
        design=body.body.design,
        quality=body.body.quality,
        z=outline.z,
        scene=arrays.joined(body.body, outline.lines),
        section=outline.section,
        properties=outline.properties,
        placement=outline.placement,
        along_z=outline.along_z,
        seconds=max(body.seconds, outline.seconds),
    )


def frame_parts(d: ToolDesign, quality: str, z: float) -> FrameParts:
    """Everything of ``d``'s frame at ``quality`` with the section at ``z`` (mm, clipped).

    `assemble` of `body_part` and `outline_part`, computed one after the other.
    """
    return assemble(body_part(d, quality), outline_part(d, quality, z))
