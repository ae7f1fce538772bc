"""The 3D viewport (pyvistaqt QtInteractor) with camera presets and in-place mesh updates.

The body is coloured by face label, the cutting edges are bright tubes of lines, the envelope
is an optional translucent surface, and the section at the chosen z is drawn on the body as a
bright outline. Meshes are created once and then overwritten in place (``copy_from``), so the
camera stays where the user put it while parameters change.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from PySide6.QtCore import Signal
from PySide6.QtWidgets import QVBoxLayout, QWidget
from pyvistaqt import QtInteractor

from ..model import section
from ..model.solid import REGION_NAMES
from .rebuild import Frame

CAMERA_PRESETS = ("iso", "front", "side", "top", "tip")
BACKGROUND = ("#f4f6f8", "#c9d2dc")  # bottom, top of the gradient
# one colour per face label (`solid.REGION_NAMES`): carbide greys, rake face and land tinted
REGION_COLORS = {
    "tip": "#8d99a6",
    "rake face": "#5b8fc7",
    "flute": "#aab4be",
    "clearance": "#7f8b97",
    "land": "#d9a441",
    "neck": "#98a3ae",
    "shank": "#b8c1ca",
    "end face": "#8d99a6",
}
EDGE_COLOR = "#ff2d2d"
SECTION_COLOR = "#00a676"
_ENVELOPE_STEPS = (120, 72)  # samples along z, around the axis


def region_rgb(labels: np.ndarray) -> np.ndarray:
    """RGB colours (T, 3) uint8 of the face labels ``labels`` (T,)."""
    table = np.array(
        [pv.Color(REGION_COLORS[name]).int_rgb for name in REGION_NAMES], dtype=np.uint8
    )
    return table[np.asarray(labels, dtype=int)]


def body_polydata(mesh) -> pv.PolyData:
    """A `solid.BodyMesh` as PolyData with the face label (``region``) and its colour."""
    poly = pv.PolyData.from_regular_faces(mesh.points, mesh.triangles)
    poly.cell_data["region"] = mesh.regions
    poly.cell_data["rgb"] = region_rgb(mesh.regions)
    return poly


def _lines(curves: list[np.ndarray], closed: bool = False) -> pv.PolyData:
    """One PolyData of polylines (each curve (N, 3))."""
    points = np.vstack(curves)
    cells, start = [], 0
    for curve in curves:
        ids = list(range(start, start + len(curve)))
        if closed:
            ids.append(start)
        cells.append([len(ids), *ids])
        start += len(curve)
    return pv.PolyData(points, lines=np.concatenate(cells))


def envelope_surface(d) -> pv.StructuredGrid:
    """The outer surface of revolution r(z) over the whole tool (mm)."""
    nz, nt = _ENVELOPE_STEPS
    z = np.linspace(d.tip_z + 1e-6, d.shank_end, nz)
    r = section.outer_radius(d, z)
    t = np.linspace(0.0, 2 * np.pi, nt)
    rr, tt = np.meshgrid(r, t, indexing="ij")
    zz = np.broadcast_to(z[:, None], rr.shape)
    return pv.StructuredGrid(rr * np.cos(tt), rr * np.sin(tt), zz)


class Viewport(QWidget):
    """QtInteractor showing one `Frame`; `frameShown` after each render."""

    frameShown = Signal(object)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.plotter = QtInteractor(self, auto_update=False, multi_samples=0)
        layout.addWidget(self.plotter.interactor)
        p = self.plotter
        p.set_background(BACKGROUND[0], top=BACKGROUND[1])
        p.add_axes(line_width=2, color="#303030")
        p.enable_anti_aliasing("fxaa")
        self.body = pv.PolyData()
        self.edges = pv.PolyData()
        self.section = pv.PolyData()
        self.envelope = pv.StructuredGrid()
        self.actors: dict = {}
        self._camera_set = False
        self.frame: Frame | None = None

    # --- content -------------------------------------------------------------------------
    def show_frame(self, frame: Frame) -> None:
        """Show ``frame``: update the body, edges, envelope and section outline in place."""
        d = frame.design
        self.frame = frame
        self.body.copy_from(body_polydata(frame.body))
        self.edges.copy_from(_lines(frame.edges))
        ring = np.column_stack([frame.section, np.full(len(frame.section), frame.z)])
        self.section.copy_from(_lines([ring], closed=True))
        if not self.actors:
            self.envelope.copy_from(envelope_surface(d))
            self._add_actors()
        elif self.actors["envelope"].GetVisibility():
            self.envelope.copy_from(envelope_surface(d))
        if not self._camera_set:
            self.camera("iso")
            self._camera_set = True
        self.plotter.render()
        self.frameShown.emit(frame)

    def _add_actors(self) -> None:
        p = self.plotter
        self.actors["body"] = p.add_mesh(
            self.body, scalars="rgb", rgb=True, smooth_shading=True, split_sharp_edges=False,
            specular=0.4, specular_power=25, diffuse=0.85, ambient=0.2, name="body",
        )  # fmt: skip
        self.actors["edges"] = p.add_mesh(
            self.edges, color=EDGE_COLOR, line_width=4, render_lines_as_tubes=True, name="edges"
        )
        self.actors["section"] = p.add_mesh(
            self.section, color=SECTION_COLOR, line_width=5, render_lines_as_tubes=True,
            name="section",
        )  # fmt: skip
        self.actors["envelope"] = p.add_mesh(
            self.envelope, color="#4a90d9", opacity=0.15, name="envelope", show_edges=False
        )
        self.actors["envelope"].SetVisibility(False)

    def set_visible(self, name: str, visible: bool) -> None:
        """Show or hide ``"edges"``, ``"section"`` or ``"envelope"``."""
        if name in self.actors:
            if name == "envelope" and visible and self.frame is not None:
                self.envelope.copy_from(envelope_surface(self.frame.design))
            self.actors[name].SetVisibility(bool(visible))
            self.plotter.render()

    # --- camera --------------------------------------------------------------------------
    def camera(self, preset: str) -> None:
        """Camera preset: ``iso``, ``front`` (from -y), ``side`` (from +x), ``top``, ``tip``.

        ``top`` looks down the axis from the shank (+z), ``tip`` up from below the tip.
        """
        p = self.plotter
        views = {
            "iso": lambda: p.view_vector((1.0, -1.0, 0.6), viewup=(0, 0, 1)),
            "front": lambda: p.view_vector((0.0, -1.0, 0.0), viewup=(0, 0, 1)),
            "side": lambda: p.view_vector((1.0, 0.0, 0.0), viewup=(0, 0, 1)),
            "top": lambda: p.view_vector((0.0, 0.0, 1.0), viewup=(0, 1, 0)),
            "tip": lambda: p.view_vector((0.0, 0.0, -1.0), viewup=(0, 1, 0)),
        }
        if preset not in views:
            raise ValueError(f"unknown camera preset {preset!r}; one of {CAMERA_PRESETS}")
        views[preset]()
        p.reset_camera()
        p.render()

    def set_parallel(self, parallel: bool) -> None:
        """Parallel (orthographic) or perspective projection."""
        if parallel:
            self.plotter.enable_parallel_projection()
        else:
            self.plotter.disable_parallel_projection()
        self.plotter.render()

    # --- images --------------------------------------------------------------------------
    def image(self, scale: int = 1, transparent: bool = False) -> np.ndarray:
        """The viewport image at ``scale`` x its size, (H, W, 3 or 4) uint8."""
        return self.plotter.screenshot(
            None, transparent_background=transparent, return_img=True, scale=scale
        )

    def close(self) -> bool:
        """Close the plotter and its render window."""
        self.plotter.close()
        return super().close()
