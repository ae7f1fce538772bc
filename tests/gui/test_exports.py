"""Every Export action on the real window: the writers and the menu actions, files read back."""

import csv
import json
import struct
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import pyvista as pv
from helpers import CASES, reason, unwritable_path
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QDialog, QFileDialog
from scipy.integrate import simpson

from endmill_gui.gui.files import export
from endmill_gui.model import ToolDesign, inertia
from endmill_gui.model.export import tables as exports
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.model.section import cut as section
from endmill_gui.render import export as render_export

pytestmark = pytest.mark.gui
SHARED_WINDOW = True  # the window fixture: one window for the tests of this module


@pytest.fixture(scope="module")
def default_volume():
    """∫ A(z) dz (mm³) of the default design over the whole tool, from the section areas.

    In the tip zone the sections are clipped by the end's cuts (`end.sections`); all 3,001
    heights in one `inertia.along_z` call.
    """
    d = ToolDesign()
    z = np.linspace(d.tip_z + 1e-6, d.shank_end, 3001)
    return simpson(inertia.along_z(d, z).area, x=z)


def _pixels(path):
    image = QImage(str(path)).convertToFormat(QImage.Format.Format_RGBA8888)
    arr = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.width(), 4)
    return arr.copy()


def _actions(w):
    """Menu text (without & and …) -> QAction of the window's Export menu."""
    menu = next(a.menu() for a in w.menuBar().actions() if a.text() == "E&xport")
    return {a.text().replace("&", "").rstrip("…"): a for a in menu.actions() if a.text()}


def _save_as(monkeypatch, path):
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(path), ""))


# --- images ------------------------------------------------------------------------------
@pytest.mark.parametrize("scale", [1, 3])
def test_viewport_png_scale_and_transparency(window, tmp_path, scale):
    w = window
    view = w.viewport.plotter.interactor
    path = export.save_viewport(w, tmp_path / "v.png", scale, transparent=True)
    img = _pixels(path)
    assert img.shape[:2] == (scale * view.height(), scale * view.width())
    alpha = img[..., 3]
    assert (alpha == 0).mean() > 0.2  # background is see-through
    assert (alpha == 255).mean() > 0.01  # the tool is opaque


def _triad_pixels(img, scale):
    """Letter pixels (#303030) and axis pixels (saturated) in the triad's corner, per scale²."""
    h, w = img.shape[:2]
    corner = img[h - int(0.2 * h) :, : int(0.16 * w), :3].astype(int)
    letters = (corner.max(axis=2) < 90) & (np.ptp(corner, axis=2) < 30)
    axes = np.ptp(corner, axis=2) > 60
    return letters.sum() / scale**2, axes.sum() / scale**2


def test_viewport_triad_scales_with_the_screenshot(window, tmp_path, monkeypatch):
    # Export ▸ Viewport screenshot at x1 and x2 (the dialog's scale box): the triad's letters
    # and axes cover the same share of the image; VTK's fitted captions came out twice as
    # large at x2 (4x the letter pixels per scale²) and line shafts half as thick
    w = window
    shares = {}
    for scale in (1, 2):

        def options(dialog, scale=scale):
            dialog.scale.setValue(scale)
            return True

        monkeypatch.setattr(export.ScreenshotOptions, "exec", options)
        _save_as(monkeypatch, tmp_path / f"x{scale}.png")
        export.viewport_dialog(w)
        img = _pixels(tmp_path / f"x{scale}.png")
        assert img.shape[0] == scale * w.viewport.plotter.interactor.height()
        shares[scale] = _triad_pixels(img, scale)
    (letters1, axes1), (letters2, axes2) = shares[1], shares[2]
    assert letters1 > 20  # the triad is there
    assert axes1 > 20
    assert letters2 == pytest.approx(letters1, rel=0.35)
    assert axes2 == pytest.approx(axes1, rel=0.35)


def test_viewport_jpeg_is_opaque_and_not_blank(window, tmp_path):
    path = export.save_viewport(window, tmp_path / "v.jpg", 2)
    assert path.read_bytes()[:2] == b"\xff\xd8"
    img = _pixels(path)
    assert img[..., :3].reshape(-1, 3).std(axis=0).max() > 10


def test_viewport_scale_out_of_range_is_refused(window, tmp_path):
    with pytest.raises(ValueError, match="1..4"):
        export.save_viewport(window, tmp_path / "v.png", 5)
    assert not (tmp_path / "v.png").exists()


