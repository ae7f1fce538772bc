"""Slow pure work in worker processes, off the UI thread's interpreter lock: the lanes.

Python threads share one interpreter lock (a thread's work holds up the UI thread): the
window's work runs in worker processes instead, one per `LANES` entry, shared by every window,
started with multiprocessing's ``"spawn"`` method (a fork of a process with Qt threads is
unsafe) and warmed by importing what its lane runs (`Lane.warms`, `worker_process.warm`).
`start` starts lanes: the application the frame lanes first (`FRAME_LANES`, what a first frame
waits for), the window the others behind its first frame; a lane not started yet starts with
its first job. A lane keeps its process, so the caches of its work stay warm (the model's per
design, the torsion constant per section shape); a process that died is replaced.

Work is asked for through a `Slot`: latest wins (one run at a time, a newer request waits for
it and replaces any older one waiting), each run has a number and, if the slot ``stops``, a
stop token that a newer request sets (the run gives up at its next part), and results are kept
by their inputs (``kept``: the same key again is answered without running). Every lane's
contract (each runs one job at a time, in the order submitted):

- "frames" and "outlines" (niceness 3: below the UI thread, whose software rendering wants
  both cores): the two halves of a frame at once (`frame_parts.body_part`, `outline_part`),
  one `Slot` per window (`rebuild.Rebuilder`). A request supersedes the frame computing, which
  runs on and is shown as a step of the drag (``stale``); nothing is kept.
- "studies" (niceness 7: after the frame): a frame's versus study and its edge-spline fits
  (`studies.versus`, `studies.splines`), a `Slot` each, kept by the fields they read
  (`studies.sweep_key`, `spline_key`); a newer design's supersedes them, the fits stop at their
  next method, and a superseded result is kept, not shown. Also the parameter panel's slider
  ranges, one field per run, nothing kept.
- "cutting" (niceness 7): the Cutting dock's analysis, then its torsion (one `Slot`, stopped
  between its parts, kept by design and conditions: a rest's analysis is its release's), and
  its versus study, a chunk of values per run (another `Slot`; a chunk runs to its end).

The niceness, the UI process's switch interval (`SWITCH_INTERVAL`) and the rests ahead are
tunings (`work.tunings`), each of which can be turned off.

`submit` is the bare call underneath: the `concurrent.futures.Future`, whose `Outcome` goes to
a callback on the UI thread through a queued Qt signal; nothing is delivered to a method of a
QObject deleted meanwhile (a window gone). `shutdown` (at the application's ``aboutToQuit`` and
at exit) cancels waiting jobs, ends the running ones and joins the processes; a UI process
killed before it could do so takes its workers with it (`worker_process.exit_with_parent`).
"""

from __future__ import annotations

import atexit
import dataclasses
import functools
import multiprocessing
import sys
from collections import OrderedDict
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing.shared_memory import SharedMemory
from typing import Any

import shiboken6
from PySide6.QtCore import QCoreApplication, QObject, Qt, Signal

from ..work import process as worker_process
from ..work import tunings


@dataclass(frozen=True)
class Lane:
    """A lane's worker process: its niceness and the modules it imports at its start (`warm`).

    The frame lanes leave out the finite elements of torsion (a first frame waits for them).
    """

    niceness: int
    warms: tuple[str, ...]


LANES = {
    "frames": Lane(3, ("endmill_gui.work.frame_parts", "scipy.sparse.csgraph")),  # end_mesh
    "outlines": Lane(3, ("endmill_gui.work.frame_parts",)),
    "studies": Lane(
        7,
        ("endmill_gui.work.studies", "endmill_gui.model.edges.spline", "endmill_gui.model.ranges"),
    ),
    "cutting": Lane(
        7,
        (
            "endmill_gui.mechanics.analysis",
            "endmill_gui.mechanics.study",
            "sectionproperties.analysis.section",  # torsion's finite elements
        ),
    ),
}
FRAME_LANES = ("frames", "outlines")  # what a window's first frame waits for
START_METHOD = "spawn"
# s the UI process's threads (the pool's queue feeder and result reader) wait at most for the
# UI thread's interpreter lock (Python's default 5 ms): the "switch_interval" tuning
SWITCH_INTERVAL = 0.001


@dataclass(frozen=True)
class Outcome:
    """What a job gave: ``value`` or ``error`` (the exception, remote traceback as its cause).

    ``pid`` is the worker process it ran in (``None`` if it failed or was kept), ``seconds``
    its wall time and ``cpu_seconds`` the CPU time it took there; ``run`` and ``key`` are the
    `Slot` run's number and key.
    """

    value: Any = None
    error: BaseException | None = None
    pid: int | None = None
    seconds: float = 0.0
    cpu_seconds: float = 0.0
    run: int = 0
    key: Any = None


class _Relay(QObject):
    """Lives on the UI thread: carries a job's `Outcome` from the pool's thread to its callback."""

    finished = Signal(object, object, str)

    def __init__(self):
        super().__init__()
        self.finished.connect(self._deliver, Qt.ConnectionType.QueuedConnection)

    def _deliver(self, callback: Callable[[Outcome], None], outcome: Outcome, lane: str) -> None:
        if isinstance(outcome.error, BrokenProcessPool):  # the next job gets a new process
            _drop(lane)
        if _alive(callback):
            callback(outcome)


