"""The default dock layout at 1280x800, 1600x1000 and 1920x1080: nothing clipped or squeezed."""

import itertools

import pytest
from PySide6.QtGui import QFontMetrics

from endmill_gui.gui import docks, menus

pytestmark = pytest.mark.gui

SIZES = [(1280, 800), (1600, 1000), (1920, 1080)]
MIN_PLOT_HEIGHT = 100  # pixels of data area a plot needs to be read


def _laid_out(w, qtbot, settle, size):
    w.resize(*size)
    qtbot.waitUntil(lambda: (w.width(), w.height()) == size)
    menus.default_layout(w)
    qtbot.wait(300)
    w.controller.set_field("helix_angle", 36.0)  # a full frame drawn in the new layout
    settle(w)
    qtbot.wait(100)


def _plots(w):
    return {"section": w.section_view.plot, "along_z": w.along_z.plot, "versus": w.versus.plot}


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_default_layout_leaves_every_plot_readable(window, qtbot, settle, size):
    w = window
    _laid_out(w, qtbot, settle, size)
    assert set(w.docks) == {spec.key for spec in docks.DOCKS}
    for key, dock in w.docks.items():
        assert not dock.isFloating()
        title = QFontMetrics(dock.font()).horizontalAdvance(dock.windowTitle())
        assert title + 40 <= dock.width(), f"dock title {key!r} clipped at {size}"
    for key, plot in _plots(w).items():
        item = plot.getPlotItem()
        if not plot.isVisible():  # a tab behind another one
            continue
        box = item.getViewBox().sceneBoundingRect()
        assert box.height() >= MIN_PLOT_HEIGHT, f"{key} plot {box.height():.0f} px high at {size}"
        text = item.titleLabel.item.boundingRect().width()
        assert text <= item.sceneBoundingRect().width(), f"{key} title clipped at {size}"
        legend = plot.legend
        assert legend.sceneBoundingRect().bottom() <= plot.height() + 1, f"{key} legend cut"
    w.docks["versus"].raise_()
    qtbot.wait(100)
    box = w.versus.plot.getPlotItem().getViewBox().sceneBoundingRect()
    assert box.height() >= MIN_PLOT_HEIGHT, f"versus plot {box.height():.0f} px high at {size}"


@pytest.mark.parametrize("size", SIZES, ids=lambda s: f"{s[0]}x{s[1]}")
def test_point_labels_do_not_overlap(window, qtbot, settle, size):
    w = window
    _laid_out(w, qtbot, settle, size)
    labels = w.section_view.point_labels
    boxes = {n: label.sceneBoundingRect() for n, label in labels.items() if label.isVisible()}
    assert len(boxes) == 12
    for (a, ra), (b, rb) in itertools.combinations(boxes.items(), 2):
        overlap = ra.intersected(rb)
        assert overlap.width() * overlap.height() < 4, f"labels {a} and {b} overlap at {size}"


def test_a_new_dock_is_one_row(window):
    """Every row of the table is a dock with its title and widget, listed in the View menu."""
    w = window
    view = next(a.menu() for a in w.menuBar().actions() if a.text() == "&View")
    toggles = {a.text() for a in view.actions()}
    for spec in docks.DOCKS:
        dock = w.docks[spec.key]
        assert dock.widget() is getattr(w, spec.widget)
        assert dock.windowTitle() == spec.title
        assert spec.title in toggles
        assert spec.beside is None or spec.beside in w.docks
