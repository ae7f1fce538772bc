"""Cutting edges and their B-spline conversion: thesis Table 2.3 side by side, and timings,
medians of wall time (edges, fits) and of CPU time (the studies job, a design's validation)
over new designs.

The fits' control points and errors at the tolerances of Table 2.3; medians of wall time of
the edges and the fits (one warm-up call first; a new design, the helix angle stepped, for
each fit of a "new design"), and minimum / median of CPU time of the Studies dock's job and
of a design's validation over new designs.

Targets: the three fits of a new design <= 40 ms together, the studies job of a new design
<= 25 ms of CPU (median), the validation of a helix step <= 0.5 ms of CPU (median).

Run ``python benchmarks/bench_edges.py``.
"""

from __future__ import annotations

import statistics
import time

from figures import Figures

from endmill_gui.model import ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.edges import spline as edge_spline
from endmill_gui.work import studies

# Thesis Table 2.3: (tolerance mm, CATIA points, CATIA control points, CATIA error mm,
#                    converted control points, converted error mm)
THESIS_TABLE_2_3 = [
    (1.5, 4, 12, 0.1783, 10, 0.1746),
    (0.2, 6, 17, 0.0219, 15, 0.0200),
    (0.05, 7, 20, 0.0095, 20, 0.0042),
    (0.01, 11, 30, 0.0016, 30, 0.0008),
    (0.005, 13, 35, 0.0009, 35, 0.0005),
]


def median_ms(func, repeat: int) -> float:
    """Median wall time of ``func()`` in ms over ``repeat`` runs (after one warm-up run)."""
    func()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


METHODS = ("taylor", "interpolate", "lsq")


def table_2_3() -> list[dict]:
    """Control points and max errors of the three methods at the tolerances of Table 2.3."""
    d = ToolDesign.preset("thesis-table-2.1")
    rows = []
    for tol, _, catia_cp, catia_err, thesis_cp, thesis_err in THESIS_TABLE_2_3:
        row = {
            "tol": tol,
            "catia_cp": catia_cp,
            "catia_err": catia_err,
            "thesis_cp": thesis_cp,
            "thesis_err": thesis_err,
        }
        for method in METHODS:
            fit = edge_spline.fit(d, tol, method)
            row[f"{method}_cp"] = fit.n_control_points
            row[f"{method}_err"] = fit.max_error
            row[f"{method}_k"] = fit.degree
        rows.append(row)
    return rows


def new_design_ms(method: str, repeat: int) -> float:
    """Median ms of one ``method`` fit at the design's ε, a new design (helix) each call.

    The designs are built beforehand (their validation is not timed); nothing is cached.
    """
    designs = [ToolDesign().with_changes(helix_angle=30.0 + 0.01 * i) for i in range(repeat + 1)]
    it = iter(designs)
    return median_ms(lambda: edge_spline.fit(d := next(it), d.spline_tolerance, method), repeat)


def timings(repeat: int = 30) -> dict[str, float]:
    """Median ms of cutting_edges (8 teeth x 2000 points), of lsq at 0.01 mm and of the fits.

    The Studies dock's three fits of a new design: together, their target.
    """
    d8 = ToolDesign().with_changes(flutes=8)
    default = ToolDesign()
    t21 = ToolDesign.preset("thesis-table-2.1")
    fits = {f"{m} fit, new design (default, 0.01 mm)": new_design_ms(m, repeat) for m in METHODS}
    return {
        **fits,
        "the three fits together": sum(fits.values()),
        "cutting_edges 8x2000 (default, 8 flutes)": median_ms(
            lambda: edges.cutting_edges(d8, 2000), 10 * repeat
        ),
        "lsq fit 0.01 mm (default design)": median_ms(
            lambda: edge_spline.fit(default, 0.01), repeat
        ),
        "lsq fit 0.01 mm (thesis-table-2.1)": median_ms(lambda: edge_spline.fit(t21, 0.01), repeat),
    }


