"""Regeneration off the UI thread: a `Frame` of everything the views draw, for one design.

`compute_frame` is a pure function of an immutable `ToolDesign` snapshot (plus the section
height), so it runs on a worker thread; it also builds the viewport's
display PolyData (`render.scene.scene_data`), so the UI thread only swaps data into existing
actors and curves. `Rebuilder` schedules it: while a slider is dragged it computes `preview`
frames, one at a time (a step while the worker is idle starts at once; steps while it is busy
replace one another and the latest starts when it is free); after the drag a `full` frame.
Once that frame is painted, its studies (`studies.studies`: inertia versus a parameter and
the edge-spline fits, the slowest part and the one that changes least) run in a worker
process (`jobs`), so they never hold the interpreter lock the UI thread needs.

Work whose inputs did not change is skipped: the studies' results are kept by what they
depend on (`studies.sweep_key`, `studies.spline_key`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, QThread, Signal, Slot

from ..model import ToolDesign, edges, flute, inertia, section
from ..render.scene import SceneData, scene_data
from . import jobs, studies

ALONG_Z_SAMPLES = 400
EDGE_SAMPLES = {"preview": 120, "full": 400}
STUDIES_KEPT = 32  # results of studies kept for designs seen again


@dataclass(frozen=True)
class SweepSpec:
    """Which field the "inertia versus a parameter" plot sweeps, and over which values."""

    field: str
    values: tuple[float, ...]


@dataclass
class Frame:
    """Everything the views draw for one design (tool frame, mm, mm², mm⁴).

    Attributes
    ----------
    design : ToolDesign
    quality : str
        ``"preview"`` or ``"full"``.
    z : float
        Height of the section plane (mm).
    body : solid.BodyMesh
        The tool body as displayed (`render.mesh.DISPLAY`): points, triangles, face labels.
    scene : render.scene.SceneData
        The viewport's PolyData of this frame, built on the worker.
    edges : list of (N, 3) ndarray
        Cutting edges, one per tooth.
    section : (M, 2) ndarray
        The section polygon at ``z``.
    properties : SectionProperties
        Area, centroid and moments of the section at ``z``.
    placement : (float, float)
        (scale S, turn ψ in rad) that carry the reference profile to the section at ``z``;
        ``None`` above the fluted part, where control points do not apply.
    along_z : dict of str to ndarray or None
        ``"z"``, ``"area"`` (mm²) and ``"ix" "iy" "i1" "i2" "approx"`` (mm⁴) along the tool;
        ``None`` on a preview frame (the curves along z follow on the full frame).
    sweep : dict or None
        ``"field"``, ``"values"``, ``"i1"``, ``"i2"`` (NaN where invalid), ``"errors"``;
        ``None`` until computed (`studies.versus`).
    splines : dict of str to dict or None
        Per fit method: ``"n_control_points"``, ``"max_error"`` (mm), or ``"error"``;
        ``None`` until computed (`studies.splines`).
    seconds : float
        Time spent computing the frame (its studies included once they are in).
    studies_pid : int or None
        The worker process the studies ran in (``None``: not run for this frame, e.g. kept).
    """

    design: ToolDesign
    quality: str
    z: float
    body: Any
    scene: SceneData
    edges: list
    section: np.ndarray
    properties: Any
    placement: tuple[float, float] | None
    along_z: dict[str, np.ndarray] | None
    sweep: dict | None = None
    splines: dict | None = None
    seconds: float = 0.0
    studies_pid: int | None = None


def current_value(d: ToolDesign, name: str) -> float:
    """The value of field ``name`` in ``d``; an automatic field's resolved value."""
    value = getattr(d, name)
    if value is None:
        from .parameter_panel import automatic_value

        value = automatic_value(d, name)
    return float(value)


def default_range(d: ToolDesign, name: str) -> tuple[float, float, int]:
    """(from, to, steps) a sweep of ``name`` starts with: a useful range around its value.

    Flute count 2..8 (thesis Table 4.1); another whole-number field its whole valid range; an
    angle ±10° around its value; a length or a weight half to one and a half times its value;
    always within the field's valid range.
    """
    info = ToolDesign.field_info(name)
    value = current_value(d, name)
    if info.integer:
        lo, hi = (2, 8) if name == "flutes" else (info.minimum, info.maximum)
        return float(lo), float(hi), int(hi - lo) + 1
    half = 10.0 if info.unit == "deg" else max(0.5 * abs(value), 10 * info.step)
    return max(info.minimum, value - half), min(info.maximum, value + half), 11