def test_window_screenshot_size(window, tmp_path):
    img = _pixels(export.save_window(window, tmp_path / "w.png"))
    assert img.shape[1] == window.width()
    assert img.shape[0] == window.height()


# --- meshes ------------------------------------------------------------------------------
@pytest.mark.parametrize("suffix", [".stl", ".ply", ".obj", ".vtp"])
def test_mesh_formats_read_back_with_the_tool_volume(window, tmp_path, suffix, default_volume):
    path = export.save_mesh(window, tmp_path / f"tool{suffix}", quality="preview")
    mesh = pv.read(path)
    assert mesh.n_cells > 1000
    assert mesh.volume == pytest.approx(default_volume, rel=1e-3)
    assert mesh.bounds[4] == pytest.approx(ToolDesign().tip_z, abs=1e-6)


def test_gltf_and_glb_hold_the_whole_mesh(window, tmp_path):
    doc = json.loads(export.save_mesh(window, tmp_path / "t.gltf", "preview").read_text())
    position = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
    triangles = sum(doc["accessors"][p["indices"]]["count"] for p in doc["meshes"][0]["primitives"])
    ref = pv.read(export.save_mesh(window, tmp_path / "t.stl", "preview"))
    assert triangles == 3 * ref.n_cells
    assert position["max"][2] == pytest.approx(ref.bounds[5], abs=1e-4)
    data = export.save_mesh(window, tmp_path / "t.glb", "preview").read_bytes()
    magic, version, total = struct.unpack("<4sII", data[:12])
    assert (magic, version, total) == (b"glTF", 2, len(data))


def test_unknown_mesh_suffix_reported_by_the_dialog(window, tmp_path, monkeypatch):
    monkeypatch.setattr(QDialog, "exec", lambda self: 1)  # the resolution dialog: OK
    _save_as(monkeypatch, tmp_path / "tool.xyz")
    _actions(window)["Mesh"].trigger()
    assert "not supported" in window.last_report.text()
    assert not (tmp_path / "tool.xyz").exists()


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize(("action", "name"), [("Mesh", "tool.stl"), ("Cutting edges", "e.json")])
def test_an_unwritable_export_is_reported_before_the_build(window, tmp_path, monkeypatch,
                                                           case, action, name):  # fmt: skip
    def build(*args, **kwargs):
        raise AssertionError("built before the output was checked")

    monkeypatch.setattr(render_export, "body_polydata", build)
    monkeypatch.setattr(exports, "edges_json_text", build)
    monkeypatch.setattr(window.busy, "blocking", build)  # not even the busy indicator
    monkeypatch.setattr(QDialog, "exec", lambda self: 1)  # the resolution dialog: OK
    target = unwritable_path(tmp_path, case, name)
    _save_as(monkeypatch, target)
    _actions(window)[action].trigger()
    text = window.last_report.text()
    assert f"cannot write {target}: " in text  # the user's path, not a temporary file's
    assert reason(case) in text
    assert f".{name}." not in text
    assert not target.exists()


@pytest.mark.parametrize("quality", ["coarse", "full"])
def test_mesh_resolution_chosen_in_the_dialog(
    window, tmp_path, monkeypatch, quality, default_volume
):
    def choose(dialog):
        dialog.quality.setCurrentIndex(dialog.quality.findData(quality))
        return 1

    monkeypatch.setattr(export.MeshOptions, "exec", choose)
    _save_as(monkeypatch, tmp_path / "tool.stl")
    _actions(window)["Mesh"].trigger()
    mesh = pv.read(tmp_path / "tool.stl")
    expected = end_mesh.tool_mesh(window.controller.design, quality)  # the end ground
    _, written, _ = render_export.float32_mesh(
        expected.points, expected.triangles, expected.regions
    )  # as an STL holds it: float32, welded where rounding meets
    assert mesh.n_cells == len(written)
    assert len(expected.triangles) - 10 <= len(written) <= len(expected.triangles) + 10
    assert mesh.volume == pytest.approx(default_volume, rel=2e-3)
    full = len(end_mesh.tool_mesh(window.controller.design, "full").triangles)
    if quality == "coarse":
        assert mesh.n_cells < 0.5 * full


