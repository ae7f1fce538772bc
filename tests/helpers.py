"""What the tests share: reference integrals, mesh checks, seeded designs, unwritable paths.

No test module imports another; what two of them need lives here (and the hypothesis
strategies in `strategies`, the exact mesh predicates in `mesh_checks`, the OpenCascade probes
in `cad/probes`).
"""

from __future__ import annotations

import dataclasses
import functools
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv
import shapely
from scipy.integrate import simpson
from strategies import AUTOMATIC

from endmill_gui.model import DesignError, ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.edges import envelope
from endmill_gui.model.edges import spline as edge_spline
from endmill_gui.model.end import geometry as end_geometry
from endmill_gui.model.end import sections as end_section
from endmill_gui.model.mesh import body as solid
from endmill_gui.model.section import cut as section


# --- integrals along z ----------------------------------------------------------------------
def gauss_legendre(breaks, piece: float = 0.5, nodes: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Nodes z (mm) and weights (mm) over [min, max] of ``breaks``: ``nodes`` per piece.

    The pieces lie between the sorted ``breaks`` (heights, mm), each interval split into
    equal pieces of at most ``piece`` mm; ∫ f dz ≈ Σ weights · f(z).
    """
    breaks = np.unique(np.asarray(breaks, dtype=float))
    parts = np.ceil(np.diff(breaks) / piece).astype(int)
    spans = zip(breaks[:-1], breaks[1:], parts, strict=True)
    grid = np.concatenate([*(np.linspace(a, b, n + 1)[:-1] for a, b, n in spans), breaks[-1:]])
    x, w = np.polynomial.legendre.leggauss(nodes)
    mid, half = (grid[1:] + grid[:-1]) / 2, np.diff(grid) / 2
    return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()


def shoelace(poly: np.ndarray) -> float:
    """Signed area (mm²) of a polygon, positive counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


@functools.lru_cache(maxsize=64)
def integrated_volume(d: ToolDesign, n: int = 801) -> float:
    """∫A(z)dz by Simpson over the fluted part and the neck, plus the shank prism."""
    z = np.linspace(d.tip_z, d.neck_end, n)
    ring = section.rings(d, z)
    x, y = ring[..., 0], ring[..., 1]
    areas = 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)
    shank = shoelace(section.polygon_at(d, d.shank_end)) * d.shank_length
    return float(simpson(areas, x=z)) + shank


def removed_by_sections(d: ToolDesign, n: int = 400) -> float:
    """∫(A_uncut - A_cut) dz over the tip zone, Simpson's rule."""
    z = np.linspace(d.tip_z + 1e-9, end_geometry.zone_top(d), 2 * n + 1)
    diff = []
    for h in z:
        uncut = section.properties(section.polygon_at(d, h)).area
        try:
            cut = end_section.properties_at(d, h).area
        except DesignError:
            cut = 0.0
        diff.append(uncut - cut)
    w = np.ones(len(z))
    w[1:-1:2], w[2:-1:2] = 4, 2
    return float((z[1] - z[0]) / 3 * w @ np.array(diff))


# --- meshes ---------------------------------------------------------------------------------
def closed_and_oriented(triangles: np.ndarray, n_points: int) -> bool:
    """Every directed edge once and its reverse present: closed, consistently oriented."""
    directed = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    key = np.sort(directed[:, 0] * n_points + directed[:, 1])
    reverse = np.sort(directed[:, 1] * n_points + directed[:, 0])
    return bool((np.diff(key) > 0).all() and np.array_equal(key, reverse))


def check_closed_manifold(mesh: solid.BodyMesh) -> None:
    """Closed and consistently oriented (every edge shared by two triangles), no stray vertex."""
    assert closed_and_oriented(mesh.triangles, len(mesh.points))
    assert np.unique(mesh.triangles).size == len(mesh.points)


def slice_polyline(mesh: solid.BodyMesh, z: float) -> tuple[np.ndarray, float]:
    """Points of the mesh's slice at ``z`` and its area, each segment oriented by its face."""
    faces = np.column_stack([np.full(len(mesh.triangles), 3), mesh.triangles]).ravel()
    poly = pv.PolyData(mesh.points, faces)
    a, b, c = (mesh.points[mesh.triangles[:, i]] for i in range(3))
    poly.cell_data["normal"] = np.cross(b - a, c - a)
    cut = poly.slice(normal=(0, 0, 1), origin=(0, 0, z))
    lines = cut.lines.reshape(-1, 3)[:, 1:]
    p, q = cut.points[lines[:, 0], :2], cut.points[lines[:, 1], :2]
    n = cut.cell_data["normal"]
    # a counter-clockwise outline runs along z × (outward normal)
    backwards = (q - p)[:, 0] * -n[:, 1] + (q - p)[:, 1] * n[:, 0] < 0
    p[backwards], q[backwards] = q[backwards].copy(), p[backwards].copy()
    area = 0.5 * float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))
    return np.asarray(cut.points)[:, :2], area


