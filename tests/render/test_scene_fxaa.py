"""FXAA kept to the tool's screen box (`render.fxaa`): the same picture as FXAA everywhere."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from endmill_gui.model import ToolDesign
from endmill_gui.render import fxaa
from endmill_gui.render.scene import ToolScene

pytestmark = pytest.mark.gui

SIZE = (400, 300)


def images(d: ToolDesign, view: str, parallel: bool, monkeypatch) -> dict[str, np.ndarray]:
    """The full picture with FXAA in the box, everywhere and off, (H, W, 3) int; the box."""
    plotter = pv.Plotter(off_screen=True, window_size=list(SIZE))
    try:
        if parallel:
            plotter.enable_parallel_projection()
        scene = ToolScene(plotter, axes=True)
        scene.set_visible("section", True)
        scene.update(d, "full")
        scene.view(view)
        # off-centre, lower and to one side, so that a box flipped or mirrored misses the tool
        camera = plotter.camera
        look = np.subtract(camera.focal_point, camera.position)
        half = (  # half the frame's height at the focal point, mm
            camera.parallel_scale
            if parallel
            else np.linalg.norm(look) * np.tan(np.radians(camera.view_angle) / 2)
        )
        right = np.cross(look, camera.up)
        shift = 0.2 * half * (np.asarray(camera.up) + right / np.linalg.norm(right))
        camera.position = tuple(np.add(camera.position, shift))
        camera.focal_point = tuple(np.add(camera.focal_point, shift))

        def shot() -> np.ndarray:
            plotter.render()
            return np.asarray(plotter.screenshot(None, return_img=True), dtype=int)

        shot()  # the mappers draw once before they are watched
        out = {"boxed": shot(), "box": scene.fxaa_box.last}
        with monkeypatch.context() as m:
            m.setattr(fxaa, "screen_box", lambda _renderer: None)
            out["everywhere"] = shot()
        plotter.renderer.SetUseFXAA(False)
        out["off"] = shot()
        return out
    finally:
        plotter.close()


@pytest.mark.parametrize(
    ("name", "view", "parallel"),
    [("default", "iso", False), ("ball", "tip", True), ("tapered-ball", "front", False)],
)
def test_fxaa_in_the_box_gives_the_picture_of_fxaa_everywhere(name, view, parallel, monkeypatch):
    """Pixel for pixel, with FXAA at work (thousands of pixels smoothed) on a box well inside.

    The tool is moved off-centre: a box too tight (`MARGIN` -20 px), flipped upside down or
    mirrored leaves silhouette pixels unsmoothed; FXAA off changes ~2 % of the frame.
    """
    shots = images(ToolDesign.preset(name), view, parallel, monkeypatch)
    x, y, width, height = shots["box"]
    assert width * height < 0.8 * SIZE[0] * SIZE[1]  # the saving this test guards
    boxed, everywhere = shots["boxed"], shots["everywhere"]
    differ = np.abs(boxed - everywhere).max(axis=-1) > 0
    assert np.count_nonzero(differ) == 0
    smoothed = np.abs(everywhere - shots["off"]).max(axis=-1) > 8
    assert np.count_nonzero(smoothed) > 300


def test_the_box_is_the_projected_bounding_box_and_none_from_inside_it():
    """A 4 mm cube 30 mm in front of a 30° camera: its near face spans 2·(2/28)/tan 15° of
    the frame's height, centred, plus `MARGIN`; a camera inside it: no box (FXAA everywhere).
    """
    plotter = pv.Plotter(off_screen=True, window_size=list(SIZE))
    try:
        plotter.add_mesh(pv.Cube(center=(0, 0, 0), x_length=4, y_length=4, z_length=4))
        camera = plotter.camera
        camera.focal_point, camera.up, camera.view_angle = (0.0, 0.0, 0.0), (0, 1, 0), 30.0
        camera.position = (0.0, 0.0, 30.0)
        half = 2 / 28 / np.tan(np.radians(15)) * SIZE[1] / 2 + fxaa.MARGIN  # px
        x, y, width, height = fxaa.screen_box(plotter.renderer)
        np.testing.assert_allclose([x, y], np.array(SIZE) / 2 - half, atol=1.5)
        np.testing.assert_allclose([width, height], 2 * half, atol=2.5)
        camera.position = (0.0, 0.0, 1.0)
        assert fxaa.screen_box(plotter.renderer) is None
    finally:
        plotter.close()


def test_a_scaled_screenshot_is_the_same_with_the_box(monkeypatch):
    """A 2x screenshot (VTK renders it in pieces): the box changes no pixel of it either."""
    plotter = pv.Plotter(off_screen=True, window_size=list(SIZE))
    try:
        scene = ToolScene(plotter, axes=True)
        scene.update(ToolDesign(), "full")
        plotter.render()
        boxed = np.asarray(plotter.screenshot(None, return_img=True, scale=2), dtype=int)
        monkeypatch.setattr(fxaa, "screen_box", lambda _renderer: None)
        everywhere = np.asarray(plotter.screenshot(None, return_img=True, scale=2), dtype=int)
        assert boxed.shape == (2 * SIZE[1], 2 * SIZE[0], 3)
        assert np.count_nonzero(np.abs(boxed - everywhere).max(axis=-1)) == 0
    finally:
        plotter.close()
