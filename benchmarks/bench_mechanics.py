"""Benchmark of the mechanics (issue 14); prints medians.

Targets: forces for 360 angles × 100 slices × n teeth <= 20 ms; deflection along 400 z
<= 5 ms (tool beam cached per design and cut); J of a new section shape <= 3 s.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np
from bench_sections import median_ms

from endmill_gui.mechanics import Operation, analyse, cutting_forces, deflection, revolution
from endmill_gui.mechanics.deflection import tool_deflection
from endmill_gui.mechanics.torsion import reference_torsion
from endmill_gui.model import ToolDesign


def main() -> None:
    angles = revolution(360)
    for flutes in (2, 4, 6):
        d = ToolDesign().with_changes(flutes=flutes)
        op = Operation()
        ms = median_ms(lambda _i, d=d, op=op: cutting_forces(d, op, angles, n_slices=100))
        print(f"forces, 360 angles x 100 slices x {flutes} teeth: {ms:6.2f} ms (target <= 20 ms)")

    d, op = ToolDesign(), Operation()
    z = np.linspace(d.tip_z, d.tip_z + op.stickout, 400)
    f = cutting_forces(d, op, angles[[90]])
    tool_deflection(d, op, f, z)  # builds the beam once (cached per design and cut)
    ms = median_ms(lambda _i: tool_deflection(d, op, f, z))
    print(f"deflection along 400 z, given slice forces: {ms:6.2f} ms (target <= 5 ms)")
    ms = median_ms(lambda _i: deflection(d, op, z, angle=1.0))
    print(f"deflection along 400 z, forces included:     {ms:6.2f} ms")
    ms = median_ms(lambda i: deflection(d.with_changes(helix_angle=30.0 + 0.1 * i), op, z, 1.0))
    print(f"deflection along 400 z, new design (beam):   {ms:6.2f} ms")
    ms = median_ms(lambda _i: analyse(d, op, torsion=False), repeat=10)
    print(f"whole analysis without torsion (dock frame): {ms:6.2f} ms")
    fresh = [d.with_changes(helix_angle=30.0 + 0.01 * i) for i in range(10)]
    ms = median_ms(lambda i: analyse(fresh[i], op, torsion=False), repeat=10)
    print(f"the same, new design (beam too):             {ms:6.2f} ms (target <= 45 ms CPU)")
    cpu = []
    for i in range(10):  # new designs again: a helix drag, as the dock sees it
        start = time.process_time()
        analyse(d.with_changes(helix_angle=31.0 + 0.01 * i), op, torsion=False)
        cpu.append(1e3 * (time.process_time() - start))
    print(
        f"  CPU of a new design: min {min(cpu):6.2f} / median {statistics.median(cpu):6.2f} ms "
        f"(target <= 40 ms; load average {os.getloadavg()[0]:.2f})"
    )

    times = []
    for k in range(3):
        new = d.with_changes(rake_angle=5.0 + 1.3 * k + 0.01 * time.time() % 0.1)
        t0 = time.perf_counter()
        reference_torsion(new)
        times.append(time.perf_counter() - t0)
    print(f"J of a new section (sectionproperties): {statistics.median(times):5.2f} s "
          "(target <= 3 s)")  # fmt: skip


if __name__ == "__main__":
    main()
