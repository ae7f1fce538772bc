"""The wheel zooms toward the point under the cursor and never takes the camera into the tool.

Wheel events go to the viewport's interactor widget as a mouse sends them. The references are
independent of the viewport's code: the surface point under the cursor is found by PyVista's
ray tracing (an OBB tree) through VTK's display-to-world transform, whether the camera is
inside the body by the signed distance to its closed, outward surface.
"""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QAction, QWheelEvent
from PySide6.QtWidgets import QApplication
from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance

pytestmark = pytest.mark.gui

STEPS = 30
SHARED_WINDOW = True  # the window fixture: one window for the tests of this module


def _tip_view(w, qtbot, parallel: bool) -> None:
    """View ▸ Camera ▸ Tip, in the projection asked for, as the menus give it."""
    w.actions.parallel.setChecked(parallel)
    tip = next(a for a in w.findChildren(QAction) if a.text() == "Tip")
    tip.trigger()
    camera = w.viewport.plotter.renderer.GetActiveCamera()
    qtbot.waitUntil(lambda: bool(camera.GetParallelProjection()) == parallel)


def _display(w, point) -> np.ndarray:
    """Where ``point`` (mm) shows, as fractions of the view from its top left."""
    renderer = w.viewport.plotter.renderer
    renderer.SetWorldPoint(*point, 1.0)
    renderer.WorldToDisplay()
    x, y, _ = renderer.GetDisplayPoint()
    width, height = renderer.GetRenderWindow().GetSize()
    return np.array([x / width, 1 - y / height])


def _surface_under(w, fx, fy):
    """The body's first point under the view fraction (fx, fy), ``None`` if none (ray trace)."""
    renderer = w.viewport.plotter.renderer
    width, height = renderer.GetRenderWindow().GetSize()
    ends = []
    for depth in (0.0, 1.0):
        renderer.SetDisplayPoint(fx * width, (1 - fy) * height, depth)
        renderer.DisplayToWorld()
        x, y, z, h = renderer.GetWorldPoint()
        ends.append(np.array([x, y, z]) / h)
    points, _ = w.viewport.body.ray_trace(ends[0], ends[1])
    if len(points) == 0:
        return None
    return points[np.argmin(np.linalg.norm(points - ends[0], axis=1))]


def _wheel(w, fx, fy, steps=1) -> None:
    widget = w.viewport.plotter.interactor
    at = QPointF(fx * widget.width(), fy * widget.height())
    event = QWheelEvent(
        at, QPointF(widget.mapToGlobal(at)), QPoint(0, 0), QPoint(0, 120 * steps),
        Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase,
        False,
    )  # fmt: skip
    QApplication.sendEvent(widget, event)


def _cursor_over(w, on_body: bool) -> tuple[float, float]:
    """A cursor position off the view's centre over the end face, or beside the tool."""
    d = w.controller.design
    for fx, fy in [(0.5 + r * np.cos(a), 0.5 + r * np.sin(a)) for r in (0.12, 0.2, 0.3, 0.45)
                   for a in np.linspace(0.3, 6.6, 12)]:  # fmt: skip
        hit = _surface_under(w, fx, fy)
        if on_body and hit is not None and hit[2] < d.tip_z + 0.3 * d.diameter:
            return fx, fy
        if not on_body and hit is None:
            return fx, fy
    raise AssertionError("no such cursor position in the tip view")


