"""FXAA over the part of the frame the scene covers, not over the whole frame.

VTK's FXAA pass (``vtkOpenGLFXAAFilter``) shades every pixel of the renderer: in a software
renderer (llvmpipe) about half of a full frame's render, whatever its settings (search
iterations, thresholds, quality endpoints all cost within 10 %). It changes only pixels next to
a contrast, i.e. next to the drawn props; over the plain gradient background it writes back
what it read. `FXAABox` sets the OpenGL scissor box to the screen box of the renderer's visible
props (their bounding box projected, plus `MARGIN`) at the first draw of the scene's
mappers, after the background is drawn: the props drawn after it and the FXAA pass then shade
only that box, and the picture is the same pixel for pixel.

The box is left off (FXAA everywhere, as VTK does it) when FXAA is off, when a tiled render
(a large screenshot) is under way, and when the camera is inside the props' bounding box.
"""

from __future__ import annotations

import numpy as np
from vtkmodules.vtkCommonCore import vtkCommand

MARGIN = 8  # px around the props' projected bounding box: the line tubes' half width and more
_GL_SCISSOR_TEST = 0x0C11


def screen_box(renderer) -> tuple[int, int, int, int] | None:
    """``(x, y, width, height)`` in window pixels around the renderer's visible props.

    The corners of the props' bounding box (`vtkRenderer.ComputeVisiblePropBounds`) are
    projected by the active camera and widened by `MARGIN`, clipped to the renderer's
    viewport; ``None`` when there is nothing to draw, or the camera is among the props.
    """
    bounds = renderer.ComputeVisiblePropBounds()
    if not bounds[0] <= bounds[1]:
        return None
    corners = np.array(
        [(x, y, z, 1.0) for x in bounds[0:2] for y in bounds[2:4] for z in bounds[4:6]]
    )
    camera = renderer.GetActiveCamera()
    matrix = camera.GetCompositeProjectionTransformMatrix(renderer.GetTiledAspectRatio(), -1, 1)
    m = np.array([[matrix.GetElement(i, j) for j in range(4)] for i in range(4)])
    clip = corners @ m.T
    if np.any(clip[:, 3] <= 0):
        return None  # a corner behind the camera: its projection would be meaningless
    ndc = clip[:, :2] / clip[:, 3:]
    (width, height), (x0, y0) = renderer.GetSize(), renderer.GetOrigin()
    x = x0 + (ndc[:, 0] + 1) / 2 * width
    y = y0 + (ndc[:, 1] + 1) / 2 * height
    left, bottom = (
        max(int(np.floor(x.min())) - MARGIN, x0),
        max(int(np.floor(y.min())) - MARGIN, y0),
    )
    right = min(int(np.ceil(x.max())) + MARGIN, x0 + width)
    top = min(int(np.ceil(y.max())) + MARGIN, y0 + height)
    if right <= left or top <= bottom:
        return None
    return left, bottom, right - left, top - bottom


class FXAABox:
    """Keeps a renderer's FXAA pass to the screen box of its props (see the module notes).

    Parameters
    ----------
    renderer : vtkOpenGLRenderer
        The renderer whose FXAA is limited; its render window's OpenGL state gets the box.
    """

    def __init__(self, renderer):
        self.renderer = renderer
        self.box: tuple[int, int, int, int] | None = None  # this render's box, until set
        self.last: tuple[int, int, int, int] | None = None  # the box of the last render
        self._hooked: list = []  # the polydata mappers observed
        self._mappers: list = []
        renderer.AddObserver(vtkCommand.StartEvent, self._start)

    def watch(self, mapper) -> None:
        """Set the box at the first draw of ``mapper`` (a pyvista mapper or a VTK one).

        A ``vtkDataSetMapper`` draws through a polydata mapper it makes at its first render:
        that one is watched once it exists (`_start`).
        """
        self._mappers.append(mapper)

    def _start(self, _renderer, _event) -> None:
        """Before a render: the box of this render, and mappers made since the last one."""
        for mapper in self._mappers:
            inner = mapper.GetPolyDataMapper() if hasattr(mapper, "GetPolyDataMapper") else mapper
            if inner is not None and not any(inner is h for h in self._hooked):
                self._hooked.append(inner)
                inner.AddObserver(vtkCommand.UpdateShaderEvent, self._draw)
        window = self.renderer.GetRenderWindow()
        tiled = tuple(window.GetTileScale()) != (1, 1)
        self.box = None if tiled or not self.renderer.GetUseFXAA() else screen_box(self.renderer)
        self.last = self.box

    def _draw(self, _mapper, _event, *_program) -> None:
        """A watched mapper's draw (after the background): the scissor box, once a render."""
        if self.box is None:
            return
        state = self.renderer.GetRenderWindow().GetState()
        state.vtkglEnable(_GL_SCISSOR_TEST)
        state.vtkglScissor(*self.box)
        self.box = None
