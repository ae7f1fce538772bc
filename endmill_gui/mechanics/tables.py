"""The cut's results as CSV tables, written atomically."""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from ..model.files import atomic_write_text
from .forces import CuttingForces

FORCE_COLUMNS = ("angle_deg", "fx_N", "fy_N", "fz_N", "resultant_N", "torque_Nm", "power_W")


def forces_csv_text(f: CuttingForces) -> str:
    """One row per cutter angle: `FORCE_COLUMNS` (17 significant digits)."""
    rows = np.column_stack([np.degrees(f.angles), f.fx, f.fy, f.fz, f.resultant, f.torque, f.power])
    out = io.StringIO()
    out.write(",".join(FORCE_COLUMNS) + "\n")
    np.savetxt(out, rows, delimiter=",", fmt="%.17g")
    return out.getvalue()


def write_forces(path: str | os.PathLike, f: CuttingForces) -> Path:
    """Write `forces_csv_text` to ``path`` atomically."""
    return atomic_write_text(path, forces_csv_text(f))
