"""GUI fixtures: a main window with the default design whose first full frame is shown."""

import os

import pytest

if not os.environ.get("DISPLAY"):
    pytest.skip("GUI tests need a display; run them under xvfb-run", allow_module_level=True)

import pyvista  # noqa: E402

pyvista.OFF_SCREEN = False


def pytest_collection_modifyitems(items):
    for item in items:
        if "tests/gui" in str(item.fspath):
            item.add_marker(pytest.mark.gui)


@pytest.fixture
def window(qtbot):
    from endmill_gui.gui.main_window import MainWindow

    w = MainWindow()
    qtbot.addWidget(w)
    w.resize(1400, 900)
    w.show()
    qtbot.waitUntil(lambda: w.frame is not None and w.frame.quality == "full", timeout=20000)
    yield w
    w.controller.undo_stack.setClean()
    w.close()


def settle(qtbot, w, timeout=20000):
    """Wait until the rebuilder is idle and the last frame is of the current design at full."""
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