# --- edges -------------------------------------------------------------------------------
def test_edges_csv_and_json(window, tmp_path):
    d = window.controller.design
    rows = list(csv.reader(export.save_edges(window, tmp_path / "e.csv").open()))
    assert rows[0] == ["tooth", "x", "y", "z", "end"]  # end 1: the end cutting edges
    teeth = np.array([float(r[0]) for r in rows[1:]])
    assert sorted(set(teeth)) == list(range(d.flutes))
    z = np.array([float(r[3]) for r in rows[1:]])
    assert z.min() == pytest.approx(d.tip_z, abs=1e-9)
    assert z.max() == pytest.approx(d.flute_end, abs=1e-9)
    doc = json.loads(export.save_edges(window, tmp_path / "e.json").read_text())
    assert len(doc["teeth"]) == d.flutes
    n = doc["n_control_points"]
    assert len(doc["knots"]) == n + doc["degree"] + 1
    assert [e["tooth"] for e in doc["end_edges"]] == list(range(d.flutes))


# --- plots -------------------------------------------------------------------------------
@pytest.mark.parametrize("key", list(export.PLOTS))
def test_plot_png_and_svg(window, tmp_path, key):
    img = _pixels(export.save_plot(window, key, tmp_path / f"{key}.png"))
    assert img.shape[1] == export.PLOT_WIDTH
    assert len(np.unique(img[..., :3].reshape(-1, 3), axis=0)) > 20
    root = ET.parse(export.save_plot(window, key, tmp_path / f"{key}.svg")).getroot()
    assert root.tag.endswith("svg")
    text = "".join(root.itertext())
    assert "mm" in text  # axis labels with units


def _ink_bands(mask):
    """(first, last) rows of each run of rows that hold ink."""
    rows = np.flatnonzero(mask.any(axis=1))
    breaks = np.flatnonzero(np.diff(rows) > 1)
    return list(zip(rows[np.r_[0, breaks + 1]], rows[np.r_[breaks, len(rows) - 1]], strict=True))


@pytest.mark.parametrize("size", [(1280, 800), (1920, 1080)])
def test_plot_legends_grow_with_the_export(window, qtbot, tmp_path, monkeypatch, size):
    # Export ▸ Plots as PNG at two window sizes (plots of different sizes, so different
    # scales to PLOT_WIDTH): the legend's text fills the legend's place in the image, as big
    # against the plot as on screen (the old exporter drew it at screen size, a quarter)
    w = window
    w.resize(*size)
    qtbot.wait(300)
    for key in export.PLOTS:
        frame = getattr(w, export.PLOTS[key]).plot
        qtbot.waitUntil(lambda frame=frame: len(frame.legend.items) > 0, timeout=10000)

        def choose(dialog, key=key):
            dialog.which.setCurrentIndex(dialog.which.findData(key))
            return True

        monkeypatch.setattr(export.PlotChoice, "exec", choose)
        _save_as(monkeypatch, tmp_path / f"{key}.png")
        export.plots_dialog(w)
        img = _pixels(tmp_path / f"{key}.png")[..., :3].astype(int)
        plot = frame.ci.sceneBoundingRect()
        ratio = img.shape[1] / plot.width()
        legend = frame.legend.sceneBoundingRect().translated(-plot.topLeft())
        top, bottom = int(legend.top() * ratio), int(legend.bottom() * ratio)
        left, right = int(legend.left() * ratio), int(legend.right() * ratio)
        crop = img[top:bottom, left:right]
        ink = (crop.max(axis=2) < 110) & (np.ptp(crop, axis=2) < 30)  # text, #303030
        cols = np.flatnonzero(ink.any(axis=0))
        bands = _ink_bands(ink)
        assert bands, key
        assert bands[-1][1] - bands[0][0] > 0.5 * ink.shape[0], (key, bands, ink.shape)
        assert cols[-1] - cols[0] > 0.4 * ink.shape[1], (key, cols[[0, -1]], ink.shape)
        heights = [b - a + 1 for a, b in bands]
        assert min(heights) >= 14, (key, heights)  # letters of >= 14 px in a 1600 px image


