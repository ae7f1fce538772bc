"""Benchmark: the ground ball end's meshes beside the default (flat, small corner) design's.

The same "drag" and "same" runs as `bench_mesh.py` (its `_line`), for the default design and
the ball preset: `end_mesh.tool_mesh` preview and full, and the cut volumes themselves
(`end_geometry.cuts`, the centre's and the flank pieces). A ball's cuts follow its edges, so a
helix drag rebuilds their union every frame (the default design's do not: their union is
cached by its planes). The ball's preview should cost at most about twice the default's.
"""

from __future__ import annotations

import os

from bench_mesh import _line

from endmill_gui.model import ToolDesign, end_geometry, end_mesh


def main(repeats: int = 21) -> None:
    print(f"load average {os.getloadavg()[0]:.2f}")
    for name in ("default", "ball"):
        d = ToolDesign.preset(name)
        designs = {
            "drag": [
                d.with_changes(helix_angle=d.helix_angle + 0.01 * (i + 1)) for i in range(repeats)
            ],
            "same": [d] * repeats,
        }
        for quality in ("preview", "full"):
            mesh = end_mesh.tool_mesh(d, quality)
            _line(
                f"{name} tool_mesh {quality}",
                lambda x, q=quality: end_mesh.tool_mesh(x, q),
                designs,
                f"{len(mesh.triangles)} triangles, {len(end_geometry.cuts(d))} cuts",
            )


if __name__ == "__main__":
    main()
