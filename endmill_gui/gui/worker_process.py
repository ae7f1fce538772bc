"""What a worker process of `jobs` runs in its own interpreter: its warm-up and each call.

Nothing here imports Qt or PyVista (an import-linter contract): a worker process loads only
the model, the mechanics, the display arrays and what they use.
"""

from __future__ import annotations

import os
import time


def warm(niceness: int = 0) -> None:
    """Import what the jobs use, once at the process's start (the first job pays no import).

    ``niceness`` is added to the process's (lower priority: its work may wait for another's).
    """
    os.nice(niceness)
    import sectionproperties.analysis.section  # noqa: F401 -- torsion's finite elements

    from .. import mechanics, model  # noqa: F401
    from ..mechanics import analysis, study  # noqa: F401
    from . import frame_parts, studies  # noqa: F401


def call(fn, args: tuple, kwargs: dict) -> tuple:
    """``(pid, seconds, cpu_seconds, fn(*args, **kwargs))``: the result, where and how long."""
    start, cpu = time.perf_counter(), time.process_time()
    value = fn(*args, **kwargs)
    return os.getpid(), time.perf_counter() - start, time.process_time() - cpu, value
