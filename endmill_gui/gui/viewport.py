"""The 3D viewport: a pyvistaqt QtInteractor drawn by the shared `render.scene.ToolScene`.

The same scene draws the off-screen screenshots (``endmill screenshot``), so the window and the
exported pictures look alike: palette, lighting, camera presets, framing. A frame's scene data
(display body with normals, edges, envelope, section outline) are computed in the frames
process (`frame_parts.frame_parts`) and wrapped into PolyData on arrival
(`rebuild.Frame.from_parts`); here they are only swapped into the existing actors (shallow copies)
and rendered, so the camera stays where the user put it while parameters change, unless the
tool's size changes by more than `REFRAME_RATIO` since it was last framed: then the camera
frames it again from the same direction (`auto_frame`, View ▸ Re-frame on size changes).

The viewport is a native window of its own (``WA_NativeWindow``). Its ``QOpenGLWidget`` is then
composited into this window only: without it the whole main window switches to OpenGL
composition, and under a software renderer (Xvfb, llvmpipe) every repaint of any widget (a
slider step, a label, a plot) redrew and swapped the full window.

A software renderer's time goes with the pixels, not the triangles: preview frames (a drag)
are rendered at `PREVIEW_SCALE` of the viewport's pixels per side and stretched to it by the
blit, three times faster; a full frame, a click or the wheel in the viewport restores the full
resolution. A full frame's FXAA shades only the tool's screen box (`render.fxaa`).

The wheel zooms toward the point under the cursor, which stays under it (`Viewport.zoom`): the
body's surface there, or the focal plane's point where the cursor is beside the tool. The
camera moves along the cursor's ray, so it meets no surface on its way, and stops short of the
point; the clipping range is reset before every render, so nothing shown is clipped away.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from PySide6.QtCore import QEvent, Qt, QTimer, Signal
from PySide6.QtWidgets import QVBoxLayout, QWidget
from pyvistaqt import QtInteractor
from vtkmodules.vtkCommonCore import reference, vtkCommand
from vtkmodules.vtkCommonDataModel import vtkStaticCellLocator
from vtkmodules.vtkRenderingCore import vtkCamera

from ..render import scene
from .rebuild import Frame

CAMERA_PRESETS = scene.VIEWS
REFRAME_RATIO = 1.3  # size change (either way) since the last framing that re-frames
PREVIEW_SCALE = 0.5  # a preview frame's render size per side, as a fraction of the viewport's
WHEEL_ZOOM = 1.21  # zoom factor of one wheel step (120 eighths of a degree), as VTK's dolly
NEAR_TOLERANCE = 0.001  # the near clipping plane's distance over the far one's
NEAR_MARGIN = 4.0  # closest approach of the camera to a surface, × the near plane's distance
CLOSEST = 0.01  # closest approach of the camera to the point it zooms to, × the tool's size
FARTHEST = 20.0  # farthest distance (perspective) or half-height (parallel), × the tool's size


def cursor_ray(camera: vtkCamera, aspect: float, x: float, y: float) -> np.ndarray:
    """Points (2, 3) in mm where the ray under a cursor meets the near and far planes.

    ``x`` and ``y`` are the cursor's position as fractions of the view's width and height
    from its top left corner; ``aspect`` is the view's width over its height.
    """
    matrix = camera.GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0)
    world_to_ndc = np.array([[matrix.GetElement(i, j) for j in range(4)] for i in range(4)])
    ndc = np.array([[2 * x - 1, 1 - 2 * y, z, 1.0] for z in (-1.0, 1.0)])
    ends = ndc @ np.linalg.inv(world_to_ndc).T
    return ends[:, :3] / ends[:, 3:]


def tool_size(body: pv.PolyData) -> float:
    """Diagonal of the body's bounding box (mm): what the camera framing depends on."""
    x0, x1, y0, y1, z0, z1 = body.bounds
    return float(np.linalg.norm([x1 - x0, y1 - y0, z1 - z0]))


