"""The ground end in the window: the section dock in the gash zone, the Tip camera, a drag."""

import numpy as np
import pytest

from endmill_gui.model.end import cutting_edges
from endmill_gui.model.end import geometry as end_geometry
from endmill_gui.model.end import sections as end_section
from endmill_gui.model.mesh import body as solid
from endmill_gui.render.scene import REGION_COLORS

pytestmark = pytest.mark.gui


def _rgb(color: str) -> np.ndarray:
    return np.array([int(color[i : i + 2], 16) for i in (1, 3, 5)])


def _release_marker(w, z: float) -> None:
    """Drag the inertia plot's section marker to ``z`` and let go, as the mouse does."""
    marker = w.along_z.marker
    marker.setValue(z)
    marker.sigPositionChangeFinished.emit(marker)


def test_section_dock_in_the_gash_zone_shows_the_cut_section(window, settle):
    w = window
    d = w.frame.design
    z = d.tip_z + 0.3 * (end_geometry.zone_top(d) - d.tip_z)
    _release_marker(w, z)
    frame = settle(w)
    assert frame.z == pytest.approx(z)
    x, y = w.section_view.outline.getData()
    breaks = np.flatnonzero(~np.isfinite(x))
    rings = end_section.rings_at(d, z)
    assert len(breaks) == len(rings) - 1 >= 1  # the section falls into pieces, drawn apart
    expected = end_section.properties_at(d, z)
    legend = w.section_view.plot.legend.getLabel(w.section_view.outline).text
    assert legend == f"A = {expected.area:.2f} mm²"
    uncut = w.frame.properties.area
    assert expected.area < 0.9 * uncut  # the gash and the lands took material
    # the fill covers the pieces only, not the flute between them
    assert w.section_view.fill.path().boundingRect().width() > 0
    # the viewport's section outline is the same cut section, one polyline per ring
    assert w.viewport.section.n_lines == len(rings)
    # above the tip zone the dock shows the fluted section again, one ring
    _release_marker(w, end_geometry.zone_top(d) + 1.0)
    settle(w)
    x, _ = w.section_view.outline.getData()
    assert np.isfinite(x).all()


def test_inertia_along_z_includes_the_gash_zone(window):
    d = window.frame.design
    data = window.along_z.data
    tip = (data["z"] > d.tip_z + 0.2) & (data["z"] < end_geometry.zone_top(d) - 0.1)
    assert tip.sum() >= 3
    for z, ix in zip(data["z"][tip], data["ix"][tip], strict=True):
        assert ix == pytest.approx(end_section.properties_at(d, float(z)).ix, rel=1e-9)


def test_tip_camera_shows_the_end_lands_clearances_and_gashes(window):
    w = window
    menu = next(a.menu() for a in w.menuBar().actions() if a.text() == "&View")
    camera = next(a.menu() for a in menu.actions() if a.menu() and "Camera" in a.text())
    tip = next(a for a in camera.actions() if a.text().replace("&", "") == "Tip")
    assert tip.shortcut().toString() == "Ctrl+9"
    tip.trigger()
    image = w.viewport.image().astype(int)[..., :3].reshape(-1, 3)
    shares = {
        name: (np.abs(image - _rgb(REGION_COLORS[name])).sum(axis=1) <= 40).mean()
        for name in ("end land", "end clearance", "gash")
    }
    assert min(shares.values()) > 0.002, shares  # the lands are thin strips: ~0.4 %


def test_a_slider_drag_shows_previews_of_the_ground_end(window, qtbot, settle):
    w = window
    previews = []
    w.viewport.frameShown.connect(lambda f: previews.append(f))
    slider = w.panel.editors["dish_angle"].slider
    slider.setSliderDown(True)
    for v in np.linspace(slider.value(), 4.0, 6)[1:]:
        slider.setValue(v)
        qtbot.wait(40)
    qtbot.waitUntil(lambda: any(f.quality == "preview" for f in previews), timeout=10000)
    slider.setSliderDown(False)
    frame = settle(w)
    assert frame.design.dish_angle == pytest.approx(4.0, abs=0.05)
    for f in previews:
        regions = np.asarray(f.scene.body.cell_data["region"])
        assert {solid.END_LAND, solid.END_CLEARANCE, solid.GASH} <= set(regions.tolist())
    assert any(f.quality == "preview" for f in previews)
    # the end edges drawn (after the side edges) rise from the corner at the new dish angle
    ends = cutting_edges.end_edges(frame.design)
    drawn = np.asarray(w.viewport.edges.points)[-sum(len(e) for e in ends) :]
    np.testing.assert_allclose(drawn, np.vstack(ends))
    edge = drawn[: len(ends[0])]
    straight = edge[np.linalg.norm(edge[:, :2], axis=1) < 0.5 * frame.design.diameter / 2]
    rise = np.diff(straight[:, 2]) / np.linalg.norm(np.diff(straight[:, :2], axis=0), axis=1)
    np.testing.assert_allclose(np.degrees(np.arctan(rise)), 4.0, atol=0.05)