def test_plot_csv_columns_and_rows(window, tmp_path):
    f = window.frame
    rows = list(csv.reader(export.save_plot(window, "section", tmp_path / "s.csv").open()))
    assert rows[0] == ["x_mm", "y_mm"]
    xy = np.array(rows[1:], dtype=float)
    assert section.properties(xy).area == pytest.approx(f.properties.area, rel=1e-12)

    rows = list(csv.reader(export.save_plot(window, "along_z", tmp_path / "z.csv").open()))
    header = ["z_mm", "area_mm2", "ix_mm4", "iy_mm4", "i1_mm4", "i2_mm4", "rule_0.8r_mm4"]
    assert rows[0] == header
    table = np.array([[float(v) if v else np.nan for v in row] for row in rows[1:]])
    assert len(table) == len(f.along_z["z"])
    # the shank is a full circle: A = π r², I = π r⁴ / 4, exactly
    r = ToolDesign().shank_radius
    assert table[-1, 1] == pytest.approx(np.pi * r**2, rel=1e-12)
    assert table[-1, 2] == pytest.approx(np.pi * r**4 / 4, rel=1e-12)
    # the 80 % rule only where it applies: the fluted part, empty over neck and shank
    fluted = table[:, 0] <= ToolDesign().flute_end
    assert np.isfinite(table[fluted, 6]).all()
    assert not np.isfinite(table[~fluted, 6]).any()
    # and the same names as the CLI's along_z.csv
    cli = exports.inertia_csv_text(f.design, 5).splitlines()[0].split(",")
    assert set(header) <= set(cli)

    rows = list(csv.reader(export.save_plot(window, "versus", tmp_path / "n.csv").open()))
    assert rows[0] == ["flutes", "i1_mm4", "i2_mm4", "rule_0.8r_mm4", "error"]
    assert [float(r[0]) for r in rows[1:]] == [2, 3, 4, 5, 6, 7, 8]
    rule = float(rows[1][3])
    assert rule == pytest.approx(np.pi * (0.8 * r) ** 4 / 4, rel=1e-12)


def test_versus_invalid_values_hatched_with_their_message(window, qtbot, settle):
    w = window
    w.versus.combo.setCurrentIndex(w.versus.combo.findData("core_ratio"))
    qtbot.waitUntil(lambda: w.versus.data is not None and w.versus.data["field"] == "core_ratio")
    w.controller.set_field("core_ratio", 0.75)
    settle(w)
    sweep = w.versus.data
    bad = [v for v, e in zip(sweep["values"], sweep["errors"], strict=True) if e]
    assert bad, "a sweep around 4.5 mm must reach an invalid core radius"
    hatched = w.versus.invalid.opts["x"]
    assert np.allclose(sorted(hatched), sorted(bad))
    assert "invalid design" in w.versus.reason_at(bad[0])
    good = next(v for v, e in zip(sweep["values"], sweep["errors"], strict=True) if not e)
    assert "i1 =" in w.versus.reason_at(good)


# --- the menu actions, with the file dialogs answered ------------------------------------
def test_every_export_action_writes_its_file(window, tmp_path, monkeypatch):
    w = window
    actions = _actions(w)
    monkeypatch.setattr(QDialog, "exec", lambda self: 1)  # option dialogs: OK
    cases = {
        "Viewport screenshot": "v.png",
        "Window screenshot": "w.jpg",
        "Mesh": "m.stl",
        "Cutting edges": "e.json",
        "Plots": "p.svg",
    }
    for text, name in cases.items():
        _save_as(monkeypatch, tmp_path / name)
        actions[text].trigger()
        assert (tmp_path / name).stat().st_size > 100, text
        assert str(tmp_path / name) in w.statusBar().currentMessage()
    assert set(cases) <= set(actions)


def test_section_svg_axes_line_up_with_the_plot_on_screen(window):
    """The SVG drawn back at its size matches the plot on screen (73 % of dark pixels; 53 % with
    the axes scaled by 0.75; text antialiasing differs between the painters)."""
    from PySide6.QtGui import QPainter
    from PySide6.QtSvg import QSvgRenderer

    frame = window.section_view.plot
    screen = frame.grab().toImage().convertToFormat(QImage.Format.Format_RGB888)
    renderer = QSvgRenderer(export.svg_bytes(frame))
    drawn = QImage(screen.size(), QImage.Format.Format_RGB888)
    drawn.fill(0xFFFFFF)
    painter = QPainter(drawn)
    renderer.render(painter)
    painter.end()

    def pixels(image):
        ptr = image.constBits()
        rows = np.frombuffer(ptr, np.uint8).reshape(image.height(), image.bytesPerLine())
        return rows[:, : 3 * image.width()].reshape(image.height(), image.width(), 3)

    a, b = pixels(screen).astype(int), pixels(drawn).astype(int)
    dark_a, dark_b = a.sum(axis=2) < 300, b.sum(axis=2) < 300  # axis lines, ticks, text
    assert dark_a.sum() > 500
    near_b = dark_b.copy()  # within a pixel: antialiasing differs between the painters
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        near_b |= np.roll(dark_b, (dy, dx), axis=(0, 1))
    agree = (dark_a & near_b).sum() / dark_a.sum()
    assert agree > 0.65, f"only {agree:.0%} of the plot's dark pixels are dark in the SVG"
