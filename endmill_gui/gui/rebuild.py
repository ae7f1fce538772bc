"""Regeneration off the UI process: a `Frame` of everything the views draw, for one design.

`Rebuilder` asks for the work of a design through `jobs.Slot`s, in worker processes, so none
of it holds the interpreter lock the UI thread needs: its frame (`frame_parts`: the body in
the "frames" lane and, beside it, the edges, the section and the curves along z in the
"outlines" lane) and the studies of a full frame (`studies.versus`, `studies.splines`) in the
"studies" lane, once the frame's compute returns (while the UI thread paints the frame; beside
the frame they would take CPU from it). The UI process only wraps the frame's arrays into
PolyData (`Frame.from_parts`). While a slider is dragged it asks for `preview` frames (latest
wins: a step computing is shown as it comes, the latest one waiting follows it); after the
drag a `full` frame and, with it, its studies, shown as they arrive (the frame first).

A held slider at rest (its preview frame in, no newer step for `AHEAD_MS`: the "rests"
tuning) starts its design's studies, kept by what they depend on (`studies.sweep_key`,
`studies.spline_key`): the release asks for the same design and finds them in or computing;
once they are in, `resting` tells the window's other slow work (the Cutting dock's analysis).
A newer design's request stops the studies of another at their next part.

Only the studies whose docks are on screen are computed (`Rebuilder.wants`); one that comes on
screen later asks for its part then (`Rebuilder.request_studies`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, Qt, QTimer, Signal

from ..model import ToolDesign
from ..render.scene import SceneData, scene_from
from ..work import frame_parts, studies, tunings
from ..work.frame_parts import EDGE_SAMPLES  # noqa: F401 -- bench_mesh
from ..work.frame_parts import along_z as _along_z  # noqa: F401 -- bench_end_sections
from ..work.sweeps import SweepSpec
from . import jobs

STUDIES_KEPT = 32  # results of studies kept for designs seen again
AHEAD_MS = 20  # a held slider's rest after its preview frame before its studies start (ms)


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
        The viewport's PolyData of this frame, wrapped from the worker's arrays.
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
        ``None`` until computed (`studies.versus`), or while its plot is not on screen.
    splines : dict of str to dict or None
        Per fit method: ``"n_control_points"``, ``"max_error"`` (mm), or ``"error"``;
        ``None`` until computed (`studies.splines`), or while its table is not on screen.
    seconds : float
        Time the worker process spent computing the frame (its studies not included).
    studies_pid : int or None
        The worker process the studies ran in (``None``: not run for this frame, e.g. kept).
    pid : int or None
        The worker process the frame was computed in.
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
    pid: int | None = None

    @classmethod
    def from_parts(cls, parts: frame_parts.FrameParts, pid: int | None = None) -> Frame:
        """The frame of `frame_parts.frame_parts`'s ``parts``: its arrays wrapped into PolyData."""
        return cls(
            design=parts.design,
            quality=parts.quality,
            z=parts.z,
            body=parts.scene.mesh,
            scene=scene_from(parts.scene),
            edges=parts.scene.cutting_edges,
            section=parts.section,
            properties=parts.properties,
            placement=parts.placement,
            along_z=parts.along_z,
            seconds=parts.seconds,
            pid=pid,
        )


def _study_keys(d: ToolDesign, spec: SweepSpec) -> tuple:
    """What ``d``'s studies depend on: (the versus study's `sweep_key`, the fits' `spline_key`)."""
    return studies.sweep_key(d, spec.field, spec.values), studies.spline_key(d)


