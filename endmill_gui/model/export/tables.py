"""Tables, cutting edges and designs as files: CSV and JSON, written atomically.

Pure numpy; meshes are written by `endmill_gui.render.export`. Also what every export (CLI
and window) shares: the design's name in the files (`design_name`) and the check that an
output can be written before a long build starts (`check_writable`).
"""

from __future__ import annotations

import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from .. import inertia
from ..design.tool import ToolDesign
from ..edges import curves as edges
from ..end import cutting_edges
from ..files import atomic_write_text
from ..section import cut as section

EDGE_POINTS = 400  # points per tooth in the CSV export
# unit of each quantity a table holds; a column is named ``<quantity>_<unit>`` (`column`)
UNITS = {
    "x": "mm", "y": "mm", "z": "mm", "area": "mm2", "cx": "mm", "cy": "mm",
    "ix": "mm4", "iy": "mm4", "ixy": "mm4", "i1": "mm4", "i2": "mm4", "angle": "rad",
    "rule_0.8r": "mm4",  # the 80 % rule of thumb π(0.8 r)⁴/4, thesis ch. 1.4
    "zone": "",
}  # fmt: skip
RULE = "rule_0.8r"


UNTITLED = "untitled"  # the name of a design without a file or preset, as the window says
_DESIGN_SUFFIXES = (".endmill.json", ".json")  # a design file's, the first that ends its name


def design_name(path: str | os.PathLike | None = None, preset: str | None = None) -> str:
    """The design's name in exported files (STEP product, FreeCAD tool bit).

    The design file's name without ``.endmill.json`` (or ``.json``); else the preset's name;
    else `UNTITLED`, as the window's title names a design without a file.
    """
    if path is not None:
        name = Path(path).name
        suffix = next((x for x in _DESIGN_SUFFIXES if name.lower().endswith(x)), "")
        return name[: len(name) - len(suffix)] or name
    return preset if preset is not None else UNTITLED


