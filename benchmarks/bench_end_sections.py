"""Benchmark: the sections of the tip zone, clipped by the end's cuts (issues 11 and 12).

The window's along-z curves (`gui.rebuild._along_z`: `inertia.along_z` at 400 heights, of
which those below `end_geometry.zone_top` are clipped), the same without the end's cuts, the
cost of one clipped section (the difference over the clipped levels), and the Cutting dock's
`analyse` without torsion. "new design" runs step the helix angle by 0.01° each time, as a
drag does (the cuts, the tool beam and every cache by design are built again); "same" runs
repeat one design. Medians of wall clock, with the process's CPU time beside them.

Targets (quiet machine): a clipped section <= 0.3 ms, along_z of the window <= 25 ms,
analyse(default design, default Operation, torsion=False) <= 80 ms.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from endmill_gui.gui.rebuild import _along_z
from endmill_gui.mechanics import Operation, analyse
from endmill_gui.model import ToolDesign, end_geometry, inertia


def _medians(run, designs) -> tuple[float, float]:
    """Median wall-clock and CPU milliseconds of ``run(d)`` over ``designs``."""
    run(designs[0])  # warm what depends on nothing but the code
    wall, cpu = [], []
    for d in designs[1:]:
        start, start_cpu = time.perf_counter(), time.process_time()
        run(d)
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3


def main(repeats: int = 15) -> None:
    d = ToolDesign()
    new = [d.with_changes(helix_angle=d.helix_angle + 0.01 * (i + 1)) for i in range(repeats)]
    same = [d] * repeats
    z = _along_z(d)["z"]
    clipped = int((z < end_geometry.zone_top(d)).sum())
    print(f"load average {os.getloadavg()[0]:.2f}; {clipped} of {len(z)} window levels clipped")

    def cut(x):
        inertia.along_z(x, z)

    def uncut(x):
        inertia.along_z(x, z, end_cuts=False)

    for kind, ds in (("new design", new), ("same design", same)):
        wall, cpu = _medians(cut, ds)
        print(
            f"along_z, window's 400 levels, {kind:11s}: {wall:7.2f} ms (cpu {cpu:7.2f})  "
            "(target <= 25 ms)"
        )
    wall, cpu = _medians(cut, same)
    wall0, cpu0 = _medians(uncut, same)
    print(
        f"  per clipped section (with - without cuts) / {clipped}: "
        f"{(wall - wall0) / clipped:6.3f} ms (cpu {(cpu - cpu0) / clipped:6.3f})  "
        "(target <= 0.3 ms)"
    )
    op = Operation()
    wall, cpu = _medians(lambda x: analyse(x, op, torsion=False), new[:8])
    print(
        f"analyse(torsion=False), default design and cut, new design: {wall:7.2f} ms "
        f"(cpu {cpu:7.2f})  (target <= 80 ms)"
    )
    levels = np.linspace(d.tip_z, end_geometry.zone_top(d), 146, endpoint=False)
    wall, cpu = _medians(lambda x: inertia.along_z(x, levels), same)
    print(f"along_z at 146 clipped levels, same design: {wall:7.2f} ms (cpu {cpu:7.2f})")


if __name__ == "__main__":
    main()
