"""Regeneration off the UI thread: a `Frame` of everything the views draw, for one design.

`compute_frame` is a pure function of an immutable `ToolDesign` snapshot (plus the section
height), so it runs on a worker thread; it also builds the viewport's
display PolyData (`render.scene.scene_data`), so the UI thread only swaps data into existing
actors and curves. `Rebuilder` schedules it: while a slider is dragged it computes `preview`
frames at most every `PREVIEW_INTERVAL_MS` (the latest request wins, stale ones are dropped);
after the drag a `full` frame, and then, unless a newer request is waiting, the studies of
that frame (`with_studies`: inertia versus a parameter and the edge-spline fits), the slowest
part and the one that changes least.

Work whose inputs did not change is skipped: the spline fits are cached by the fields they
depend on (`SPLINE_FIELDS`), the versus study by every field except the swept one.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from PySide6.QtCore import QElapsedTimer, QObject, QThread, QTimer, Signal, Slot

from ..model import DesignError, ToolDesign, edge_spline, edges, flute, inertia, section
from ..render.scene import SceneData, scene_data

PREVIEW_INTERVAL_MS = 30
ALONG_Z_SAMPLES = 400
EDGE_SAMPLES = {"preview": 120, "full": 400}
SPLINE_METHODS = ("taylor", "interpolate", "lsq")
# what the edge fits read: the envelope, the helix and edge law, and the conversion settings
SPLINE_FIELDS = (
    *ToolDesign.fields_in_group("Envelope"),
    *ToolDesign.fields_in_group("Helix & edges"),
    "spline_tolerance",
    "taylor_order",
)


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
        ``None`` until computed (`with_studies`).
    splines : dict of str to dict or None
        Per fit method: ``"n_control_points"``, ``"max_error"`` (mm), or ``"error"``;
        ``None`` until computed (`with_studies`).
    seconds : float
        Time spent computing the frame.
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
    extra: dict = field(default_factory=dict)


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


class _Seen:
    """A design seen through some of its fields: hashed and compared by their values only."""

    __slots__ = ("design", "key")

    def __init__(self, d: ToolDesign, names: tuple[str, ...], extra: Any = None):
        self.design = d
        self.key = (names, tuple(getattr(d, n) for n in names), extra)

    def __hash__(self) -> int:
        return hash(self.key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Seen) and self.key == other.key


def _sweep(d: ToolDesign, spec: SweepSpec) -> dict:
    """Inertia versus ``spec.field``, cached by every other field (the swept one is replaced)."""
    names = tuple(n for n in ToolDesign.field_names() if n != spec.field)
    return _cached_sweep(_Seen(d, names, spec))


@functools.lru_cache(maxsize=32)
def _cached_sweep(seen: _Seen) -> dict:
    d, spec = seen.design, seen.key[2]
    points = inertia.versus(d, spec.field, list(spec.values))
    i1 = [p.properties.i1 if p.valid else math.nan for p in points]
    i2 = [p.properties.i2 if p.valid else math.nan for p in points]
    errors = [p.error or "" for p in points]
    return {
        "field": spec.field,
        "values": np.array(spec.values, dtype=float),
        "i1": np.array(i1),
        "i2": np.array(i2),
        "errors": errors,
    }


def _splines(d: ToolDesign) -> dict:
    """Every fit method's result for ``d``, cached by `SPLINE_FIELDS`."""
    return _cached_splines(_Seen(d, SPLINE_FIELDS))


@functools.lru_cache(maxsize=32)
def _cached_splines(seen: _Seen) -> dict:
    d = seen.design
    out = {}
    for method in SPLINE_METHODS:
        try:
            fit = edge_spline.fit(d, d.spline_tolerance, method)
        except DesignError as exc:
            out[method] = {"error": str(exc)}
            continue
        out[method] = {
            "n_control_points": fit.n_control_points,
            "max_error": fit.max_error,
            "pieces": (fit.pieces_torus, fit.pieces_cone),
        }
    return out


