"""The scheduler's tunings, each of which the environment can turn off (to measure what it pays).

``ENDMILL_STUDIO_UNTUNED`` holds the names of `TUNINGS` to turn off, comma-separated (``all``:
every one); the worker processes inherit it. `benchmarks/bench_tunings.py` measures each one
on and off, and keeps only those that pay (`docs/benchmarks.md`).
"""

from __future__ import annotations

import os

UNTUNED_ENV = "ENDMILL_STUDIO_UNTUNED"
TUNINGS = {
    "niceness": "worker processes run below the UI thread (`jobs.Lane.niceness`)",
    "switch_interval": "the UI process's interpreter lock changes hands sooner (`jobs`)",
    "rests": "a held slider at rest has its studies and analysis computed ahead (`rebuild`)",
}


def on(name: str) -> bool:
    """Whether the tuning ``name`` (a key of `TUNINGS`) is on: not named in `UNTUNED_ENV`."""
    if name not in TUNINGS:
        raise ValueError(f"tuning {name!r} is not one of {', '.join(TUNINGS)}")
    off = {word.strip() for word in os.environ.get(UNTUNED_ENV, "").split(",")}
    return name not in off and "all" not in off