@pytest.mark.parametrize("parallel", [False, True], ids=["perspective", "parallel"])
@pytest.mark.parametrize("on_body", [True, False], ids=["on-the-end-face", "beside-the-tool"])
def test_the_wheel_zooms_to_the_point_under_the_cursor_and_stays_out_of_the_tool(
    window, qtbot, settle, parallel, on_body
):
    w = window
    settle(w)
    _tip_view(w, qtbot, parallel)
    camera = w.viewport.plotter.renderer.GetActiveCamera()
    fx, fy = _cursor_over(w, on_body)
    under = _surface_under(w, fx, fy)
    if under is None:  # beside the tool: the point of the focal plane under the cursor
        renderer = w.viewport.plotter.renderer
        renderer.SetWorldPoint(*camera.GetFocalPoint(), 1.0)
        renderer.WorldToDisplay()
        depth = renderer.GetDisplayPoint()[2]
        width, height = renderer.GetRenderWindow().GetSize()
        renderer.SetDisplayPoint(fx * width, (1 - fy) * height, depth)
        renderer.DisplayToWorld()
        x, y, z, h = renderer.GetWorldPoint()
        under = np.array([x, y, z]) / h
    inside = vtkImplicitPolyDataDistance()
    inside.SetInput(w.viewport.body)
    assert inside.EvaluateFunction(camera.GetPosition()) > 0  # the preset starts outside
    size0 = camera.GetParallelScale() if parallel else np.linalg.norm(under - camera.GetPosition())
    sizes = []
    for step in range(STEPS):
        before = np.array(camera.GetPosition())
        _wheel(w, fx, fy)
        after = np.array(camera.GetPosition())
        near = camera.GetClippingRange()[0]
        gap = inside.EvaluateFunction(after)
        assert gap > near, f"step {step + 1}: camera {gap:.3g} mm from the surface, near {near:.3g}"
        if np.linalg.norm(after - before) > 1e-9:
            crossed, _ = w.viewport.body.ray_trace(before, after)
            assert len(crossed) == 0, f"step {step + 1}: the camera passed through the surface"
        seen = _display(w, under)
        assert np.allclose(seen, (fx, fy), atol=1.5 / w.viewport.width()), (
            f"step {step + 1}: the point under the cursor moved to {seen}, cursor {(fx, fy)}"
        )
        distance = np.linalg.norm(under - after)
        sizes.append(camera.GetParallelScale() if parallel else distance)
    assert sizes[-1] < 0.2 * size0  # it zoomed in, five times at least
    assert sizes[-1] == pytest.approx(sizes[-2], rel=1e-9)  # and stopped


# PyVista's keys and VTK's interactor style's (w wireframe, s surface, r reset camera, f fly
# to, e exit, p pick, 3 stereo, j joystick, t trackball)
KEYS = {"q": Qt.Key.Key_Q, "b": Qt.Key.Key_B, "v": Qt.Key.Key_V, "C": Qt.Key.Key_C,
        "Up": Qt.Key.Key_Up, "Down": Qt.Key.Key_Down, "plus": Qt.Key.Key_Plus,
        "minus": Qt.Key.Key_Minus, "w": Qt.Key.Key_W, "s": Qt.Key.Key_S, "r": Qt.Key.Key_R,
        "f": Qt.Key.Key_F, "e": Qt.Key.Key_E, "p": Qt.Key.Key_P, "3": Qt.Key.Key_3,
        "j": Qt.Key.Key_J, "t": Qt.Key.Key_T}  # fmt: skip


@pytest.mark.parametrize("key", list(KEYS))
def test_keys_in_the_viewport_leave_its_camera_and_scene_as_they_are(window, qtbot, key):
    """VTK's and PyVista's keys do nothing here: b added a mouse observer each time, v moved
    the camera, plus and minus thickened the lines, w drew wireframes, ..."""
    w = window
    widget, plotter = w.viewport.plotter.interactor, w.viewport.plotter
    camera = plotter.renderer.GetActiveCamera()
    before = (camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp())
    observers = len(plotter.iren._observers)  # noqa: SLF001 -- what PyVista's keys add to
    looks = [
        (a.GetProperty().GetLineWidth(), a.GetProperty().GetRepresentation())
        for a in plotter.renderer.GetActors()
    ]
    shift = Qt.KeyboardModifier.ShiftModifier if key == "C" else Qt.KeyboardModifier.NoModifier
    widget.setFocus()
    for _ in range(3):
        qtbot.keyClick(widget, KEYS[key], shift)
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=widget.rect().center())
    assert (camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp()) == before
    assert len(plotter.iren._observers) == observers  # noqa: SLF001
    assert [
        (a.GetProperty().GetLineWidth(), a.GetProperty().GetRepresentation())
        for a in plotter.renderer.GetActors()
    ] == looks
    assert not plotter.render_window.GetStereoRender()
    assert plotter.render_window is not None  # not closed
    assert w.viewport.image().std() > 0  # still draws the tool
