"""Benchmark: the default design to a STEP file (B-rep build + OCC checks + XCAF + write).

The end ground (the default) and, for comparison, the swept body unground (``--unground``).
Every run uses a fresh design (the helix angle moved by 0.001° per run), so no cached section
or profile is reused; medians of the runs. Target: STEP of the default design <= 3 s.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from endmill_gui.cad import body, exchange
from endmill_gui.model import ToolDesign


def main(repeats: int = 5) -> None:
    for end_cuts in (True, False):
        run(repeats, end_cuts)


def run(repeats: int, end_cuts: bool) -> None:
    """Time ``repeats`` builds and writes, ground (``end_cuts``) or not, and print them."""
    base = ToolDesign()
    build, step, iges, total = [], [], [], []
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "tool.step"
        for i in range(repeats + 1):
            d = base.with_changes(helix_angle=base.helix_angle + 1e-3 * (i + 1))
            t0 = time.perf_counter()
            solid = body.tool_solid(d, end_cuts=end_cuts)
            t1 = time.perf_counter()
            exchange.write_step(solid, path)
            t2 = time.perf_counter()
            exchange.write_iges(solid, path.with_suffix(".igs"))
            t3 = time.perf_counter()
            if i:  # the first run warms the imports and OCC's translators
                build.append(t1 - t0)
                step.append(t2 - t1)
                iges.append(t3 - t2)
                total.append(t2 - t0)
        size = path.stat().st_size
        iges_size = path.with_suffix(".igs").stat().st_size
    ms = {
        k: 1e3 * statistics.median(v)
        for k, v in (("build", build), ("step", step), ("iges", iges), ("total", total))
    }
    what = "ground  " if end_cuts else "unground"
    print(
        f"STEP default design {what} median {ms['total']:7.1f} ms (target 3000)  "
        f"build+checks {ms['build']:.1f} ms  write {ms['step']:.1f} ms  "
        f"{size / 1e6:.2f} MB  {len(solid.faces)} faces  volume {solid.volume:.2f} mm³"
    )
    print(f"IGES default design {what} write median {ms['iges']:7.1f} ms  {iges_size / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
