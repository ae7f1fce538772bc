"""What a worker process of `jobs` runs in its own interpreter: its warm-up and each call.

A call's result comes back as a `Parcel`: its large arrays in shared memory, so the pool's
pipe carries only a small pickle (through the pipe, a few kB at a time and each read waiting
for the UI process's interpreter lock, a full frame's arrays were slow under load). A job that
may be given up takes a `Stop`, its run's token: it asks it between its parts, and the UI
process sets it when the run is superseded (`jobs.Slot`). The tokens are cells of one block of
shared memory, a ring of `CELLS` int64 that every process opens (`open_cells`). Nothing here
imports Qt or PyVista (an import-linter contract): a worker process loads only the model, the
mechanics, the display arrays and what they use.
"""

from __future__ import annotations

import importlib
import itertools
import os
import pickle
import threading
import time
from dataclasses import dataclass
from multiprocessing.shared_memory import SharedMemory

SHARED_BYTES = 256 * 1024  # results whose arrays hold less go through the pipe whole
PARENT_CHECK = 0.25  # s between two looks at whether the UI process is still there
CELLS = 256  # stop tokens in the ring: a run outlived by this many newer tokens reads as stopped


def warm(niceness: int = 0, cells: str | None = None, modules: tuple[str, ...] = ()) -> None:
    """Import ``modules``, what the jobs use, once at the process's start (no job pays for it).

    ``niceness`` is added to the process's (lower priority: its work may wait for another's).
    The process ends with the UI process (`exit_with_parent`) and opens the stop tokens' ring,
    the shared memory block named ``cells`` (`open_cells`).
    """
    exit_with_parent(os.getppid())
    os.nice(niceness)
    if cells is not None:
        open_cells(cells)
    for module in modules:
        importlib.import_module(module)


def exit_with_parent(parent: int, interval: float = PARENT_CHECK) -> threading.Thread:
    """End this process within ``interval`` s of process ``parent`` ending, however it ended.

    A pool's worker waits for its next job on a pipe whose writing end it holds itself, so it
    would outlive a UI process that was killed (SIGKILL, a crash: no ``atexit``) and be
    adopted by init. A daemon thread watches for that adoption (the parent's pid changes) and
    ends the process at once; the resource tracker, whose pipe then closes, follows.
    """

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(0)

    thread = threading.Thread(target=watch, name="exit-with-parent", daemon=True)
    thread.start()
    return thread


_cells: memoryview | None = None  # the stop tokens' ring (int64), once opened
_block: SharedMemory | None = None  # its shared memory, kept open with the view
_marks = itertools.count(1)  # the UI process's next token


def open_cells(name: str) -> None:
    """View the stop tokens' ring in the shared memory block ``name`` (`jobs` made it)."""
    global _block, _cells
    _block = SharedMemory(name)
    _cells = _block.buf.cast("q")


@dataclass(frozen=True)
class Stop:
    """Whether the run that holds it is no longer wanted: call it (picklable, `stop_token`).

    True once `set` (its cell no longer holds its ``mark``); never in a process without the ring.
    """

    cell: int
    mark: int

    def __call__(self) -> bool:
        """Whether to give up now."""
        return _cells is not None and _cells[self.cell] != self.mark

    def set(self) -> None:
        """Stop the run at its next part (the ring open)."""
        if _cells[self.cell] == self.mark:
            _cells[self.cell] = 0


def stop_token() -> Stop:
    """A new `Stop`, not set: the next cell of the ring (the ring open)."""
    mark = next(_marks)
    token = Stop(mark % CELLS, mark)
    _cells[token.cell] = mark
    return token


def call(fn, args: tuple, kwargs: dict) -> tuple:
    """``(pid, seconds, cpu_seconds, Parcel(fn(*args, **kwargs)))``: where and how long."""
    start, cpu = time.perf_counter(), time.process_time()
    value = Parcel(fn(*args, **kwargs))
    return os.getpid(), time.perf_counter() - start, time.process_time() - cpu, value


class Parcel:
    """A picklable value whose large buffers (arrays) wait in shared memory; `open` it once.

    Pickle protocol 5 hands the arrays' buffers out of band; together they fill one block of
    shared memory, which `open` copies out and unlinks. Under `SHARED_BYTES` they go through
    the pipe with the rest.
    """

    def __init__(self, value):
        buffers = []
        self.data = pickle.dumps(value, protocol=5, buffer_callback=buffers.append)
        raws = [b.raw() for b in buffers]
        self.sizes = [r.nbytes for r in raws]
        self.name, self.buffers = None, []
        if sum(self.sizes) < SHARED_BYTES:
            self.buffers = [bytes(raw) for raw in raws]  # through the pipe with the rest
            return
        block = SharedMemory(create=True, size=sum(self.sizes))
        offset = 0
        for raw in raws:
            block.buf[offset : offset + raw.nbytes] = raw
            offset += raw.nbytes
        self.name = block.name
        block.close()

    def open(self):
        """The value, its arrays copied out of the shared memory, which is then freed."""
        if self.name is None:
            return pickle.loads(self.data, buffers=self.buffers)
        block = SharedMemory(self.name)
        try:
            buffers, offset = [], 0
            for size in self.sizes:
                buffers.append(bytearray(block.buf[offset : offset + size]))
                offset += size
            return pickle.loads(self.data, buffers=buffers)
        finally:
            block.close()
            block.unlink()
