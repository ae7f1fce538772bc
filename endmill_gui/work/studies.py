"""The window's studies of a design: inertia versus a parameter and the edge-spline fits.

Pure functions of a `ToolDesign` (and the swept field's values), with plain results (dicts of
floats and arrays) that pickle: they run in a worker process (`jobs`), away from the UI
thread's interpreter lock. Nothing here imports Qt or PyVista (an import-linter contract), so
the worker process never loads them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..model import DesignError, ToolDesign, inertia

SPLINE_METHODS = ("taylor", "interpolate", "lsq")
# what the edge fits read: the envelope, the helix and edge law, and the conversion settings
SPLINE_FIELDS = (
    *ToolDesign.fields_in_group("Envelope"),
    *ToolDesign.fields_in_group("Helix & edges"),
    "spline_tolerance",
    "taylor_order",
)


def sweep_key(d: ToolDesign, field: str, values: tuple[float, ...]) -> tuple:
    """What `versus` of ``field`` over ``values`` depends on: every other field's value."""
    others = tuple(getattr(d, n) for n in ToolDesign.field_names() if n != field)
    return (field, tuple(values), others)


def spline_key(d: ToolDesign) -> tuple:
    """What `splines` depends on: the values of `SPLINE_FIELDS`."""
    return tuple(getattr(d, n) for n in SPLINE_FIELDS)


def versus(d: ToolDesign, field: str, values: tuple[float, ...]) -> dict:
    """Principal moments i1, i2 (mm⁴) of the reference section at each value of ``field``.

    Returns ``"field"``, ``"values"``, ``"i1"``, ``"i2"`` (NaN where the design is invalid)
    and ``"errors"`` (the refusal's message, ``""`` where valid); `inertia.versus`.
    """
    points = inertia.versus(d, field, list(values))
    return {
        "field": field,
        "values": np.array(values, dtype=float),
        "i1": np.array([p.properties.i1 if p.valid else math.nan for p in points]),
        "i2": np.array([p.properties.i2 if p.valid else math.nan for p in points]),
        "errors": [p.error or "" for p in points],
    }


def _never() -> bool:
    return False


def splines(d: ToolDesign, stop: Callable[[], bool] = _never) -> dict | None:
    """Per fit method (`SPLINE_METHODS`): control points, max error (mm) and pieces, or error.

    `edges.spline.fit` at the design's ``spline_tolerance``; a refused fit gives ``"error"``.
    ``None`` if ``stop()`` turned true before a method (the run is superseded, `jobs.Slot`).
    """
    from ..model.edges import (
        spline as edge_spline,  # scipy's splines: not imported by the window's process
    )

    out = {}
    for method in SPLINE_METHODS:
        if stop():
            return None
        try:
            fit = edge_spline.fit(d, d.spline_tolerance, method)
        except DesignError as exc:
            out[method] = {"error": str(exc)}
            continue
        out[method] = {
            "n_control_points": fit.n_control_points,
            "max_error": fit.max_error,
            "pieces": (fit.pieces_torus, fit.pieces_cone),
        }
    return out
