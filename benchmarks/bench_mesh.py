"""Benchmark: body meshes of the default design (medians of repeated runs, wall clock).

The model's meshes (`solid.body_mesh`, preview and full), the same with the end ground
(`end_mesh.tool_mesh`: the tip zone minus the end's cut volumes), the display meshes the
viewport draws (`render.mesh.display_mesh` + `display_polydata`: split by region, with normals,
end ground) and the end cutting edges (`end_geometry.end_edges`).

"drag" runs build a new design each time (the helix angle stepped by 0.01°, as a slider drag
does: nothing cached by design helps, only what depends on the cut planes alone); "same" runs
rebuild one design (caches by design warm). The CPU time of the process is printed beside the
wall clock: on a shared machine it is the steadier figure.
"""

from __future__ import annotations

import os
import statistics
import time

from endmill_gui.model import ToolDesign, end_geometry, end_mesh, solid
from endmill_gui.render import mesh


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


def _line(label: str, build, designs: dict, note: str) -> None:
    parts = []
    for kind, ds in designs.items():
        wall, cpu = _medians(build, ds)
        parts.append(f"{kind} {wall:6.2f} ms (cpu {cpu:6.2f})")
    print(f"{label:28s} {'  '.join(parts)}  {note}")


def main(repeats: int = 21) -> None:
    d = ToolDesign()
    designs = {
        "drag": [
            d.with_changes(helix_angle=d.helix_angle + 0.01 * (i + 1)) for i in range(repeats)
        ],
        "same": [d] * repeats,
    }
    print(f"load average {os.getloadavg()[0]:.2f}")
    for quality in ("preview", "full"):
        body = solid.body_mesh(d, quality)
        _line(
            f"body_mesh {quality}",
            lambda x, q=quality: solid.body_mesh(x, q),
            designs,
            f"{len(body.triangles)} triangles, {len(body.ring_z)} rings",
        )
    for quality in ("preview", "full"):
        body = end_mesh.tool_mesh(d, quality)
        _line(
            f"tool_mesh {quality}",
            lambda x, q=quality: end_mesh.tool_mesh(x, q),
            designs,
            f"{len(body.triangles)} triangles (body_mesh + end cuts)",
        )
    for quality in ("preview", "full"):
        body = mesh.display_mesh(d, quality)
        _line(
            f"display {quality}",
            lambda x, q=quality: mesh.display_polydata(mesh.display_mesh(x, q)),
            designs,
            f"{len(body.triangles)} triangles (mesh + split + normals)",
        )
    _line("end_edges", end_geometry.end_edges, designs, "40 points per tooth")


if __name__ == "__main__":
    main()
