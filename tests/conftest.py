"""Shared fixtures: isolated QSettings for every test, VTK into the Xvfb display, under
pytest-xdist an X server of each worker's own, and one folder of kept finite-element solutions
for the whole run."""

import os
import shutil
import subprocess
import tempfile

import pytest

os.environ.setdefault("QT_API", "pyside6")

STEP_GROUPS = 2  # xdist groups of the STEP sweep's designs
SCREEN = "1920x1080x24"  # a worker's own display: the one `make test` runs the suite on


def pytest_configure(config):
    """The run's kept finite-element solutions (`_share_solutions`); a worker's X server
    (`_own_display`)."""
    _share_solutions(config)
    _own_display(config)


def _share_solutions(config):
    """Every process of the run (the xdist workers, the windows and lanes they start) keeps its
    finite-element solutions in one folder, empty at the start (`mechanics.kept`): a shape is
    solved once a run, whichever process needs it first."""
    from endmill_gui.mechanics.kept import FOLDER_ENV

    if FOLDER_ENV in os.environ:  # an xdist worker: the controller's folder
        return
    folder = tempfile.mkdtemp(prefix="endmill-solutions-")
    os.environ[FOLDER_ENV] = folder
    config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))


def _own_display(config):
    """An xdist worker shows its windows on an Xvfb of its own, started before Qt connects.

    Two workers on one display would see each other's windows in their screen grabs and take
    each other's keyboard focus.
    """
    if not (os.environ.get("PYTEST_XDIST_WORKER") and os.environ.get("DISPLAY")):
        return
    if shutil.which("Xvfb") is None:
        return
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", SCREEN, "-nolisten", "tcp"],
        pass_fds=(write,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as displayfd:  # Xvfb writes its display number once it accepts clients
        number = displayfd.readline().strip()
    if not number:
        raise RuntimeError(f"Xvfb did not start (exit code {server.wait()})")
    os.environ["DISPLAY"] = f":{number}"

    def stop():
        server.terminate()
        server.wait()

    config.add_cleanup(stop)


def pytest_collection_modifyitems(items):
    """One xdist group per test module (its module-scoped fixtures are built once), and one
    for all of tests/cad: its modules share the preset solids `probes.tool_solid` caches. The
    sweep of swept designs (`STEP_GROUPS` groups, by design) shares nothing: both workers take
    part of it.

    The groups that hold ``slow`` tests run first: xdist hands a worker the next group in
    collection order when it is free (``make test`` passes ``--no-loadscope-reorder``, without
    which xdist orders the groups by their number of tests), so a long group left for last
    would run alone at the end while the other worker idles.
    """
    group_of, slow = {}, set()
    for item in items:
        path = item.path.relative_to(item.config.rootpath)
        group = "cad" if path.parts[:2] == ("tests", "cad") else str(path)
        if path.name == "test_step_sweep.py" and hasattr(item, "callspec"):
            group = f"{path}:{item.callspec.params['index'] % STEP_GROUPS}"
        item.add_marker(pytest.mark.xdist_group(group))
        group_of[item.nodeid] = group
        if item.get_closest_marker("slow") is not None:
            slow.add(group)
    items.sort(key=lambda item: group_of[item.nodeid] not in slow)  # stable within each


@pytest.fixture(autouse=True)
def _isolated_settings(tmp_path, request, monkeypatch):
    """Every GUI test gets its own QSettings and data folders (`helpers.isolate_settings`)."""
    if request.node.get_closest_marker("gui") is not None:
        from helpers import isolate_settings

        isolate_settings(monkeypatch, tmp_path)


@pytest.fixture(autouse=True)
def _close_plotters(request):
    """Close every PyVista plotter a GUI test opened (VTK windows must not leak); a module
    sharing a window (``SHARED_WINDOW``) closes them when its window goes."""
    yield
    if request.node.get_closest_marker("gui") is None:
        return
    if getattr(request.module, "SHARED_WINDOW", False):  # its window's, at the module's end
        return
    import pyvista

    pyvista.close_all()