# --- designs --------------------------------------------------------------------------------
def random_designs(count: int = 20, seed: int = 5) -> list[ToolDesign]:
    """``count`` valid designs drawn with ``seed``: every end type, 2-6 flutes, both hands."""
    rng = np.random.default_rng(seed)
    designs: list[ToolDesign] = []
    while len(designs) < count:
        ball = rng.random() < 0.2
        rs = 0.0 if ball else float(rng.uniform(1.0, 10.0))
        r = (
            float(rng.uniform(0.5, 5.0))
            if ball
            else float(rng.choice([0.0, rng.uniform(0.1, 3.0)]))
        )
        rk = rs + r
        try:
            d = ToolDesign.from_sizes(
                fillet_center_radius=rs,
                corner_radius=r,
                flute_length=float(rng.uniform(max(r, 2.0), 40.0)),
                taper_angle=float(rng.choice([0.0, rng.uniform(0.5, 8.0)])),
                helix_angle=float(rng.uniform(0.0, 50.0)),
                flutes=int(rng.integers(2, 7)),
                hand=str(rng.choice(["right", "left"])),
                edge_law="constant-lead" if ball or rng.random() < 0.3 else "constant-helix",
                core_radius=float(rng.uniform(0.45, 0.7)) * rk,
                core_contact_angle=float(rng.uniform(5.0, 20.0)),
                rake_angle=float(rng.uniform(-5.0, 15.0)),
                relief_angle=float(rng.uniform(5.0, 15.0)),
                clearance_angle=float(rng.uniform(20.0, 35.0)),
                rake_length=float(rng.uniform(0.1, 0.2)) * rk,
                clearance_length=float(rng.uniform(0.1, 0.25)) * rk,
                land_length=float(rng.uniform(0.03, 0.1)) * rk,
                neck_runout_length=float(rng.uniform(0.8, 1.5)) * rk,
                shank_radius=float(rng.uniform(0.8, 1.1)) * rk,
                shank_length=float(rng.uniform(5.0, 30.0)),
            )
        except DesignError:
            continue
        designs.append(d)
    return designs


def check_valid(d: ToolDesign) -> None:
    """What a valid design must do: finite lag angles and edges, every spline fit within tol."""
    z = np.linspace(*envelope.z_range(d), 500)
    assert np.all(np.isfinite(edges.lag_angle(d, z)))
    assert np.all(np.isfinite(edges.lag_angle(d, z + 5.0)))
    curves = edges.cutting_edges(d, 200)
    assert len(curves) == d.flutes
    assert all(np.all(np.isfinite(c)) for c in curves)
    # keep the sweep fast: every method, at a tolerance that scales with the tool
    tol = max(d.spline_tolerance, 2e-3 * d.reference_radius, 0.02)
    for method in ("lsq", "taylor", "interpolate"):
        fit = edge_spline.fit(d, tol, method)
        assert np.isfinite(fit.max_error)
        assert fit.max_error <= tol
        assert np.all(np.isfinite(fit.spline.c))


def moved(d: ToolDesign, name: str) -> ToolDesign | None:
    """``d`` with field ``name`` moved to another valid value, or ``None`` if none is found."""
    info, value = ToolDesign.field_info(name), getattr(d, name)
    if info.choices:
        candidates = [c for c in info.choices if c != value]
    elif info.integer:
        candidates = [value + 1, value - 1]
    else:
        value = AUTOMATIC[name] if value is None else value
        step = 0.03 * (info.maximum - info.minimum)
        candidates = [min(info.maximum, value + step), max(info.minimum, value - step)]
    for candidate in candidates:
        try:
            return d.with_changes(**{name: candidate})
        except DesignError:
            continue
    return None


def same(a, b) -> bool:
    """Equal to the last bit, through tuples, dicts, arrays, dataclasses and shapely shapes."""
    if isinstance(a, shapely.Geometry):
        return same(shapely.get_coordinates(a), shapely.get_coordinates(b))
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and np.array_equal(a, b)
    if dataclasses.is_dataclass(a):
        return all(same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    return a == b


# --- outputs no export may write -------------------------------------------------------------
# Tests run as root, where a folder's permission bits do not stop a write; a read-only folder is
# then one of the kernel's (``/sys`` takes no new file, whoever asks).
CASES = ("under a file", "missing folder", "read-only folder")


def _takes_a_file(folder: Path) -> bool:
    try:
        fd, probe = tempfile.mkstemp(dir=folder)
    except OSError:
        return False
    os.close(fd)
    os.unlink(probe)
    return True


def unwritable_path(tmp_path: Path, case: str, name: str) -> Path:
    """A path named ``name`` that cannot be written, of the kind ``case`` (`CASES`).

    Skips the test when no read-only folder can be had.
    """
    if case == "under a file":
        (tmp_path / "a-file").write_text("a file, not a folder")
        return tmp_path / "a-file" / name
    if case == "missing folder":
        return tmp_path / "missing" / name
    folder = tmp_path / "read-only"
    folder.mkdir(exist_ok=True)
    folder.chmod(0o555)
    if _takes_a_file(folder):  # root
        folder = Path("/sys")
        if not folder.is_dir() or _takes_a_file(folder):
            pytest.skip("no read-only folder to write into")
    return folder / name


def reason(case: str) -> str:
    """What `model.export.tables.check_writable` says of a path of ``case``."""
    return {
        "under a file": "is a file, not a folder",
        "missing folder": "does not exist",
        "read-only folder": "Permission denied",
    }[case]


def isolate_settings(monkeypatch, folder: Path) -> None:
    """QSettings and the data folders (``QStandardPaths.AppDataLocation``: autosaves) under
    ``folder``, so that a developer's configuration and work are never read or touched."""
    monkeypatch.setenv("XDG_DATA_HOME", str(folder / "data"))
    from PySide6.QtCore import QCoreApplication, QSettings

    QCoreApplication.setOrganizationName("endmill-studio-tests")
    QCoreApplication.setApplicationName("EndMill Studio tests")
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    for scope in (QSettings.Scope.UserScope, QSettings.Scope.SystemScope):
        QSettings.setPath(QSettings.Format.IniFormat, scope, str(folder / "settings"))
