"""Run every benchmark script in its own process, print their reports, write results.json.

Usage: ``make bench`` (runs this under Xvfb when there is no display, then renders
docs/benchmarks.md from the results), or ``python benchmarks/run_all.py [SCRIPT ...]`` for
some of the scripts only. The results hold the machine, the date, the load average before
and after, each script's method (its docstring's first paragraph) and exit status, and every
figure the scripts recorded (`figures.Figures`).
"""

from __future__ import annotations

import argparse
import ast
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from importlib import metadata
from pathlib import Path

from figures import FIGURES_ENV, read

from endmill_gui.mechanics.kept import FOLDER_ENV as FE_CACHE_ENV

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "results.json"
ORDER = ("bench_edges.py", "bench_sections.py", "bench_mesh.py", "bench_gui.py")
PACKAGES = {  # the name results.json gives: the distributions that may provide it
    "numpy": ("numpy",),
    "vtk": ("vtk",),
    "PySide6": ("PySide6", "PySide6_Essentials"),
    "pyvista": ("pyvista",),
}
THREAD_ENV = ("OMP_NUM_THREADS", "MKL_NUM_THREADS")  # besides every OPENBLAS_* variable


def scripts(names: list[str] | None = None) -> list[Path]:
    """The benchmark scripts ``names`` (default: all, those of `ORDER` first)."""
    if names:
        return [HERE / Path(name).name for name in names]
    found = [HERE / name for name in ORDER if (HERE / name).exists()]
    return found + sorted(p for p in HERE.glob("bench_*.py") if p.name not in ORDER)


def method(script: Path) -> str:
    """The first paragraph of ``script``'s docstring, on one line: how it measures."""
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8"))) or ""
    return " ".join(doc.split("\n\n")[0].split())


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict:
    """The machine and the software the benchmarks run on."""
    try:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError, AttributeError):
        memory = None
    versions = dict.fromkeys(PACKAGES)
    for name, distributions in PACKAGES.items():
        for distribution in distributions:
            try:
                versions[name] = metadata.version(distribution)
                break
            except metadata.PackageNotFoundError:
                pass
    return {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "memory_gib": None if memory is None else round(memory, 1),
        "system": platform.platform(),
        "python": platform.python_version(),
        **versions,
        "env": {
            k: v
            for k, v in sorted(os.environ.items())
            if k.startswith("OPENBLAS") or k in THREAD_ENV
        },
    }


def run(script: Path) -> tuple[dict, list[dict]]:
    """Run ``script`` in its own process: its entry in results.json and its figures."""
    print(f"\n=== {script.name} ===", flush=True)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "figures.json"
        start = time.perf_counter()
        env = _env(path, Path(folder) / "torsion")
        code = subprocess.call([sys.executable, str(script)], cwd=ROOT, env=env)
        seconds = time.perf_counter() - start
        figures = read(path) if path.exists() else []
    entry = {"script": script.name, "method": method(script), "exit_code": code, "seconds": seconds}
    return entry, [{"script": script.name, **f} for f in figures]


def _env(figures: Path, solutions: Path) -> dict:
    """A script's environment: where to write its figures, an empty folder of kept
    finite-element solutions (it times the solves); this checkout's code first."""
    paths = [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]
    return {
        **os.environ,
        FIGURES_ENV: str(figures),
        FE_CACHE_ENV: str(solutions),
        "PYTHONPATH": os.pathsep.join(paths),
    }


def write_atomically(results: dict, path: Path) -> None:
    """Write ``results`` as JSON to ``path`` through a temporary file beside it."""
    with tempfile.NamedTemporaryFile(
        "w", encoding="utf-8", dir=path.parent, prefix=path.name, suffix=".tmp", delete=False
    ) as out:
        json.dump(results, out, indent=1, ensure_ascii=False)
        out.write("\n")
    os.replace(out.name, path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scripts", nargs="*", help="benchmark scripts to run (default: all)")
    parser.add_argument("--output", type=Path, default=RESULTS, help="results file to write")
    args = parser.parse_args(argv)
    results = {
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": machine(),
        "load_average": {"before": list(os.getloadavg())},
        "scripts": [],
        "figures": [],
    }
    for script in scripts(args.scripts):
        entry, figures = run(script)
        results["scripts"].append(entry)
        results["figures"] += figures
    results["load_average"]["after"] = list(os.getloadavg())
    write_atomically(results, args.output)
    print(f"\n{len(results['figures'])} figures written to {args.output}")
    return 1 if any(entry["exit_code"] for entry in results["scripts"]) else 0


if __name__ == "__main__":
    sys.exit(main())