def check_writable(path: str | os.PathLike) -> Path:
    """Raise `OSError` naming ``path`` if no file can be written there; returns the path.

    Asked before an export's build, so a long build does not end in an error: the folder
    must exist (a path under a regular file or in a missing folder is refused) and take a
    new file (a probe file is created and removed again, so permissions, read-only file
    systems and ACLs are all asked), and ``path`` must not be a folder. The message names
    ``path`` as given, never the probe or the atomic write's temporary file.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"cannot write {path}: it is a folder")
    folder = path.parent
    ancestor = folder
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise NotADirectoryError(f"cannot write {path}: {ancestor} is a file, not a folder")
    if ancestor != folder:
        raise FileNotFoundError(f"cannot write {path}: the folder {folder} does not exist")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", dir=folder)
    except OSError as exc:
        raise type(exc)(f"cannot write {path}: {exc.strerror or exc}") from None
    os.close(fd)
    os.unlink(probe)
    return path


def column(quantity: str) -> str:
    """CSV column name of a quantity (`UNITS`) or a design field: ``i1_mm4``, ``helix_angle_deg``.

    Every table export (CLI and GUI) names its columns here, so one quantity has one name.
    """
    if quantity in UNITS:
        unit = UNITS[quantity]
    else:
        unit = ToolDesign.field_info(quantity).unit
    return f"{quantity}_{unit}" if unit else quantity


def _csv(header: list[str], rows: np.ndarray) -> str:
    """CSV text of a header and a 2-D array of numbers (17 significant digits)."""
    out = io.StringIO()
    out.write(",".join(header) + "\n")
    np.savetxt(out, rows, delimiter=",", fmt="%.17g")
    return out.getvalue()


def edges_csv_text(d: ToolDesign, n_points: int = EDGE_POINTS) -> str:
    """Cutting-edge points (mm), columns ``tooth, x, y, z, end``.

    First every tooth's side (and corner) edge from the tip up (eq. 2.4, ``end`` 0), then its
    end cutting edge from the corner inward (`end.cutting_edges.end_edges`, ``end`` 1; none
    without end teeth), ``n_points`` each.
    """
    curves = [(k, e, 0) for k, e in enumerate(edges.cutting_edges(d, n_points))]
    curves += [(k, e, 1) for k, e in enumerate(cutting_edges.end_edges(d, n_points))]
    rows = [np.column_stack([np.full(len(e), k), e, np.full(len(e), end)]) for k, e, end in curves]
    return _csv(["tooth", "x", "y", "z", "end"], np.vstack(rows))


def edges_json_text(d: ToolDesign) -> str:
    """The cutting edges as B-splines (thesis ch. 2.5): degree, knots, control points.

    Tooth 0's spline is fitted with the design's method and tolerance; tooth k's control
    points are tooth 0's turned by 2πk/n (the same knots and degree). The end cutting edges
    follow as B-splines too (``end_edges``, `end.edge_spline`: from the corner inward, within
    the same tolerance; empty without end teeth), each with its own knots.
    """
    from ..edges import spline as edge_spline  # scipy's splines on first use
    from ..end import edge_spline as end_edge_spline

    fit = edge_spline.fit(d, d.spline_tolerance, d.spline_method)
    control = np.asarray(fit.spline.c, dtype=float)
    teeth = []
    for k in range(d.flutes):
        turned = edges.turned(control, 2 * np.pi * k / d.flutes)
        teeth.append({"tooth": k, "control_points": turned.tolist()})
    doc = {
        "units": "mm",
        "parameter": "u in [0, 1], tip (z = -R) to the end of the flutes",
        "degree": int(fit.degree),
        "knots": np.asarray(fit.spline.t, dtype=float).tolist(),
        "method": fit.method,
        "tolerance": fit.tolerance,
        "max_error": fit.max_error,
        "n_control_points": fit.n_control_points,
        "teeth": teeth,
        "end_edges": [
            {
                "tooth": e.tooth,
                "parameter": "u in [0, 1], the corner (where the side edge ends) to the centre",
                "degree": int(e.spline.k),
                "knots": np.asarray(e.spline.t, dtype=float).tolist(),
                "control_points": np.asarray(e.spline.c, dtype=float).tolist(),
                "max_error": e.max_error,
            }
            for e in end_edge_spline.fit(d, d.spline_tolerance)
        ],
    }
    return json.dumps(doc, indent=2) + "\n"


def inertia_csv_text(d: ToolDesign, n_levels: int = 400) -> str:
    """Section properties along z (mm, mm², mm⁴, rad) and the 80 % rule, tip to shank end."""
    z = np.linspace(d.tip_z, d.shank_end, n_levels)
    table = inertia.along_z(d, z)
    names = [n for n in table.dtype.names if np.issubdtype(table.dtype[n], np.number)]
    columns = [table[n] for n in names] + [inertia.effective_radius_approximation(d, z)]
    return _csv([column(n) for n in [*names, RULE]], np.column_stack(columns))


def versus_csv_text(d: ToolDesign, field: str, values) -> str:
    """Reference-section properties while ``field`` takes each value; invalid rows are NaN."""
    points = inertia.versus(d, field, values)
    names = list(section.PROPERTY_FIELDS)
    rows = [
        [p.value] + [getattr(p.properties, n) if p.valid else np.nan for n in names] for p in points
    ]
    return _csv([column(n) for n in [field, *names]], np.array(rows, dtype=float))


def write_edges(d: ToolDesign, path: str | os.PathLike) -> Path:
    """Write the cutting edges: ``.json`` as B-splines, anything else as CSV points."""
    text = edges_json_text(d) if Path(path).suffix.lower() == ".json" else edges_csv_text(d)
    return atomic_write_text(path, text)


def write_inertia(d: ToolDesign, path: str | os.PathLike, n_levels: int = 400) -> Path:
    """Write `inertia_csv_text` to ``path`` atomically."""
    return atomic_write_text(path, inertia_csv_text(d, n_levels))


def write_versus(d: ToolDesign, path: str | os.PathLike, field: str, values) -> Path:
    """Write `versus_csv_text` to ``path`` atomically."""
    return atomic_write_text(path, versus_csv_text(d, field, values))