def cpu_ms(funcs, warm: int = 3) -> tuple[float, float]:
    """(min, median) CPU ms (`time.process_time`) of the calls ``funcs`` (after ``warm`` runs).

    CPU time, so that the other processes of a loaded machine count less than in wall time.
    """
    times = []
    for i, func in enumerate(funcs):
        start = time.process_time()
        func()
        if i >= warm:
            times.append(time.process_time() - start)
    return 1e3 * min(times), 1e3 * statistics.median(times)


def studies_ms(repeat: int = 20) -> dict[str, tuple[float, float]]:
    """(min, median) CPU ms of the studies job and of a design's validation, new designs.

    The studies jobs (`work.studies.versus` over 2..8 flutes, `splines`: the three fits) of
    the default design with a new helix angle each time; its caches warm from the designs
    before, as in the worker process. Validation: `ToolDesign.with_changes` of the default
    design, a new value each call; a helix step, a core step (the flute profile built and
    checked anew).
    """
    d0 = ToolDesign()
    sweep = ("flutes", tuple(range(2, 9)))
    designs = [d0.with_changes(helix_angle=30.0 + 0.5 * i) for i in range(repeat + 3)]
    helix = [30.0 + 0.01 * i for i in range(10 * repeat + 3)]
    core = [0.55 + 0.0005 * i for i in range(10 * repeat + 3)]
    return {
        "studies job, new design (flutes 2..8, fits)": cpu_ms(
            [lambda d=d: (studies.versus(d, *sweep), studies.splines(d)) for d in designs]
        ),
        "with_changes(helix_angle), validated": cpu_ms(
            [lambda h=h: d0.with_changes(helix_angle=h) for h in helix]
        ),
        "with_changes(core_ratio), validated": cpu_ms(
            [lambda c=c: d0.with_changes(core_ratio=c) for c in core]
        ),
    }


TARGETS_MS = {  # figure name: target (ms)
    "the three fits together": 40.0,
    "studies job, new design (flutes 2..8, fits)": 25.0,
    "with_changes(helix_angle), validated": 0.5,
}


def main() -> Figures:
    """Print the Table 2.3 comparison and the timings; return the timings."""
    figures = Figures()
    rows = table_2_3()
    print("Table 2.3, tool of Table 2.1: control points (error mm); error = max distance from")
    print("10,000 analytic edge points to the spline (thesis: 100 points)")
    header = (
        f"{'tol mm':>7} | {'CATIA (thesis)':>14} | {'Taylor (thesis)':>14} | "
        f"{'taylor k=5':>14} | {'interpolate':>14} | {'lsq':>17}"
    )
    print(header)
    print("-" * len(header))
    for r in rows:
        print(
            f"{r['tol']:>7g} | {r['catia_cp']:>3d} ({r['catia_err']:.2e}) | "
            f"{r['thesis_cp']:>3d} ({r['thesis_err']:.2e}) | "
            f"{r['taylor_cp']:>3d} ({r['taylor_err']:.2e}) | "
            f"{r['interpolate_cp']:>3d} ({r['interpolate_err']:.2e}) | "
            f"{r['lsq_cp']:>3d} ({r['lsq_err']:.2e}) k{r['lsq_k']}"
        )
    print()
    for name, value in timings().items():
        figure = figures.add(name, value, "ms", "median", TARGETS_MS.get(name))
        print(f"{name:<45} median {value:8.3f} ms  ({figure.target_text()})")
    for name, (low, middle) in studies_ms().items():
        figures.add(f"{name}, CPU", low, "ms", "min of CPU time")
        target = TARGETS_MS.get(name)
        figure = figures.add(f"{name}, CPU", middle, "ms", "median of CPU time", target)
        print(f"{name:<45} CPU min {low:7.3f} median {middle:7.3f} ms  ({figure.target_text()})")
    return figures


if __name__ == "__main__":
    main().write()