def _outcome(future: Future) -> Outcome:
    """The `Outcome` of a finished job; on the pool's thread, so the UI thread does not copy."""
    try:
        pid, seconds, cpu_seconds, parcel = future.result()
        value = parcel.open()
    except BaseException as exc:  # noqa: BLE001 -- every failure goes to the callback
        return Outcome(error=exc)
    return Outcome(value, None, pid, seconds, cpu_seconds)


def _alive(callback) -> bool:
    """Whether the QObject a callback is a method of (a `functools.partial` of) still exists."""
    owner = getattr(getattr(callback, "func", callback), "__self__", None)
    return not isinstance(owner, QObject) or shiboken6.isValid(owner)


_executors: dict[str, ProcessPoolExecutor] = {}
_relay: _Relay | None = None
_cells: SharedMemory | None = None  # the stop tokens' ring (`worker_process.Stop`)


def start(lanes: tuple[str, ...] = tuple(LANES)) -> None:
    """Start the processes of ``lanes`` (default: all) now, each warming up on its own.

    A lane already started is left as it is; one not started yet starts with its first job.
    """
    _open()
    for lane in lanes:
        _executor(lane)


def _open() -> None:
    """The stop tokens' ring, the relay and the shutdown at quit and exit, once."""
    global _relay, _cells
    if _relay is not None:
        return
    if tunings.on("switch_interval"):
        sys.setswitchinterval(SWITCH_INTERVAL)
    _cells = SharedMemory(create=True, size=8 * worker_process.CELLS)
    atexit.register(_cells.unlink)
    worker_process.open_cells(_cells.name)
    _relay = _Relay()
    app = QCoreApplication.instance()
    if app is not None:
        app.aboutToQuit.connect(shutdown)
    atexit.register(shutdown)


def _executor(lane: str) -> ProcessPoolExecutor:
    executor, warms = _executors.get(lane), LANES[lane].warms
    if executor is None:
        executor = ProcessPoolExecutor(
            1,
            multiprocessing.get_context(START_METHOD),
            initializer=worker_process.warm,
            initargs=(LANES[lane].niceness if tunings.on("niceness") else 0, _cells.name, warms),
        )
        executor.submit(int)  # starts the process, which warms up before its first job
        _executors[lane] = executor
    return executor


def _drop(lane: str) -> None:
    executor = _executors.pop(lane, None)
    if executor is not None:
        executor.shutdown(wait=False, cancel_futures=True)


def submit(lane: str, callback: Callable[[Outcome], None], fn, *args, **kwargs) -> Future:
    """Run ``fn(*args, **kwargs)`` in ``lane``'s process; ``callback(Outcome)`` on the UI thread.

    ``fn`` and the arguments must pickle (module-level functions, frozen dataclasses, arrays).
    Call from the UI thread.
    """
    _open()
    try:
        future = _executor(lane).submit(worker_process.call, fn, args, kwargs)
    except BrokenProcessPool:  # its process died while idle: a new one takes the job
        _drop(lane)
        future = _executor(lane).submit(worker_process.call, fn, args, kwargs)

    def finished(f: Future) -> None:
        if not f.cancelled():
            _relay.finished.emit(callback, _outcome(f), lane)

    future.add_done_callback(finished)
    return future


def submit_all(callback: Callable[[Outcome], None], *calls: tuple) -> list[Future]:
    """Run every ``(lane, fn, args[, kwargs])`` of ``calls`` at once, each in its lane (`submit`).

    ``callback`` gets one `Outcome` on the UI thread once all are in: ``value`` the tuple of
    their values, or the first failure's ``error``; ``pid`` the first call's process,
    ``seconds`` the longest call's, ``cpu_seconds`` their sum. Returns their futures.
    """
    outcomes: list[Outcome | None] = [None] * len(calls)

    def arrived(k: int, outcome: Outcome) -> None:
        outcomes[k] = outcome
        if any(o is None for o in outcomes) or not _alive(callback):
            return
        errors = [o.error for o in outcomes if o.error is not None]
        callback(
            Outcome(
                value=None if errors else tuple(o.value for o in outcomes),
                error=errors[0] if errors else None,
                pid=outcomes[0].pid,
                seconds=max(o.seconds for o in outcomes),
                cpu_seconds=sum(o.cpu_seconds for o in outcomes),
            )
        )

    return [
        submit(lane, functools.partial(arrived, k), fn, *args, **(kwargs[0] if kwargs else {}))
        for k, (lane, fn, args, *kwargs) in enumerate(calls)
    ]


@dataclass
class _Run:
    """One run of a `Slot`: its number, key and calls ``(lane, fn, args, kwargs)``."""

    number: int
    key: Any
    calls: tuple
    token: worker_process.Stop | None = None
    dropped: bool = False  # `Slot.cancel`: its outcome goes nowhere (its value is still kept)