def compute_frame(d: ToolDesign, quality: str, z: float, previous=None):
    """Build the `Frame` of ``d`` at ``quality``; runs on the worker thread.

    A full frame's studies (sweep, spline fits) stay ``None``: `with_studies` adds them. A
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


def with_studies(frame: Frame, sweep: SweepSpec) -> Frame:
    """``frame`` with its versus study over ``sweep`` and its edge-spline fits (worker thread)."""
    start = time.perf_counter()
    d = frame.design
    return dataclasses.replace(
        frame,
        sweep=_sweep(d, sweep),
        splines=_splines(d),
        seconds=frame.seconds + time.perf_counter() - start,
    )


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
    """Lives on the worker thread; one frame per job: `compute_frame` or `with_studies`."""

    done = Signal(object, int)
    failed = Signal(object, int)

    @Slot(object, int)
    def run(self, job, serial):
        try:
            frame = with_studies(*job) if isinstance(job[0], Frame) else compute_frame(*job)
        except Exception as exc:  # the exception itself, its traceback kept: reported, logged
            self.failed.emit(exc, serial)
            return
        self.done.emit(frame, serial)


class Rebuilder(QObject):
    """Schedules `compute_frame` on a worker thread; latest request wins.

    A full frame comes twice: first without its studies, then (unless a newer request is
    waiting) the same frame with them; `busy` until the second.

    Signals
    -------
    frameReady(Frame)
        A frame for the latest design (or an intermediate one during a drag) is ready.
    rebuildFailed(Exception)
        The computation raised (the exception, with its ``__traceback__``); the views keep
        the last frame.
    """

    frameReady = Signal(object)
    rebuildFailed = Signal(object)
    _job = Signal(object, int)

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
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
        self._clock = QElapsedTimer()
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.timeout.connect(self._start_pending)
        self.last: Frame | None = None

    @property
    def busy(self) -> bool:
        """Whether a frame is being computed or waiting to be."""
        return self._busy or self._pending is not None

    def request(self, d: ToolDesign, quality: str, z: float, sweep: SweepSpec) -> None:
        """Ask for a frame; previews are throttled, a newer request replaces a waiting one."""
        self._pending = (d, quality, z, sweep)
        if self._busy:
            return
        wait = 0
        if quality == "preview" and self._clock.isValid():
            wait = max(0, PREVIEW_INTERVAL_MS - self._clock.elapsed())
        if wait == 0:
            self._start_pending()
        elif not self._timer.isActive():
            self._timer.start(wait)

    def _start_pending(self) -> None:
        if self._busy or self._pending is None:
            return
        d, quality, z, self._sweep = self._pending
        self._pending = None
        self._busy = True
        self._serial += 1
        self._clock.start()
        self._job.emit((d, quality, z, self.last), self._serial)

    def _finished(self, frame: Frame, _serial: int) -> None:
        self.last = frame
        # the studies run on the worker while the UI thread draws this frame
        studies = frame.quality == "full" and frame.splines is None and self._pending is None
        if studies:
            self._serial += 1
            self._job.emit((frame, self._sweep), self._serial)
        else:
            self._busy = False
        self.frameReady.emit(frame)
        if not studies:
            self._next()

    def _failed(self, error: Exception, _serial: int) -> None:
        self._busy = False
        self.rebuildFailed.emit(error)
        self._next()

    def _next(self) -> None:
        if self._pending is None:
            return
        if self._pending[1] == "full":
            self._start_pending()
        else:
            wait = max(0, PREVIEW_INTERVAL_MS - self._clock.elapsed())
            self._timer.start(wait)

    def shutdown(self) -> None:
        """Stop the worker thread (waits for the frame in progress)."""
        self._timer.stop()
        self._pending = None
        self._thread.quit()
        self._thread.wait()
