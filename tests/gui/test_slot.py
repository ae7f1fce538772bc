"""`jobs.Slot`: latest wins, run numbers, stop tokens, results kept by their inputs, stale runs.

Driven with small fast functions in the "studies" lane's worker process."""

import time

import pytest

from endmill_gui.gui import jobs

pytestmark = pytest.mark.gui


def _value(x, seconds: float = 0.0) -> tuple:
    """(``x``, when it ran) after a pause of ``seconds`` (module level: it pickles)."""
    time.sleep(seconds)
    return x, time.perf_counter()


def _until_stopped(seconds: float, stop=None) -> tuple:
    """(whether ``stop()`` turned true, after how many seconds), waiting at most ``seconds``."""
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        if stop is not None and stop():
            return True, time.perf_counter() - start
        time.sleep(0.001)
    return False, seconds


@pytest.fixture
def slot(qtbot):
    """A `Slot` factory in the "studies" lane, its process up; ``.done`` and ``.stale`` lists."""

    def make(**kwargs):
        done, stale = [], []
        made = jobs.Slot("studies", done.append, stale=stale.append, **kwargs)
        made.outcomes = done, stale
        return made

    warm = make()
    warm.submit(int)
    qtbot.waitUntil(lambda: bool(warm.outcomes[0]), timeout=60000)
    return make


def test_the_latest_run_wins_and_a_superseded_one_is_stale(slot, qtbot):
    s = slot()
    done, stale = s.outcomes
    assert [s.submit(_value, x, 0.3) for x in "abc"] == [1, 2, 3]
    assert s.busy
    qtbot.waitUntil(lambda: not s.busy, timeout=20000)
    qtbot.wait(100)
    assert [(o.run, o.value[0]) for o in done] == [(3, "c")]  # b never ran: c replaced it
    assert [(o.run, o.value[0]) for o in stale] == [(1, "a")]
    assert stale[0].value[1] < done[0].value[1]  # c followed a, in the lane's process


def test_a_superseded_run_stops_at_its_token_and_the_latest_does_not(slot, qtbot):
    s = slot(stops=True)
    done, stale = s.outcomes
    s.submit(_until_stopped, 30.0)
    qtbot.wait(300)  # running in the studies process
    s.submit(_until_stopped, 0.3)
    qtbot.waitUntil(lambda: bool(done), timeout=30000)
    ((stopped, seconds),) = [o.value for o in stale]
    assert stopped
    assert seconds < 20.0
    assert done[0].value == (False, 0.3)


def test_a_kept_key_is_answered_at_once_without_running(slot, qtbot):
    s = slot(kept=2)
    done, _ = s.outcomes
    s.submit(_value, 1, key="one")
    qtbot.waitUntil(lambda: bool(done), timeout=20000)
    first = done[0].value
    assert s.result("one") == first
    assert s.submit(_value, 1, key="one") == 2
    assert done[1].value == first  # at once: the very value, not run again
    assert done[1].run == 2
    assert done[1].pid is None
    for k, key in enumerate(("two", "three")):
        s.submit(_value, k, key=key)
        qtbot.waitUntil(lambda n=k: len(done) == 3 + n, timeout=20000)
    assert s.result("one") is None  # the oldest of three, beyond `kept`
    assert s.result("three") == done[-1].value


def test_the_key_computing_is_not_run_twice_and_a_cancelled_run_delivers_nothing(slot, qtbot):
    s = slot(kept=4)
    done, stale = s.outcomes
    assert s.submit(_value, "a", 0.3, key="a") == 1
    s.submit(_value, "b", key="b")
    assert s.submit(_value, "a", 0.3, key="a") == 1  # the run computing is the latest again
    assert s.key == "a"
    qtbot.waitUntil(lambda: not s.busy, timeout=20000)
    qtbot.wait(100)
    assert [(o.run, o.value[0]) for o in done] == [(1, "a")]
    assert stale == []
    assert s.result("b") is None  # b never ran
    s.submit(_value, "c", 0.2, key="c")
    s.cancel()
    assert not s.busy
    qtbot.waitUntil(lambda: s.result("c") is not None, timeout=20000)  # still kept on arrival
    qtbot.wait(100)
    assert len(done) == 1
    assert stale == []