class Slot:
    """Runs of one kind: latest wins, each numbered, stopped by its token, kept by its key.

    Parameters
    ----------
    lane : str
        Where `submit` runs (`submit_all` names each call's lane).
    done : callable (Outcome) -> None
        Gets the outcome of the latest run, on the UI thread (at once for a key kept).
    stale : callable (Outcome) -> None, optional
        Gets the outcome of a run that a newer one superseded (default: dropped).
    kept : int
        How many values to keep by their run's key, the most recent (0: none). A run's
        value is kept on arrival, superseded or not, unless it failed or gave up (``None``).
    stops : bool
        Whether each run gets ``stop=`` its token (`worker_process.Stop`), set when a newer
        run supersedes it or `cancel` drops it: a run that asks it gives up at its next part.
    """

    def __init__(
        self,
        lane: str,
        done: Callable[[Outcome], None],
        *,
        stale: Callable[[Outcome], None] | None = None,
        kept: int = 0,
        stops: bool = False,
    ):
        self.lane, self.done, self.stale, self.stops = lane, done, stale, stops
        self.run = 0  # the latest run's number
        self._size = kept
        self._kept: OrderedDict = OrderedDict()
        self._running: _Run | None = None
        self._waiting: _Run | None = None
        self._due: _Run | None = None  # the latest run until its outcome is delivered

    @property
    def busy(self) -> bool:
        """Whether the latest run's outcome is still to come."""
        return self._due is not None

    @property
    def key(self) -> Any:
        """The key of the run whose outcome is still to come (``None`` if none)."""
        return None if self._due is None else self._due.key

    def result(self, key) -> Any:
        """The value kept under ``key``, or ``None``."""
        return self._kept.get(key)

    def submit(self, fn, *args, key=None, **kwargs) -> int:
        """Run ``fn(*args, **kwargs)`` in ``lane`` as the latest run (`submit_all`)."""
        return self.submit_all((self.lane, fn, args, kwargs), key=key)

    def submit_all(self, *calls: tuple, key=None) -> int:
        """Run every ``(lane, fn, args[, kwargs])`` of ``calls`` at once as the latest run.

        The run computing is superseded (its token set, its outcome to ``stale``) and this one
        follows it, replacing any run waiting. A ``key`` (hashable, of the inputs) kept is
        answered at once; the key of the run computing, not stopped, makes it the latest
        again. ``fn`` and the arguments must pickle. Returns the latest run's number.
        """
        running = self._running
        stopped = running is not None and running.token is not None and running.token()
        if key is not None and running is not None and running.key == key and not stopped:
            self._waiting, self._due, running.dropped = None, running, False
            return running.number
        self.cancel(drop=False)
        self.run += 1
        run = _Run(self.run, key, tuple((*call, {})[:4] for call in calls))
        if key is not None and key in self._kept:
            self._kept.move_to_end(key)
            _call(self.done, Outcome(self._kept[key], run=run.number, key=key))
            return run.number
        self._waiting = self._due = run
        if running is None:
            self._start()
        return run.number

    def cancel(self, drop: bool = True) -> None:
        """Drop the run waiting and stop the one computing: no outcome comes (values are kept).

        ``drop=False`` (a newer run supersedes it): the outcome of the one computing is stale.
        """
        self._waiting = self._due = None
        if self._running is not None:
            self._running.dropped = drop
            if self._running.token is not None:
                self._running.token.set()

    def _start(self) -> None:
        _open()
        run, self._waiting = self._waiting, None
        self._running = run
        calls = run.calls
        if self.stops:
            run.token = worker_process.stop_token()
            calls = tuple(
                (lane, fn, args, {**kw, "stop": run.token}) for lane, fn, args, kw in calls
            )
        arrived = functools.partial(self._arrived, run)
        if len(calls) == 1:
            lane, fn, args, kwargs = calls[0]
            submit(lane, arrived, fn, *args, **kwargs)
        else:
            submit_all(arrived, *calls)

    def _arrived(self, run: _Run, outcome: Outcome) -> None:
        self._running = None
        outcome = dataclasses.replace(outcome, run=run.number, key=run.key)
        if self._size and run.key is not None and outcome.value is not None:  # not failed
            self._kept[run.key] = outcome.value
            self._kept.move_to_end(run.key)
            while len(self._kept) > self._size:
                self._kept.popitem(last=False)
        if self._waiting is not None:
            self._start()
        if run is self._due:
            self._due = None
            _call(self.done, outcome)
        elif not run.dropped and self.stale is not None:
            _call(self.stale, outcome)


def _call(callback: Callable[[Outcome], None], outcome: Outcome) -> None:
    if _alive(callback):
        callback(outcome)


def shutdown() -> None:
    """Cancel the waiting jobs, stop the running ones and end the processes.

    The jobs are pure work (nothing is lost), so quitting never waits for a study of seconds.
    """
    for lane in list(_executors):
        executor = _executors.pop(lane)
        # no public way to stop a pool's workers before Python 3.14's terminate_workers
        processes = list((executor._processes or {}).values())  # noqa: SLF001
        executor.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            process.terminate()
        for process in processes:
            process.join(5.0)
