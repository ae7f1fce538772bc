"""Plots updated in place show each new frame's numbers (versus plot, spline table, status)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from PySide6.QtCore import Qt

from endmill_gui.gui.plots import SplinePanel, VersusPlot
from endmill_gui.gui.plots.spline_panel import COMING
from endmill_gui.gui.window.status_text import StatusText
from endmill_gui.model import ToolDesign

pytestmark = pytest.mark.gui
SHARED_WINDOW = True  # the window fixture: one window for the tests of this module


def flute_sweep(i1, i2, errors=None) -> dict:
    """A sweep of the flute count 2..8 with the given i1, i2 (mm⁴), as the studies give it."""
    values = np.arange(2.0, 9.0)
    return {
        "field": "flutes",
        "values": values,
        "i1": np.asarray(i1, dtype=float),
        "i2": np.asarray(i2, dtype=float),
        "errors": errors or [""] * len(values),
    }


def outlined_bar(plot: VersusPlot) -> float:
    """x of the bar drawn with the current design's outline (its pen is not empty)."""
    pens = plot.bars_i1.opts["pens"]
    x = [
        v for v, p in zip(plot.data["values"], pens, strict=True) if p.style() != Qt.PenStyle.NoPen
    ]
    assert len(x) == 1
    return float(x[0])


@pytest.fixture
def versus(qtbot):
    plot = VersusPlot()
    qtbot.addWidget(plot)
    yield plot
    plot.plot.close()


def test_versus_plot_follows_the_design_under_the_same_sweep_and_a_new_sweep(versus):
    """The rebuilder hands the same sweep object while the section's fields stay: the plot
    still moves the outline to the new flute count and the rule of thumb to the new R_K; a
    new sweep of the same field shows its own numbers.
    """
    d = ToolDesign()
    first = flute_sweep(np.arange(7) * 10.0 + 100, np.arange(7) * 5.0 + 50)
    versus.show_frame(SimpleNamespace(sweep=first, design=d.with_changes(flutes=4)))
    np.testing.assert_array_equal(versus.bars_i1.opts["height"], first["i1"])
    assert outlined_bar(versus) == 4.0
    versus.show_frame(SimpleNamespace(sweep=first, design=d.with_changes(flutes=3)))
    assert outlined_bar(versus) == 3.0
    wider = d.with_changes(flutes=3, diameter=16.0)
    versus.show_frame(SimpleNamespace(sweep=first, design=wider))
    _, rule = versus.approx.getData()
    np.testing.assert_allclose(rule, math.pi * (0.8 * wider.reference_radius) ** 4 / 4)
    second = flute_sweep(np.arange(7) * 11.0 + 90, np.arange(7) * 4.0 + 40)
    versus.show_frame(SimpleNamespace(sweep=second, design=wider))
    np.testing.assert_array_equal(versus.bars_i1.opts["height"], second["i1"])
    np.testing.assert_array_equal(versus.bars_i2.opts["height"], second["i2"])
    assert versus.data is second


def test_versus_plot_redraws_nothing_for_what_it_shows(versus, monkeypatch):
    """The same sweep, value and rule of thumb again: no item is set anew."""
    d = ToolDesign().with_changes(flutes=4)
    sweep = flute_sweep(np.arange(7) * 10.0 + 100, np.arange(7) * 5.0 + 50)
    versus.show_frame(SimpleNamespace(sweep=sweep, design=d))
    calls = []
    monkeypatch.setattr(versus.bars_i1, "setOpts", lambda **kw: calls.append(kw))
    versus.show_frame(SimpleNamespace(sweep=sweep, design=d.with_changes(helix_angle=35.0)))
    assert calls == []


def splines(n_taylor: int, error: float, failed: str | None = None) -> dict:
    """Edge-fit results of the three methods; ``failed`` names one that raised."""
    out = {
        "taylor": {"n_control_points": n_taylor, "max_error": error, "pieces": (3, 4)},
        "interpolate": {"n_control_points": 40, "max_error": 2e-4, "pieces": (5, 6)},
        "lsq": {"n_control_points": 12, "max_error": 9e-4, "pieces": (1, 2)},
    }
    if failed:
        out[failed] = {"error": "no fit within the tolerance"}
    return out


