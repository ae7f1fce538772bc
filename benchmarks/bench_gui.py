"""GUI responsiveness under Xvfb: preview frame latency, UI-thread blocking, full rebuild.

Run: ``xvfb-run -a .venv/bin/python benchmarks/bench_gui.py``.
"""

import statistics
import time


def main(steps: int = 100) -> dict:
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance() or QApplication([])
    from endmill_gui.gui.main_window import MainWindow

    w = MainWindow()
    w.confirm_discard = lambda: True
    w.resize(1600, 1000)
    w.show()

    def wait(pred, timeout=30.0):
        t = time.perf_counter()
        while not pred() and time.perf_counter() - t < timeout:
            app.processEvents()
            time.sleep(0.001)

    wait(lambda: w.frame is not None and w.frame.quality == "full" and not w.rebuilder.busy)
    # 1. value change -> updated preview frame on screen
    latencies = []
    slider = w.panel.editors["helix_angle"].slider
    slider.setSliderDown(True)
    for k in range(20):
        shown = []
        w.viewport.frameShown.connect(shown.append)
        t = time.perf_counter()
        slider.setValue(30.0 + 0.5 * (k % 10))
        wait(lambda s=shown: s and s[-1].design == w.controller.design)
        latencies.append(1000 * (time.perf_counter() - t))
        w.viewport.frameShown.disconnect(shown.append)
        wait(lambda: not w.rebuilder.busy)
    # 2. UI-thread blocking during a 100-step drag (a timer measures event-loop gaps)
    gaps, last = [], [time.perf_counter()]

    def tick():
        now = time.perf_counter()
        gaps.append(1000 * (now - last[0]))
        last[0] = now

    timer = QTimer()
    timer.timeout.connect(tick)
    timer.start(1)
    for k in range(steps):
        slider.setValue(30.0 + 0.1 * k)
        t = time.perf_counter()
        while time.perf_counter() - t < 0.008:  # ~8 ms between mouse events
            app.processEvents()
    timer.stop()
    wait(lambda: not w.rebuilder.busy)
    # 3. release -> full frame on screen
    shown = []
    w.viewport.frameShown.connect(shown.append)
    t = time.perf_counter()
    slider.setSliderDown(False)
    wait(lambda: shown and shown[-1].quality == "full")
    full_ms = 1000 * (time.perf_counter() - t)
    result = {
        "preview_latency_median_ms": statistics.median(latencies),
        "ui_block_max_ms": max(gaps[1:]) if len(gaps) > 1 else float("nan"),
        "full_rebuild_ms": full_ms,
        "full_compute_ms": 1000 * shown[-1].seconds,
    }
    for key, value in result.items():
        print(f"{key:28s} {value:8.1f}")
    w.close()
    return result


if __name__ == "__main__":
    main()
