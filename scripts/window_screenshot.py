"""Save a screenshot of the designer's window: ``window_screenshot.py [OUT.png] [WxH]``.

The window shows the default design in the default dock layout at ``WxH`` pixels (default
1600x1000, the README's ``assets/window.png``); settings go to a temporary folder, so a
user's saved layout is never read.
"""

import sys
import tempfile
import time


def main(argv=None) -> int:
    """Open the window, wait for the first full-quality frame, save the image."""
    argv = sys.argv[1:] if argv is None else argv
    out = argv[0] if argv else "assets/window.png"
    width, height = (int(v) for v in (argv[1] if len(argv) > 1 else "1600x1000").split("x"))
    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QApplication

    with tempfile.TemporaryDirectory() as folder:
        QSettings.setDefaultFormat(QSettings.Format.IniFormat)
        QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, folder)
        app = QApplication.instance() or QApplication([])
        app.setOrganizationName("endmill-studio-screenshot")
        app.setApplicationName("EndMill Studio screenshot")
        from endmill_gui.gui.main_window import MainWindow

        w = MainWindow()
        w.confirm_discard = lambda: True
        w.resize(width, height)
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
