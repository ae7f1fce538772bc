"""The scheduler's tunings (`work.tunings`), each measured on and off: the median of each
state over runs in new processes, on and off in turn, the tuning turned off by
``ENDMILL_STUDIO_UNTUNED``. "niceness": the wall time of 20 ms of the UI thread's Python work
while both frame lanes compute full frames. "switch_interval": a preview body's submission to
its outcome on the pool's thread, less the worker's own time, while the UI thread runs Python
in 10 ms turns. "rests": a held slider's release (its preview in, a rest of `REST_S`) to its full
frame shown with its studies (`rebuild.Rebuilder`). The machine's load average is printed.

Target: each tuning kept saves time (off minus on >= 0, the medians); "the pair that gained
least" shows whether it did in every on/off pair.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

from figures import AT_LEAST, Figures

from endmill_gui.work.tunings import TUNINGS, UNTUNED_ENV

PAIRS = 3  # on/off pairs of child processes per tuning
REST_S = 0.1  # a held slider's rest before its release ("rests")
UNITS = {
    "niceness": "ms wall for 20 ms of UI work beside the frame lanes",
    "switch_interval": "ms from submission to outcome, the job's own time aside",
    "rests": "ms from release to the frame shown with its studies",
}


def _designs(n: int) -> list:
    from endmill_gui.model import ToolDesign

    return [ToolDesign(helix_angle=30.0 + (0.01 * k) % 20) for k in range(n)]


def _app():
    from PySide6.QtCore import QCoreApplication

    return QCoreApplication.instance() or QCoreApplication([])


def _wait(app, until, timeout: float = 60.0) -> None:
    end = time.perf_counter() + timeout
    while not until():
        if time.perf_counter() > end:
            raise TimeoutError("no outcome")
        app.processEvents()
        time.sleep(0.0005)


def _python_work(seconds: float) -> None:
    """Pure Python work for ``seconds`` of CPU on an idle core (holding the interpreter lock)."""
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        sum(range(200))


def niceness_ms(runs: int = 30) -> float:
    """Median wall ms of 20 ms of Python work on the UI thread while the frame lanes compute."""
    from endmill_gui.gui import jobs
    from endmill_gui.work import frame_parts

    app = _app()
    jobs.start(jobs.FRAME_LANES)
    designs = iter(_designs(10_000))
    pending = []

    def next_frame(_outcome=None) -> None:
        d = next(designs)
        pending.append(
            jobs.submit_all(
                next_frame,
                ("frames", frame_parts.body_part, (d, "full")),
                ("outlines", frame_parts.outline_part, (d, "full", 0.0)),
            )
        )

    warm = []
    jobs.submit_all(warm.append, ("frames", int, ()), ("outlines", int, ()))
    _wait(app, lambda: bool(warm))
    next_frame()
    _wait(app, lambda: len(pending) > 2)  # both lanes busy
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        _python_work(0.02)
        times.append(time.perf_counter() - start)
        app.processEvents()
    jobs.shutdown()
    return 1e3 * statistics.median(times)


def switch_interval_ms(runs: int = 30) -> float:
    """Median ms from a preview body's submission to its outcome, less the worker's time.

    The outcome's time is taken on the pool's thread once it has the result (not when the UI
    thread's event loop takes it up, after its turn).
    """
    from PySide6.QtCore import QTimer

    from endmill_gui.gui import jobs
    from endmill_gui.work import frame_parts

    app = _app()
    jobs.start(("frames",))
    busy = QTimer(interval=0)
    busy.timeout.connect(lambda: _python_work(0.01))  # the UI thread's turns
    overheads = []
    for d in _designs(runs + 3):
        outcomes, arrived, start = [], [], time.perf_counter()
        future = jobs.submit("frames", outcomes.append, frame_parts.body_part, d, "preview")
        future.add_done_callback(lambda _f, a=arrived: a.append(time.perf_counter()))
        busy.start()
        _wait(app, lambda o=outcomes: bool(o))
        busy.stop()
        overheads.append(arrived[0] - start - outcomes[0].seconds)
    jobs.shutdown()
    return 1e3 * statistics.median(overheads[3:])


def _studied(frame) -> bool:
    return frame.quality == "full" and frame.sweep is not None and frame.splines is not None


def rests_ms(runs: int = 6) -> float:
    """Median ms from a held slider's release (after `REST_S` at rest) to its studied frame."""
    from endmill_gui.gui import jobs
    from endmill_gui.gui.rebuild import Rebuilder
    from endmill_gui.work import sweeps

    app = _app()
    jobs.start()
    rebuilder = Rebuilder()
    frames = []
    rebuilder.frameReady.connect(frames.append)
    times = []
    for k, d in enumerate(_designs(runs + 1)):
        spec = sweeps.sweep(d, "flutes", *sweeps.default_range(d, "flutes"))
        rebuilder.request(d, "preview", 0.0, spec)
        _wait(app, lambda d=d: frames and frames[-1].design == d)
        end = time.perf_counter() + REST_S
        _wait(app, lambda e=end: time.perf_counter() > e)
        start = time.perf_counter()
        rebuilder.request(d, "full", 0.0, spec)
        _wait(app, lambda d=d: frames[-1].design == d and _studied(frames[-1]))
        if k:
            times.append(time.perf_counter() - start)
        _wait(app, lambda: not rebuilder.busy)
    jobs.shutdown()
    return 1e3 * statistics.median(times)


MEASURES = {
    "niceness": niceness_ms,
    "switch_interval": switch_interval_ms,
    "rests": rests_ms,
}


def child(name: str, on: bool) -> float:
    """The figure of tuning ``name`` measured in a new process, the tuning ``on`` or off."""
    env = {**os.environ, UNTUNED_ENV: "" if on else name}
    run = subprocess.run(
        [sys.executable, __file__, name],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    if run.returncode:
        raise RuntimeError(f"{name} ({'on' if on else 'off'}) failed:\n{run.stderr}")
    return float(run.stdout.split()[-1])


def main() -> Figures:
    """Print and return each tuning's figure on and off and what it saves (medians)."""
    figures = Figures()
    for name in MEASURES:
        values = {True: [], False: []}
        for _ in range(PAIRS):
            for on in (True, False):
                values[on].append(child(name, on))
        on, off = (statistics.median(values[state]) for state in (True, False))
        pairs = [b - a for a, b in zip(values[True], values[False], strict=True)]
        unit = UNITS[name]
        figures.add(f"{name} on: {unit}", on, "ms", "median")
        figures.add(f"{name} off: {unit}", off, "ms", "median")
        saved = figures.add(f"{name}: saved by the tuning", off - on, "ms", "median", 0.0, AT_LEAST)
        figures.add(f"{name}: saved in the pair that gained least", min(pairs), "ms", "min")
        print(f"{name:16s} on {on:7.2f}  off {off:7.2f}  saved {saved.value:7.2f} ms  ({unit})")
    print(f"load average (1 min) {os.getloadavg()[0]:.2f}")
    return figures


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] in TUNINGS:
        print(MEASURES[sys.argv[1]]())
    else:
        main().write()