class Viewport(QWidget):
    """QtInteractor showing one `Frame` through a `scene.ToolScene`; `frameShown` after render.

    The body, edges, section outline and envelope are the scene's PolyData (`body`, `edges`,
    `section`, `envelope`), updated in place.
    """

    frameShown = Signal(object)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.plotter = QtInteractor(self, auto_update=False, multi_samples=0)
        # none of PyVista's debugging keys (b adds a mouse observer, v and the arrows move the
        # camera past `zoom`'s limits, plus and minus widen the lines) nor the interactor
        # style's (w wireframe, r reset camera, 3 stereo, e exit): the menus have the views
        self.plotter.iren.clear_key_event_callbacks()
        self.plotter.iren.interactor.RemoveObservers("CharEvent")
        layout.addWidget(self.plotter.interactor)
        self.scene = scene.ToolScene(self.plotter, axes=True)
        self.scene.set_visible("section", True)
        self.plotter.interactor.installEventFilter(self)
        renderer = self.plotter.renderer
        renderer.SetNearClippingPlaneTolerance(NEAR_TOLERANCE)
        # every render: the depth range of what is shown (before FXAA's box, `render.fxaa`)
        renderer.AddObserver(vtkCommand.StartEvent, self._clip, 1.0)
        self._locator: tuple[int, vtkStaticCellLocator] | None = None  # (body's time, it)
        self._line_scale = 1.0  # what the scene's lines are scaled by (`set_resolution`)
        # after the plotter: made native before it, its QOpenGLWidget gets no framebuffer
        self.setAttribute(Qt.WidgetAttribute.WA_NativeWindow)  # see the module notes
        self.frame: Frame | None = None
        self.auto_frame = True
        self._framed_size: float | None = None
        self._framed_camera: tuple | None = None  # the camera as the last framing left it
        self._framed_view = "iso"  # the preset of the last framing (what it frames)

    @property
    def body(self) -> pv.PolyData:
        """The body as drawn: display mesh split by region, one cell per body triangle."""
        return self.scene.body

    @property
    def edges(self) -> pv.PolyData:
        """The cutting edges as drawn, one polyline per tooth."""
        return self.scene.edges

    @property
    def section(self) -> pv.PolyData:
        """The section outline at the chosen height, as drawn on the body."""
        return self.scene.section

    @property
    def envelope(self) -> pv.PolyData:
        """The translucent envelope surface (hidden unless switched on)."""
        return self.scene.envelope

    def show_frame(self, frame: Frame) -> None:
        """Swap ``frame``'s scene data into the actors and render (camera kept)."""
        self.frame = frame
        # first the render size: the scene frames its first frame for it, shown yet or not
        self.set_resolution(PREVIEW_SCALE if frame.quality == "preview" else 1.0)
        self.scene.show(frame.scene, render=False)
        size = tool_size(frame.scene.body)
        if self._framed_size is None:
            self._framed()
        elif self.auto_frame and not (
            1 / REFRAME_RATIO <= size / self._framed_size <= REFRAME_RATIO
        ):
            self.scene.refit(self._framed_view)
            self._framed()
        self.plotter.render()
        self.frameShown.emit(frame)

    def set_resolution(self, scale: float) -> None:
        """Render at ``scale`` × the viewport's device pixels per side, lines scaled alike."""
        widget = self.plotter.interactor
        dpr = widget.devicePixelRatioF()
        size = tuple(max(1, round(n * dpr * scale)) for n in (widget.width(), widget.height()))
        window = self.plotter.render_window
        if tuple(window.GetSize()) != size:  # a resize of the widget sets the full size
            window.SetSize(*size)
        if scale != self._line_scale:
            self._line_scale = scale
            self.scene.scale_lines(scale)

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 -- Qt's name
        """A click or the wheel in the viewport (camera moves): back to full resolution.

        The wheel zooms toward the point under the cursor (`zoom`), not VTK's dolly toward
        the focal point, which took the camera into the tool.
        """
        if event.type() in (QEvent.Type.MouseButtonPress, QEvent.Type.Wheel):
            self.set_resolution(1.0)
        if event.type() == QEvent.Type.Wheel and watched is self.plotter.interactor:
            widget, position = self.plotter.interactor, event.position()
            steps = event.angleDelta().y() / 120
            if steps and self.frame is not None:
                self.zoom(position.x() / widget.width(), position.y() / widget.height(), steps)
            return True
        return super().eventFilter(watched, event)

    def _clip(self, *_args) -> None:
        self.plotter.renderer.ResetCameraClippingRange()

    def pick(self, start, end) -> np.ndarray | None:
        """The first point (mm) of the body on the segment ``start``-``end``, ``None`` if none."""
        body = self.scene.body
        if body.n_cells == 0:
            return None
        if self._locator is None or self._locator[0] != body.GetMTime():
            locator = vtkStaticCellLocator()
            locator.SetDataSet(body)
            locator.BuildLocator()
            self._locator = (body.GetMTime(), locator)
        t, point, pcoords = reference(0.0), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        sub, cell = reference(0), reference(0)
        hit = self._locator[1].IntersectWithLine(start, end, 0.0, t, point, pcoords, sub, cell)
        return np.array(point) if hit else None

    def zoom(self, x: float, y: float, steps: float) -> None:
        """Zoom by `WHEEL_ZOOM` ** ``steps`` toward the point under the cursor, kept under it.

        The point is the body's surface under the cursor at ``x``, ``y`` (fractions of the
        view's width and height from its top left), or where no body is, the focal plane's.
        In perspective the camera moves toward it along the cursor's ray, which meets no
        surface before it, and stops short of it by `CLOSEST` × the tool's size, or
        `NEAR_MARGIN` × the near clipping plane's distance if that is more. In parallel
        projection the scale shrinks about it, down to `CLOSEST` × the tool's size.
        """
        renderer = self.plotter.renderer
        camera = renderer.GetActiveCamera()
        widget = self.plotter.interactor
        start, end = cursor_ray(camera, widget.width() / max(widget.height(), 1), x, y)
        position, focal = np.array(camera.GetPosition()), np.array(camera.GetFocalPoint())
        normal = (focal - position) / np.linalg.norm(focal - position)
        target = self.pick(start, end)
        if target is None:  # the focal plane under the cursor
            ray = end - start
            target = start + ray * ((focal - start) @ normal) / (ray @ normal)
        size = tool_size(self.scene.body)
        factor = WHEEL_ZOOM**steps
        if camera.GetParallelProjection():
            now = camera.GetParallelScale()
        else:
            now = float(np.linalg.norm(target - position))
        wanted = now / factor
        if factor > 1:  # in: never closer than the closest (nor back out to it)
            closest = CLOSEST * size
            if not camera.GetParallelProjection():
                closest = max(closest, NEAR_MARGIN * camera.GetClippingRange()[0])
            wanted = max(wanted, min(now, closest))
        else:
            wanted = min(wanted, max(now, FARTHEST * size))
        ratio = wanted / now
        if camera.GetParallelProjection():
            offset = target - focal
            shift = (1 - ratio) * (offset - normal * (offset @ normal))  # across the view only
            camera.SetParallelScale(wanted)
            camera.SetFocalPoint(*(focal + shift))
            camera.SetPosition(*(position + shift))
        else:
            camera.SetPosition(*(target + ratio * (position - target)))
            camera.SetFocalPoint(*(target + ratio * (focal - target)))
        self.plotter.render()

    def _camera_state(self) -> tuple:
        camera = self.plotter.camera
        return (camera.position, camera.focal_point, camera.up, camera.parallel_scale)

    def _framed(self) -> None:
        """Remember the tool size and the camera of a framing just done."""
        self._framed_size = tool_size(self.frame.scene.body)
        self._framed_camera = self._camera_state()

    def resizeEvent(self, event) -> None:  # noqa: N802 -- Qt's name
        """A new frame shape re-frames the tool, unless the user has moved the camera since."""
        super().resizeEvent(event)
        QTimer.singleShot(0, self, self._refit_untouched)

    def _refit_untouched(self) -> None:
        """Frame the last preset again for the new shape, its orientation chosen anew.

        A preset lays the tool along the longer side of the viewport (`scene.view`); the
        viewport may still have been portrait when the first frame was framed at start-up.
        """
        if self.frame is None or not self.auto_frame or self.plotter.render_window is None:
            return  # nothing framed yet, framing switched off, or the plotter closed since
        if self._camera_state() != self._framed_camera:
            return  # the user turned, zoomed or panned: keep their view
        self.scene.view(self._framed_view)
        self._framed()
        self.plotter.render()

    def set_visible(self, name: str, visible: bool) -> None:
        """Show or hide ``"edges"``, ``"section"`` or ``"envelope"``."""
        self.scene.set_visible(name, bool(visible))
        self.plotter.render()

    def camera(self, preset: str) -> None:
        """Camera preset (`scene.VIEWS`): ``iso``, ``front``, ``side``, ``top``, ``tip``."""
        self.scene.view(preset)
        self._framed_view = preset
        if self.frame is not None:
            self._framed()
        self.plotter.render()

    def set_parallel(self, parallel: bool) -> None:
        """Parallel (orthographic) or perspective projection."""
        if parallel:
            self.plotter.enable_parallel_projection()
        else:
            self.plotter.disable_parallel_projection()
        self.plotter.render()

    def image(self, scale: int = 1) -> np.ndarray:
        """The viewport image at ``scale`` x its size, (H, W, 3) uint8, background included.

        An on-screen window has no alpha channel; `export.matted_image` makes a transparent one.
        """
        return self.plotter.screenshot(None, return_img=True, scale=scale)

    def close(self) -> bool:
        """Close the plotter and its render window."""
        self.plotter.close()
        return super().close()