def sweep(d: ToolDesign, name: str, start: float, stop: float, steps: int) -> SweepSpec:
    """The values of a sweep of ``name`` from ``start`` to ``stop``; the current value among them.

    ``steps`` values evenly spaced (an integer field: every whole number, the range grown to
    take in the current value), plus the current value, so the plot can always mark it.
    Clipped to the field's valid range.
    """
    info = ToolDesign.field_info(name)
    value = current_value(d, name)
    lo = max(info.minimum, min(start, stop))
    hi = min(info.maximum, max(start, stop))
    if info.integer:
        lo, hi = min(lo, value), max(hi, value)
        values = np.arange(math.ceil(lo), math.floor(hi) + 1, dtype=float)
    else:
        values = np.linspace(lo, hi, max(2, int(steps)))
    values = np.union1d(values, [value]) if info.minimum <= value <= info.maximum else values
    return SweepSpec(name, tuple(float(v) for v in values))


def placement_at(d: ToolDesign, z: float) -> tuple[float, float] | None:
    """(S, ψ) of the fluted section at ``z``: the tip of tooth 0 is S·R_K at angle ψ."""
    if not d.tip_z <= z <= d.flute_end:
        return None
    x, y, _ = edges.edge_points(d, [max(z, d.tip_z + 1e-9)])[0]
    return math.hypot(x, y) / d.reference_radius, math.atan2(y, x)


def _along_z(d: ToolDesign) -> dict[str, np.ndarray]:
    z = np.linspace(d.tip_z, d.shank_end, ALONG_Z_SAMPLES)
    z[0] = d.tip_z + 1e-6 * max(1.0, d.corner_radius)  # a ball tip's section is a point
    records = inertia.along_z(d, z)
    out = {"z": z}
    for name in ("area", "ix", "iy", "i1", "i2"):
        out[name] = np.asarray(records[name], dtype=float)
    out["approx"] = np.asarray(inertia.effective_radius_approximation(d, z), dtype=float)
    return out


def compute_frame(d: ToolDesign, quality: str, z: float, previous=None):
    """Build the `Frame` of ``d`` at ``quality``; runs on the worker thread.

    A full frame's studies (sweep, spline fits) stay ``None``: `Rebuilder` adds them. A
    preview frame reuses those of ``previous`` (the last frame), which the views keep showing.
    """
    start = time.perf_counter()
    z = min(max(z, d.tip_z), d.shank_end)
    polygon = section.polygon_at(d, z if z > d.tip_z else d.tip_z + 1e-6)
    scene = scene_data(d, quality, z, EDGE_SAMPLES[quality])
    frame = Frame(
        design=d,
        quality=quality,
        z=z,
        body=scene.mesh,
        scene=scene,
        edges=edges.cutting_edges(d, EDGE_SAMPLES[quality]),
        section=polygon,
        properties=section.properties(polygon),
        placement=placement_at(d, z),
        along_z=_along_z(d) if quality == "full" else None,
    )
    if quality == "preview" and previous is not None:
        frame.sweep, frame.splines = previous.sweep, previous.splines
    frame.seconds = time.perf_counter() - start
    return frame


def placement_matrix(placement: tuple[float, float]) -> np.ndarray:
    """(2, 2) matrix S·R(ψ) that carries reference-profile points to the section (eq. 4.37)."""
    scale, turn = placement
    c, s = math.cos(turn), math.sin(turn)
    return scale * np.array([[c, -s], [s, c]])


def reference_profile_at(d: ToolDesign, placement: tuple[float, float]) -> dict:
    """Points A-F and P1-P6 of tooth 0's gap carried to a section: name -> (2,) ndarray."""
    rot = placement_matrix(placement)
    prof = flute.profile(d)
    return {k: rot @ v for k, v in {**prof.points, **prof.control}.items()}


def to_reference(placement: tuple[float, float], xy) -> np.ndarray:
    """Inverse of `reference_profile_at` for one point: section coordinates -> reference."""
    return np.linalg.solve(placement_matrix(placement), np.asarray(xy, dtype=float))


class _Worker(QObject):
    """Lives on the worker thread; one `compute_frame` per job."""

    done = Signal(object, int)
    failed = Signal(object, int)

    @Slot(object, int)
    def run(self, job, serial):
        try:
            frame = compute_frame(*job)
        except Exception as exc:  # the exception itself, its traceback kept: reported, logged
            self.failed.emit(exc, serial)
            return
        self.done.emit(frame, serial)


class _Kept(OrderedDict):
    """The last `STUDIES_KEPT` results of studies, by what they depend on."""

    def keep(self, key: tuple, value) -> None:
        self[key] = value
        self.move_to_end(key)
        while len(self) > STUDIES_KEPT:
            self.popitem(last=False)


