"""GUI fixtures: a main window with the default design whose first full frame is shown."""

import os

import pytest

if not os.environ.get("DISPLAY"):
    pytest.skip("GUI tests need a display; run them under xvfb-run", allow_module_level=True)

import pyvista  # noqa: E402

pyvista.OFF_SCREEN = False


@pytest.hookimpl(wrapper=True)
def pytest_collection_modifyitems(config, items):
    """Mark the GUI tests ``gui`` (before ``-m`` selects); then, of what is selected, leave the
    monkey's short day out of a run of its long day, whose first steps are the short day's."""
    for item in items:
        if "tests/gui" in str(item.fspath):
            item.add_marker(pytest.mark.gui)
    yield
    days = {item.name: item for item in items if item.path.name == "test_monkey.py"}
    if "test_a_long_day" in days and "test_a_short_day" in days:
        items.remove(days["test_a_short_day"])
        config.hook.pytest_deselected(items=[days["test_a_short_day"]])
    return None


def _open(qtbot, w) -> None:
    """Show ``w`` at the tests' size and wait for its first full frame."""
    w.resize(1400, 900)
    w.show()
    qtbot.waitUntil(lambda: w.frame is not None and w.frame.quality == "full", timeout=20000)


@pytest.fixture
def window(qtbot, monkeypatch, request):
    """The main window, its first full frame shown.

    A test module that sets ``CUTTING_IN_FRONT = True`` gets it with the Cutting dock's tab in
    front (behind another it computes nothing, and its editors cannot take the focus). One that
    sets ``SHARED_WINDOW = True`` (its tests look at what they set themselves, not at how the
    window opens or schedules its work) shares one window among its tests, brought back to the
    default design and conditions, the default layout and the Iso camera before each.
    """
    from endmill_gui.gui.window.dock_layout import on_screen
    from endmill_gui.gui.window.main_window import MainWindow

    if getattr(request.module, "SHARED_WINDOW", False):
        w = request.getfixturevalue("_shared_window")
        _refresh(qtbot, w)
    else:
        monkeypatch.setattr(MainWindow, "confirm_discard", lambda self: True)
        w = MainWindow()
        qtbot.addWidget(w)
        _open(qtbot, w)
    if getattr(request.module, "CUTTING_IN_FRONT", False):
        w.docks["cutting"].raise_()
        qtbot.waitUntil(lambda: on_screen(w.cutting), timeout=5000)
    yield w
    if not getattr(request.module, "SHARED_WINDOW", False):
        w.close()


@pytest.fixture(scope="module")
def _shared_window(qapp, tmp_path_factory, request):
    """The window a ``SHARED_WINDOW`` module's tests share (`window`), with settings of its own."""
    from helpers import isolate_settings
    from pytestqt.qtbot import QtBot

    from endmill_gui.gui.window.main_window import MainWindow

    with pytest.MonkeyPatch.context() as patch:
        isolate_settings(patch, tmp_path_factory.mktemp("shared-window"))
        patch.setattr(MainWindow, "confirm_discard", lambda self: True)
        w = MainWindow()
        _open(QtBot(request), w)
        yield w
        w.close()
        pyvista.close_all()


def _refresh(qtbot, w) -> None:
    """Bring a shared window back to how it opened: dialogs closed, File ▸ New, View ▸ Reset
    layout and the Iso camera, the section at mid-flute, the versus plots' fields; then wait
    for its full frame."""
    from PySide6.QtWidgets import QApplication, QDockWidget

    from endmill_gui.gui.plots import cutting_versus, versus
    from endmill_gui.gui.window import menus
    from endmill_gui.gui.window.main_window import opening_section_z

    for widget in QApplication.topLevelWidgets():
        if widget is not w and widget.isVisible() and not isinstance(widget, QDockWidget):
            widget.close()
    w.new()
    w.actions.parallel.setChecked(False)
    w.resize(1400, 900)
    menus.default_layout(w)
    w.set_section_z(opening_section_z(w.controller.design))
    w.viewport.camera("iso")
    for plot, field in (
        (w.versus, versus.DEFAULT_FIELD),
        (w.cutting.plot.versus, cutting_versus.DEFAULT_FIELD),
    ):
        plot.combo.setCurrentIndex(plot.combo.findData(field))
    _settle(qtbot, w)


@pytest.fixture
def settle(qtbot):
    """Wait until the rebuilder is idle and the last frame is of the current design at full."""
    return lambda w: _settle(qtbot, w)


def _settle(qtbot, w, timeout=20000):
    qtbot.waitUntil(
        lambda: (
            not w.rebuilder.busy
            and w.frame is not None
            and w.frame.design == w.controller.design
            and w.frame.quality == "full"
        ),
        timeout=timeout,
    )
    return w.frame
