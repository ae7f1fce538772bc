"""One scene builder for the GUI viewport and the off-screen screenshots.

`ToolScene` adds its actors to a given `pyvista.Plotter` (a pyvistaqt ``QtInteractor`` is one)
once, and `ToolScene.update` replaces the meshes' contents in place for a new design, so the
camera stays where the user put it.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from matplotlib.colors import ListedColormap

from ..model import solid
from ..model.design import ToolDesign
from . import mesh

# carbide grey body; rake faces and lands a touch lighter so the cutting geometry reads
REGION_COLORS = {
    "tip": "#8f969e",
    "rake face": "#c9cfd6",
    "flute": "#7d848c",
    "clearance": "#a3aab2",
    "land": "#e2e6ea",
    "neck": "#8a9098",
    "shank": "#9aa0a7",
    "end face": "#868c94",
}
EDGE_COLOR = "#ff8c1a"
SECTION_COLOR = "#1f9bff"
ENVELOPE_COLOR = "#6fb7ff"
BACKGROUND = "#f4f5f7"
VIEWS = ("iso", "front", "side", "top", "tip")


class ToolScene:
    """The body, its cutting edges, the envelope and one section outline on a plotter.

    Parameters
    ----------
    plotter : pyvista.Plotter
        Where the actors go (off-screen plotter or a pyvistaqt ``QtInteractor``).
    show_edges, show_envelope : bool
        Initial visibility of the cutting edges and of the translucent envelope.
    """

    def __init__(self, plotter: pv.Plotter, show_edges: bool = True, show_envelope: bool = False):
        self.plotter = plotter
        self.design: ToolDesign | None = None
        self.section_z: float | None = None
        self.body = pv.PolyData()
        self.edges = pv.PolyData()
        self.envelope = pv.PolyData()
        self.section = pv.PolyData()
        self._actors: dict[str, object] = {}
        self._visible = {"edges": show_edges, "envelope": show_envelope, "section": False}
        plotter.set_background(BACKGROUND)

    def _add(self) -> None:
        """Add the actors once, the first time there is data."""
        cmap = ListedColormap([REGION_COLORS[n] for n in solid.REGION_NAMES])
        p = self.plotter
        self._actors["body"] = p.add_mesh(
            self.body, scalars="region", cmap=cmap, clim=(-0.5, len(cmap.colors) - 0.5),
            show_scalar_bar=False, smooth_shading=True, specular=0.4, specular_power=30,
            name="body",
        )  # fmt: skip
        self._actors["edges"] = p.add_mesh(
            self.edges, color=EDGE_COLOR, line_width=4, render_lines_as_tubes=True, name="edges"
        )
        self._actors["envelope"] = p.add_mesh(
            self.envelope, color=ENVELOPE_COLOR, opacity=0.18, name="envelope"
        )
        self._actors["section"] = p.add_mesh(
            self.section, color=SECTION_COLOR, line_width=5, render_lines_as_tubes=True,
            name="section",
        )  # fmt: skip
        for name, visible in self._visible.items():
            self._actors[name].SetVisibility(visible)

    def update(self, d: ToolDesign, quality: str = "full") -> None:
        """Show design ``d``: meshes replaced in place, camera kept (reset the first time)."""
        first = self.design is None
        self.design = d
        self.body.copy_from(mesh.shaded_polydata(mesh.body_polydata(d, quality)))
        self.edges.copy_from(mesh.edges_polydata(d))
        self.envelope.copy_from(mesh.envelope_polydata(d))
        self._update_section()
        if first:
            self._add()
            self.view("iso")
        self.plotter.render()

    def _update_section(self) -> None:
        """Outline at `section_z`, or (hidden) half way up the flutes when there is none."""
        if self.design is not None:
            d = self.design
            z = d.flute_end / 2 if self.section_z is None else self.section_z
            z = float(np.clip(z, d.tip_z, d.shank_end))
            self.section.copy_from(mesh.section_polydata(d, z))

    def set_section(self, z: float | None) -> None:
        """Outline the section at height ``z`` (mm); ``None`` hides it."""
        self.section_z = z
        self._visible["section"] = z is not None
        self._update_section()
        if "section" in self._actors:
            self._actors["section"].SetVisibility(z is not None)

    def set_visible(self, name: str, visible: bool) -> None:
        """Show or hide ``"edges"`` or ``"envelope"``."""
        self._visible[name] = visible
        if name in self._actors:
            self._actors[name].SetVisibility(visible)

    def view(self, name: str) -> None:
        """Set a camera preset; the whole tool fits the view.

        ``iso``, ``front`` (from -y), ``side`` (from +x), ``top`` (from the shank, +z) or
        ``tip`` (from below, -z).
        """
        if name not in VIEWS:
            raise ValueError(f"unknown view {name!r}; choose one of {', '.join(VIEWS)}")
        p = self.plotter
        if name == "iso":
            p.view_vector((1.0, -1.0, 0.6), viewup=(0.0, 0.0, 1.0))
        elif name == "front":
            p.view_xz()
        elif name == "side":
            p.view_yz()
        elif name == "top":
            p.view_xy()
        else:
            p.view_xy(negative=True)
        p.reset_camera()