class Rebuilder(QObject):
    """Schedules `compute_frame` on a worker thread and the studies in a process; latest wins.

    A full frame comes twice: first without its studies, then (unless a newer frame was
    started meanwhile) the same frame with them; `busy` until the second.

    Signals
    -------
    frameReady(Frame)
        A frame for the latest design (or an intermediate one during a drag) is ready.
    rebuildFailed(Exception)
        The computation raised (the exception, with its ``__traceback__`` or, from a worker
        process, its remote traceback as ``__cause__``); the views keep the last frame.
    """

    frameReady = Signal(object)
    rebuildFailed = Signal(object)
    _job = Signal(object, int)

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        jobs.start()
        self._thread = QThread()
        self._thread.setObjectName("endmill-rebuild")
        self._worker = _Worker()
        self._worker.moveToThread(self._thread)
        self._job.connect(self._worker.run)
        self._worker.done.connect(self._finished)
        self._worker.failed.connect(self._failed)
        self._thread.start()
        self._pending: tuple | None = None
        self._sweep: SweepSpec | None = None  # of the full frame being computed
        self._busy = False
        self._serial = 0
        self._kept = _Kept()
        self._running: tuple | None = None  # (keys, future) of the studies job in its process
        self._waiting: tuple | None = None  # (frame, keys) whose studies are awaited
        self.last: Frame | None = None

    @property
    def busy(self) -> bool:
        """Whether a frame or its studies are being computed or waiting to be."""
        return self._busy or self._pending is not None or self._waiting is not None

    def request(self, d: ToolDesign, quality: str, z: float, sweep: SweepSpec) -> None:
        """Ask for a frame: it starts at once on an idle worker, else when the worker is free.

        A newer request replaces one that is waiting.
        """
        self._pending = (d, quality, z, sweep)
        if not self._busy:
            self._start_pending()

    def _start_pending(self) -> None:
        d, quality, z, self._sweep = self._pending
        self._pending = None
        self._busy = True
        self._waiting = None  # the last frame's studies: stale once a newer frame is on its way
        self._serial += 1
        self._job.emit((d, quality, z, self.last), self._serial)

    def _finished(self, frame: Frame, _serial: int) -> None:
        self._busy = False
        self.last = frame
        full = frame.quality == "full" and self._pending is None
        if full:
            self._waiting = (frame, None)  # busy until the studies are in
        self.frameReady.emit(frame)  # the viewport paints it before the studies start
        if full and self._waiting is not None and self._waiting[0] is frame:
            self._start_studies(frame, self._sweep)
        self._next()

    def _start_studies(self, frame: Frame, spec: SweepSpec) -> None:
        """Give ``frame`` its studies: kept ones at once, the others from the studies process."""
        d = frame.design
        keys = (studies.sweep_key(d, spec.field, spec.values), studies.spline_key(d))
        sweep, splines = (self._kept.get(k) for k in keys)
        if sweep is not None and splines is not None:
            self._waiting = None
            self._show_studies(frame, sweep, splines, 0.0, None)
            return
        self._waiting = (frame, keys)
        if self._running is not None and self._running[0] == keys:
            return  # the same studies are already running (e.g. only the section moved)
        if self._running is not None:
            self._running[1].cancel()  # stale; a running job's result is kept on arrival
        future = jobs.submit(
            "studies",
            functools.partial(self._studies_done, keys),
            studies.studies,
            d,
            (spec.field, spec.values) if sweep is None else None,
            splines is None,
        )
        self._running = (keys, future)

    def _studies_done(self, keys: tuple, outcome: jobs.Outcome) -> None:
        if self._running is not None and self._running[0] == keys:
            self._running = None
        if outcome.error is None:
            for key, value in zip(keys, outcome.value, strict=True):
                if value is not None:
                    self._kept.keep(key, value)
        if self._waiting is None or self._waiting[1] != keys:
            return  # a newer frame started since: dropped (the results are kept)
        frame = self._waiting[0]
        self._waiting = None
        if outcome.error is not None:
            self.rebuildFailed.emit(outcome.error)
            return
        sweep, splines = (self._kept.get(k) for k in keys)
        self._show_studies(frame, sweep, splines, outcome.seconds, outcome.pid)

    def _show_studies(self, frame: Frame, sweep, splines, seconds: float, pid) -> None:
        studied = dataclasses.replace(
            frame, sweep=sweep, splines=splines, seconds=frame.seconds + seconds, studies_pid=pid
        )
        self.last = studied
        self.frameReady.emit(studied)

    def _failed(self, error: Exception, _serial: int) -> None:
        self._busy = False
        self.rebuildFailed.emit(error)
        self._next()

    def _next(self) -> None:
        if self._pending is not None and not self._busy:
            self._start_pending()

    def shutdown(self) -> None:
        """Stop the worker thread (waits for the frame in progress); studies results drop."""
        self._pending = self._waiting = None
        if self._running is not None:
            self._running[1].cancel()
        self._thread.quit()
        self._thread.wait()