class Rebuilder(QObject):
    """Asks for a design's frame and studies in worker processes (`jobs.Slot`); latest wins.

    A frame request supersedes the frame computing, which is still shown as it comes. A full
    request also starts its studies once its frame's compute returns, those that ``wants()``
    says are on screen; the full frame comes first without them if they are not in yet, then
    again with them (unless a newer request came meanwhile); `busy` until then. A preview frame
    that is the latest starts its design's studies `AHEAD_MS` after it is emitted, unless a
    newer request came: a held slider at rest, whose release asks for the same design; they
    are kept, not shown (nor `busy`), and the release's full frame finds them in or computing.

    Attributes
    ----------
    wants : callable () -> (bool, bool)
        Whether the versus study and the spline fits are on screen (default: both).

    Signals
    -------
    frameReady(Frame)
        A frame for the latest design (or an intermediate one during a drag) is ready.
    fullRequested(ToolDesign)
        A full frame of this design was asked for (its other slow work may start now).
    resting(ToolDesign)
        A held slider's design at rest, its studies in: what its release will ask for (the
        window's other slow work for it may start; after the studies, not beside them).
    rebuildFailed(Exception)
        The computation raised (the exception, its remote traceback as ``__cause__``); the
        views keep the last frame. A dead worker process is replaced for the next request.
    """

    frameReady = Signal(object)
    fullRequested = Signal(object)
    resting = Signal(object)
    rebuildFailed = Signal(object)
    _studiesIn = Signal()  # queued: after what the views do with the frame just emitted

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        jobs.start(jobs.FRAME_LANES)
        self._studiesIn.connect(self._attach_studies, Qt.ConnectionType.QueuedConnection)
        self._frames = jobs.Slot("frames", self._frame_done, stale=self._frame_passed)
        self._studies = (  # the versus study, the edge-spline fits
            jobs.Slot("studies", self._study_done, kept=STUDIES_KEPT),
            jobs.Slot("studies", self._study_done, kept=STUDIES_KEPT, stops=True),
        )
        self._full: tuple | None = None  # (design, sweep) of a full request: its studies next
        self._wanted: tuple | None = None  # (design, keys, on screen) of a full frame's studies
        self.wants: Callable[[], tuple[bool, bool]] = lambda: (True, True)
        self._studies_pid: int | None = None  # where they ran (``None``: kept from before)
        self.last: Frame | None = None
        self._sweep: SweepSpec | None = None  # of the latest request
        self._ahead = QTimer(self, singleShot=True, interval=AHEAD_MS)
        self._ahead.timeout.connect(self._studies_ahead)
        self._resting: ToolDesign | None = None  # at rest, its studies computing

    @property
    def busy(self) -> bool:
        """Whether a frame or its studies are being computed or waiting to be."""
        return self._frames.busy or self._wanted is not None

    def request(self, d: ToolDesign, quality: str, z: float, sweep: SweepSpec) -> None:
        """Ask for a frame: it starts at once on an idle lane, else when the lane is free.

        A newer request replaces one that is waiting, and stops studies of another design.
        A full one starts its studies when its frame's compute returns.
        """
        self._ahead.stop()
        self._resting = None
        for slot, key in zip(self._studies, _study_keys(d, sweep), strict=True):
            if slot.busy and slot.key != key:
                slot.cancel()
        self._sweep, self._wanted = sweep, None
        self._full = (d, sweep) if quality == "full" else None
        self._frames.submit_all(
            ("frames", frame_parts.body_part, (d, quality)),
            ("outlines", frame_parts.outline_part, (d, quality, z)),
        )
        if quality == "full":
            self.fullRequested.emit(d)

    def _frame(self, outcome: jobs.Outcome) -> Frame | None:
        """The frame of ``outcome`` (a preview with the last studies); ``None`` if it failed."""
        if outcome.error is not None:
            self.rebuildFailed.emit(outcome.error)
            return None
        frame = Frame.from_parts(frame_parts.assemble(*outcome.value), outcome.pid)
        if frame.quality == "preview" and self.last is not None:
            frame = dataclasses.replace(frame, sweep=self.last.sweep, splines=self.last.splines)
        return frame

    def _frame_passed(self, outcome: jobs.Outcome) -> None:
        """A frame that a newer request superseded: shown as a step on the way."""
        frame = self._frame(outcome)
        if frame is not None:
            self.last = frame
            self.frameReady.emit(frame)

    def _frame_done(self, outcome: jobs.Outcome) -> None:
        full, self._full = self._full, None
        if full is not None and outcome.error is None:  # computing while the frame is painted
            self._start_studies(*full)
        frame = self._frame(outcome)
        if frame is None or (frame.quality == "full" and self._studied(frame)):
            return
        self.last = frame
        self.frameReady.emit(frame)
        if frame.quality == "preview" and tunings.on("rests"):
            self._ahead.start()

    def _studied(self, frame: Frame) -> bool:
        """Show ``frame`` with its studies on screen if they are in (``False``: not yet).

        A study off screen comes along if it was kept for this design, else it is ``None``.
        """
        if self._wanted is None or self._wanted[0] != frame.design:
            return False
        _, keys, on = self._wanted
        found = [slot.result(key) for slot, key in zip(self._studies, keys, strict=True)]
        if any(wanted and value is None for wanted, value in zip(on, found, strict=True)):
            return False
        self._wanted = None
        self.last = dataclasses.replace(
            frame, sweep=found[0], splines=found[1], studies_pid=self._studies_pid
        )
        self.frameReady.emit(self.last)
        return True

    def request_studies(self, d: ToolDesign, spec: SweepSpec) -> bool:
        """A study came on screen: compute those of ``d`` on screen that are not in yet.

        Only while a full frame of ``d`` is asked for or shown (a drag's release asks anew;
        a frame still computing starts those on screen when it returns).
        Returns whether any is to come (`busy` until they are shown with the frame).
        """
        asked = self._wanted is not None and self._wanted[0] == d
        last = self.last
        shown = last is not None and last.quality == "full" and last.design == d
        if not asked and not (shown and not self._frames.busy):
            return False
        if not asked:
            have = (last.sweep is not None, last.splines is not None)
            if all(h or not w for h, w in zip(have, self.wants(), strict=True)):
                return False  # the frame shown has every study on screen
        self._start_studies(d, spec)
        self._studiesIn.emit()  # those kept are shown at once
        return True

    def _studies_ahead(self) -> None:
        """The latest preview's design at rest: its studies on screen start, to be kept.

        Every request stops the timer, so when it fires the frame shown last is that preview
        and no frame is computing or waiting.
        """
        self._resting = self.last.design
        self._submit_studies(self._resting, self._sweep, tuple(self.wants()))
        self._rested()

    def _rested(self) -> None:
        """Tell `resting` once the resting design's own studies are in."""
        if self._resting is not None and not any(slot.busy for slot in self._studies):
            d, self._resting = self._resting, None
            self.resting.emit(d)

    def _start_studies(self, d: ToolDesign, spec: SweepSpec) -> None:
        """Ask for ``d``'s studies on screen: kept ones at once, others from the studies lane."""
        on = tuple(self.wants())
        self._wanted, self._studies_pid = (d, self._submit_studies(d, spec, on), on), None

    def _submit_studies(self, d: ToolDesign, spec: SweepSpec, on: tuple) -> tuple:
        """Submit ``d``'s studies that ``on`` asks for and that are not kept; their keys."""
        keys = _study_keys(d, spec)
        calls = ((studies.versus, d, spec.field, spec.values), (studies.splines, d))
        for slot, key, wanted, call in zip(self._studies, keys, on, calls, strict=True):
            if wanted and slot.result(key) is None:
                slot.submit(*call, key=key)
        return keys

    def _study_done(self, outcome: jobs.Outcome) -> None:
        if self._wanted is not None and outcome.key in self._wanted[1]:
            if outcome.error is not None:
                self._wanted = None
                self.rebuildFailed.emit(outcome.error)
            self._studies_pid = outcome.pid
            self._studiesIn.emit()
        self._rested()

    def _attach_studies(self) -> None:
        frame = self.last
        if frame is not None and frame.quality == "full" and not self._frames.busy:
            self._studied(frame)

    def shutdown(self) -> None:
        """Drop every request (window closing): waiting jobs dropped, later results ignored."""
        self._wanted = self._full = self._resting = None
        self._ahead.stop()
        for slot in (self._frames, *self._studies):
            slot.cancel()
