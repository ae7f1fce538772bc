"""Shared fixtures: isolated QSettings for every test, VTK into the Xvfb display."""

import os

import pytest

os.environ.setdefault("QT_API", "pyside6")


@pytest.fixture(autouse=True)
def _isolated_settings(tmp_path, request):
    """Every test gets its own QSettings folder, so a developer's configuration is never read."""
    if request.node.get_closest_marker("gui") is None:
        yield
        return
    from PySide6.QtCore import QCoreApplication, QSettings

    QCoreApplication.setOrganizationName("endmill-studio-tests")
    QCoreApplication.setApplicationName("EndMill Studio tests")
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    for scope in (QSettings.Scope.UserScope, QSettings.Scope.SystemScope):
        QSettings.setPath(QSettings.Format.IniFormat, scope, str(tmp_path / "settings"))
    yield


@pytest.fixture(autouse=True)
def _close_plotters(request):
    """Close every PyVista plotter a GUI test opened (VTK windows must not leak)."""
    yield
    if request.node.get_closest_marker("gui") is None:
        return
    import pyvista

    pyvista.close_all()
