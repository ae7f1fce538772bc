"""What a worker process of `jobs` runs in its own interpreter: its warm-up and each call.

A call's result comes back as a `Parcel`: its large arrays in shared memory, so the pool's
pipe carries only a small pickle (through the pipe, 64 kB at a time and each read waiting for
the UI process's interpreter lock, a full frame's 3 MB took tens of ms under load). Nothing
here imports Qt or PyVista (an import-linter contract): a worker process loads only the model,
the mechanics, the display arrays and what they use.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import os
import pickle
import time
from multiprocessing.shared_memory import SharedMemory

SHARED_BYTES = 256 * 1024  # results whose arrays hold less go through the pipe whole
# glibc's `mallopt` parameters and the values `keep_freed_memory` sets (bytes)
_M_TRIM_THRESHOLD, _M_TOP_PAD, _M_MMAP_THRESHOLD = -1, -2, -3
_HEAP = {_M_TRIM_THRESHOLD: 1 << 30, _M_TOP_PAD: 64 << 20, _M_MMAP_THRESHOLD: 64 << 20}


def warm(niceness: int = 0) -> None:
    """Import what the jobs use, once at the process's start (the first job pays no import).

    ``niceness`` is added to the process's (lower priority: its work may wait for another's).
    The process keeps the memory it frees (`keep_freed_memory`).
    """
    os.nice(niceness)
    keep_freed_memory()
    import sectionproperties.analysis.section  # noqa: F401 -- torsion's finite elements

    from .. import mechanics, model  # noqa: F401
    from ..mechanics import analysis, study  # noqa: F401
    from . import frame_parts, studies  # noqa: F401


@functools.cache
def keep_freed_memory() -> bool:
    """Let this process's allocator keep the memory it frees (glibc only); whether it could.

    A frame allocates and frees tens of MB of temporary arrays. By default glibc gives blocks
    above 128 kB back to the system when they are freed (their own mappings, a trimmed heap),
    and every page of the next frame's arrays is then faulted in afresh: a third of a full
    frame's CPU time on a virtual machine (2500 faults per full frame; kept, 8). Every worker
    process calls it at its start (`warm`): it keeps its peak (about 100 MB for the frames).
    Not the UI process: there it made the UI thread's work per release dearer (bench_gui).
    """
    name = ctypes.util.find_library("c")
    libc = ctypes.CDLL(name) if name else None
    if libc is None or not hasattr(libc, "mallopt"):
        return False
    return all(libc.mallopt(option, value) == 1 for option, value in _HEAP.items())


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
