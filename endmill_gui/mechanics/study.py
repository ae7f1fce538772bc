"""Peak force and tip deflection while one design field varies (thesis ch. 5, Fig. 5.3-5.4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..model.design import ToolDesign
from ..model.errors import DesignError
from .analysis import analyse
from .operation import Operation


@dataclass(frozen=True)
class CutPoint:
    """One value of a `versus` study; NaN numbers and the error for an invalid design."""

    value: float
    peak_force: float
    max_tip_deflection: float
    error: str | None = None


def versus(d: ToolDesign, op: Operation, field: str, values) -> list[CutPoint]:
    """`CutPoint` for each value of the numeric design ``field`` (rake_angle: Fig. 5.3).

    A design or cut that cannot be built at one value is reported in its point, not raised;
    an unknown or non-numeric field raises `DesignError`.
    """
    if field not in ToolDesign.numeric_field_names():
        raise DesignError(f"{field!r} is not a numeric design field", (field,))
    points = []
    for value in values:
        try:
            a = analyse(d.with_changes(**{field: value}), op, n_z=20, torsion=False)
        except DesignError as exc:
            points.append(CutPoint(value, math.nan, math.nan, str(exc)))
            continue
        points.append(CutPoint(value, a.peak_force, a.max_tip_deflection))
    return points
