"""Benchmark: body meshes of the default design (medians of repeated runs).

The model's meshes (`solid.body_mesh`, preview and full), the same with the end ground
(`end_mesh.tool_mesh`: the tip zone minus the end's cut volumes) and the display meshes the
viewport draws (`render.mesh.display_mesh` + `display_polydata`: split by region, with
normals, end ground).
"""

from __future__ import annotations

import statistics
import time

from endmill_gui.model import ToolDesign, end_mesh, solid
from endmill_gui.render import mesh


def _median_ms(build, repeats: int) -> float:
    build()  # warm the caches that depend only on the topology
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        build()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


def main(repeats: int = 21) -> None:
    d = ToolDesign()
    for quality in ("preview", "full"):
        body = solid.body_mesh(d, quality)
        ms = _median_ms(lambda q=quality: solid.body_mesh(d, q), repeats)
        print(
            f"body_mesh default {quality:8s} median {ms:6.2f} ms  {len(body.points)} vertices  "
            f"{len(body.triangles)} triangles  {len(body.ring_z)} rings"
        )
    for quality in ("preview", "full"):
        body = end_mesh.tool_mesh(d, quality)
        ms = _median_ms(lambda q=quality: end_mesh.tool_mesh(d, q), repeats)
        print(
            f"tool_mesh default {quality:8s} median {ms:6.2f} ms  {len(body.points)} vertices  "
            f"{len(body.triangles)} triangles  (body_mesh + end cuts)"
        )
    for quality in ("preview", "full"):
        body = mesh.display_mesh(d, quality)
        ms = _median_ms(lambda q=quality: mesh.display_polydata(mesh.display_mesh(d, q)), repeats)
        print(
            f"display   default {quality:8s} median {ms:6.2f} ms  {len(body.triangles)} triangles"
            f"  {len(body.ring_z)} rings  (mesh + split + normals)"
        )


if __name__ == "__main__":
    main()
