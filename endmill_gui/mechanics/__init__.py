"""Mechanics of a cut: cutting conditions, milling forces, deflection, stress and torsion.

Built on the model's real sections (numpy and scipy; `sectionproperties` for torsion); never
imports Qt, PyVista or OpenCascade.
"""

from . import materials
from .analysis import CutAnalysis, analyse
from .deflection import deflection
from .errors import OperationError
from .forces import CuttingForces, cutting_forces, revolution
from .operation import Operation, check_fits

__all__ = [
    "CutAnalysis",
    "CuttingForces",
    "Operation",
    "OperationError",
    "analyse",
    "check_fits",
    "cutting_forces",
    "deflection",
    "materials",
    "revolution",
]
