"""Benchmark: body meshes of the default design and the window's frame pieces, medians of wall
time (CPU time for the worker processes' jobs) over new designs (the helix stepped, as a
drag) and over one design repeated.

The model's meshes (`mesh.body.sweep`: the rings alone; `mesh.body.body_mesh`, preview and full),
the same with the end ground (`mesh.ground.tool_mesh`: the tip zone minus the end's cut volumes),
the display meshes the viewport draws (`render.mesh.display_mesh` + `display_polydata`: split by
region, with normals, end ground), the end cutting edges (`end.cutting_edges`) and the pieces
of the window's preview frame (`render.scene.scene_data` at preview, which
`work.frame_parts.frame_parts` builds in the frames process: display mesh, its arrays, the edges'
polylines, the section outline).

Last, the worker processes' own figures: `frame_parts` and its two halves (`body_part`,
`outline_part`, which the window computes in two processes at once) at preview and full (the
full frame without `along_z`, which bench_end_sections times) and the bytes a frame's arrays
carry to the UI (`worker_process.Parcel`'s shared memory).

"drag" runs build a new design each time (the helix angle stepped by 0.01°, as a slider drag
does: nothing cached by design helps, only what depends on the cut planes alone); "same" runs
rebuild one design (caches by design warm). The CPU time of the process is printed beside the
wall clock: on a shared machine it is the steadier figure.

Targets: `mesh.ground.tool_mesh` of a new design (drag) <= 15 ms at preview, <= 60 ms at full.
"""

from __future__ import annotations

import os
import pickle
import statistics
import time
from unittest import mock

from figures import Figures

from endmill_gui.gui.rebuild import EDGE_SAMPLES
from endmill_gui.model import ToolDesign
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.render import mesh, scene
from endmill_gui.work import frame_parts

PREVIEW_EDGE_POINTS = EDGE_SAMPLES["preview"]  # points per side cutting edge in a preview


def _medians(build, designs) -> tuple[float, float]:
    """Median wall-clock and CPU milliseconds of ``build(d)`` over ``designs``."""
    build(designs[0])  # warm the caches that depend only on the topology
    wall, cpu = [], []
    for d in designs:
        start, start_cpu = time.perf_counter(), time.process_time()
        build(d)
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3


TOOL_MESH_TARGETS_MS = {"preview": 15.0, "full": 60.0}  # tool_mesh of a new design (drag)


def _line(figures: Figures, label: str, build, designs: dict, note: str, target=None) -> None:
    """Print and record the wall-clock median of ``build`` per kind of ``designs``.

    ``target`` (ms) is that of the "drag" runs (new designs).
    """
    parts = []
    for kind, ds in designs.items():
        wall, cpu = _medians(build, ds)
        aim = target if kind == "drag" else None
        figures.add(f"{label.strip()}, {kind}", wall, "ms", "median", aim)
        parts.append(f"{kind} {wall:6.2f} ms (cpu {cpu:6.2f})")
    aim = f"  (drag target <= {target:g} ms)" if target is not None else ""
    print(f"{label:28s} {'  '.join(parts)}  {note}{aim}")


def main(repeats: int = 21) -> Figures:
    """Print the meshes' timings; return them."""
    figures = Figures()
    d = ToolDesign()
    designs = {
        "drag": [
            d.with_changes(helix_angle=d.helix_angle + 0.01 * (i + 1)) for i in range(repeats)
        ],
        "same": [d] * repeats,
    }
    print(f"load average {os.getloadavg()[0]:.2f}")

    def display(x, q):
        return mesh.display_polydata(mesh.display_mesh(x, q))

    builders = (  # name, what is timed, the mesh it makes, what that is
        ("sweep", solid.sweep, solid.body_mesh, "levels and rings only"),
        ("body_mesh", solid.body_mesh, solid.body_mesh, "swept body"),
        ("tool_mesh", end_mesh.tool_mesh, end_mesh.tool_mesh, "body_mesh + end cuts"),
        ("display", display, mesh.display_mesh, "mesh + split + normals"),
    )
    for name, build, shape, note in builders:
        for quality in ("preview", "full"):
            body = shape(d, quality)
            _line(
                figures,
                f"{name} {quality}",
                lambda x, q=quality, b=build: b(x, q),
                designs,
                f"{len(body.triangles)} triangles, {len(body.ring_z)} rings ({note})",
                TOOL_MESH_TARGETS_MS[quality] if build is end_mesh.tool_mesh else None,
            )
    _line(figures, "end_edges", cutting_edges.end_edges, designs, "40 points per tooth")
    preview = mesh.display_mesh(d, "preview")
    z = d.flute_end / 2
    pieces = (  # the preview frame's scene and its pieces
        ("scene_data preview", lambda x: scene.scene_data(x, "preview", z, PREVIEW_EDGE_POINTS),
         "the whole scene of a preview frame"),
        ("  display_polydata", lambda x: mesh.display_polydata(preview),
         f"split + normals of {len(preview.triangles)} triangles"),
        ("  edges_polydata", lambda x: mesh.edges_polydata(x, PREVIEW_EDGE_POINTS),
         "side and end cutting edges"),
        ("  section_polydata", lambda x: mesh.section_polydata(x, z), "outline at L_c / 2"),
    )  # fmt: skip
    for name, build, note in pieces:
        _line(figures, name, build, designs, note)
    _frame_lines(figures, d, designs)
    return figures


def _frame_bytes(parts: frame_parts.FrameParts) -> int:
    """Bytes of the arrays `worker_process.Parcel` puts in shared memory for ``parts``."""
    buffers = []
    pickle.dumps(parts, protocol=5, buffer_callback=buffers.append)
    return sum(b.raw().nbytes for b in buffers)


def _frame_lines(figures: Figures, d, designs: dict) -> None:
    """`frame_parts` and its halves at preview and full (without `along_z`), CPU, and bytes.

    The window computes the halves (`body_part` in the frames process, `outline_part` in the
    outlines process) beside each other: its wait is the longer of the two.
    """
    z = d.flute_end / 2
    for quality in ("preview", "full"):
        jobs = {
            "frame_parts": lambda x, q=quality: frame_parts.frame_parts(x, q, z),
            "  body_part": lambda x, q=quality: frame_parts.body_part(x, q),
            "  outline_part": lambda x, q=quality: frame_parts.outline_part(x, q, z),
        }
        for name, job in jobs.items():
            cpu = {}
            # the full frame's along_z left out (bench_end_sections times it)
            with mock.patch.object(frame_parts, "along_z", return_value=None):
                for kind, ds in designs.items():
                    job(ds[0])  # warm
                    times = []
                    for x in ds:
                        start = time.process_time()
                        job(x)
                        times.append(time.process_time() - start)
                    cpu[kind] = (min(times) * 1e3, statistics.median(times) * 1e3)
            label = f"{name} " + ("preview" if quality == "preview" else "full - along_z")
            for kind, (_, median) in cpu.items():
                figures.add(f"{label.strip()}, {kind}, CPU", median, "ms", "median of CPU time")
            parts = "  ".join(
                f"{k} cpu min {a:6.2f} median {b:6.2f} ms" for k, (a, b) in cpu.items()
            )
            print(f"{label:28s} {parts}")
        size = _frame_bytes(frame_parts.frame_parts(d, quality, z))
        figures.add(f"arrays per {quality} frame", size / 1e6, "MB", "size")
        print(f"{'':28s} {size / 1e6:.2f} MB of arrays per {quality} frame")


if __name__ == "__main__":
    main().write()
