"""Benchmark: body_mesh of the default design, preview and full (medians of repeated runs)."""

from __future__ import annotations

import statistics
import time

from endmill_gui.model import ToolDesign, solid


def main(repeats: int = 21) -> None:
    d = ToolDesign()
    for quality in ("preview", "full"):
        solid.body_mesh(d, quality)  # warm the caches that depend only on the topology
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            mesh = solid.body_mesh(d, quality)
            times.append(time.perf_counter() - start)
        print(
            f"body_mesh default {quality:8s} median {statistics.median(times) * 1e3:6.2f} ms  "
            f"{len(mesh.points)} vertices  {len(mesh.triangles)} triangles  "
            f"{len(mesh.ring_z)} rings"
        )


if __name__ == "__main__":
    main()
