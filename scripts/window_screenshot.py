"""Save a screenshot of the whole designer's window: ``window_screenshot.py OUT.png``."""

import sys
import time


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = argv[0] if argv else "assets/window.png"
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance() or QApplication([])
    app.setOrganizationName("endmill-studio-screenshot")
    app.setApplicationName("EndMill Studio screenshot")
    from endmill_gui.gui.main_window import MainWindow

    w = MainWindow()
    w.confirm_discard = lambda: True
    w.resize(1600, 1000)
    w.show()
    t = time.perf_counter()
    while time.perf_counter() - t < 30 and (
        w.frame is None or w.frame.quality != "full" or w.rebuilder.busy
    ):
        app.processEvents()
        time.sleep(0.01)
    for _ in range(20):
        app.processEvents()
    print(w.export_window(out))
    w.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