def test_spline_table_cells_show_the_new_frames_numbers(qtbot):
    """Cells set in place: numbers, the ▶ and the bold row follow each frame; a failed fit
    shows dashes and its message, and a later success replaces them."""
    panel = SplinePanel()
    qtbot.addWidget(panel)
    table = panel.table
    d = ToolDesign()
    panel.show_frame(SimpleNamespace(splines=splines(17, 3e-3), design=d))
    assert [table.item(0, c).text() for c in (1, 2, 3)] == ["17", "0.003", "3 / 4"]
    chosen = ("taylor", "interpolate", "lsq").index(d.spline_method)
    assert table.item(chosen, 0).text().startswith("▶")
    other = "lsq" if d.spline_method != "lsq" else "taylor"
    row = ("taylor", "interpolate", "lsq").index(other)
    panel.show_frame(
        SimpleNamespace(splines=splines(23, 4e-3, failed="interpolate"),
                        design=d.with_changes(spline_method=other))
    )  # fmt: skip
    assert [table.item(0, c).text() for c in (1, 2)] == ["23", "0.004"]
    assert [table.item(1, c).text() for c in (1, 3)] == ["—", "—"]
    assert table.item(1, 2).toolTip() == "no fit within the tolerance"
    assert table.item(row, 0).text().startswith("▶")
    assert table.item(row, 0).font().bold()
    if row != chosen:
        assert not table.item(chosen, 0).text().startswith("▶")
        assert not table.item(chosen, 0).font().bold()
    panel.show_frame(SimpleNamespace(splines=splines(23, 4e-3), design=d))
    assert [table.item(1, c).text() for c in (1, 2, 3)] == ["40", "0.0002", "5 / 6"]
    assert table.item(1, 2).toolTip() == ""


def test_the_studies_say_they_are_coming_until_the_first_numbers_are_in(versus, qtbot):
    """Before the window's first studies arrive the versus plot's title says it is computing
    and the spline table shows every method with "…" for its numbers; the first numbers
    replace both.
    """
    title = versus.plot.getPlotItem().titleLabel
    assert "computing" in title.text
    versus.show_frame(SimpleNamespace(sweep=flute_sweep(np.arange(7.0), np.arange(7.0)),
                                      design=ToolDesign()))  # fmt: skip
    assert "computing" not in title.text
    panel = SplinePanel()
    qtbot.addWidget(panel)
    cells = [[panel.table.item(r, c) for c in range(4)] for r in range(3)]
    assert [[cell.text() for cell in row[1:]] for row in cells] == [["…"] * 3] * 3
    assert {cell.toolTip() for row in cells for cell in row} == {COMING}
    panel.show_frame(SimpleNamespace(splines=splines(17, 3e-3), design=ToolDesign()))
    assert [panel.table.item(0, c).text() for c in (1, 2, 3)] == ["17", "0.003", "3 / 4"]
    assert COMING not in {panel.table.item(r, c).toolTip() for r in range(3) for c in range(4)}


def test_status_text_grows_to_its_widest_text_and_shows_the_last(qtbot):
    text = StatusText()
    qtbot.addWidget(text)
    text.setText("preview rebuild 35 ms")
    narrow = text.sizeHint().width()
    text.setText("full rebuild 1234 ms · 123456 points · 234567 triangles")
    wide = text.sizeHint().width()
    assert wide > narrow
    text.setText("full rebuild 9 ms")
    assert text.text() == "full rebuild 9 ms"
    assert text.sizeHint().width() == wide


def test_section_handles_follow_each_frame_and_lose_the_invalid_red(qtbot):
    """A handle left red by a drag to an invalid design gets its own pen back with the next
    frame, and every handle sits on its control point of that frame's design."""
    from endmill_gui.gui.editing.controller import DesignController
    from endmill_gui.gui.plots import SectionView
    from endmill_gui.gui.plots import style as plot_style
    from endmill_gui.gui.rebuild import Frame
    from endmill_gui.work import frame_parts
    from endmill_gui.work.frame_parts import reference_profile_at

    view = SectionView(DesignController())
    qtbot.addWidget(view)
    d = ToolDesign()
    z = 0.5 * (d.tip_z + d.flute_end)
    view.show_frame(Frame.from_parts(frame_parts.frame_parts(d, "preview", z)))
    view.handles["P2"].setPen(plot_style.pen("invalid_handle", 2.5))
    e = d.with_changes(rake_angle=d.rake_angle + 3.0)
    frame = Frame.from_parts(frame_parts.frame_parts(e, "preview", z))
    view.show_frame(frame)
    own = plot_style.pen("control", 1.5)
    assert all(h.pen == own for h in view.handles.values())
    at = reference_profile_at(e, frame.placement)
    for name, handle in view.handles.items():
        np.testing.assert_allclose([handle.pos().x(), handle.pos().y()], at[name], atol=1e-9)
    view.plot.close()
