"""Workpiece materials: cutting-force coefficients from data files (Altintas, ch. 2).

The built-in library is ``materials.json`` beside this module; `add_file` adds a user's file
of the same form. Each entry cites its source and is either

- ``"direct"``: the milling coefficients K_tc, K_rc, K_ac (N/mm²) and K_te, K_re, K_ae (N/mm)
  as measured, or
- ``"orthogonal"``: orthogonal cutting data (shear stress τs, friction angle βa(αn), chip
  ratio rc(αn, h)) turned into oblique coefficients for the tool's own normal rake αn and
  inclination i by the orthogonal-to-oblique transformation with Stabler's rule η = i
  (Budak, Altintas & Armarego 1996; Altintas, *Manufacturing Automation*, eq. 2.21-2.22).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from .errors import OperationError

BUILT_IN = Path(__file__).with_name("materials.json")
SCHEMA = "endmill-studio/materials"


class Coefficients(NamedTuple):
    """Cutting (N/mm²) and edge (N/mm) force coefficients of the mechanistic model."""

    k_tc: float
    k_rc: float
    k_ac: float
    k_te: float
    k_re: float
    k_ae: float


@dataclass(frozen=True)
class Material:
    """One workpiece material of the library.

    Attributes
    ----------
    name : str
        Its name, e.g. ``"Ti-6Al-4V"``.
    model : str
        ``"direct"`` or ``"orthogonal"`` (module docstring).
    data : dict
        The entry's numbers as in the file.
    source : str
        Where the numbers come from.
    """

    name: str
    model: str
    data: dict
    source: str

    def __hash__(self) -> int:
        return hash((self.name, self.model, json.dumps(self.data, sort_keys=True)))

    def coefficients(self, normal_rake: float, inclination: float, h: float) -> Coefficients:
        """The force coefficients for a tool of normal rake αn and inclination i (rad).

        ``h`` (mm) is the chip thickness at which the orthogonal chip ratio is evaluated
        (ignored by direct coefficients).
        """
        edge = self.data["edge"]
        k_te, k_re, k_ae = edge["K_te"], edge["K_re"], edge["K_ae"]
        if self.model == "direct":
            c = self.data["cutting"]
            return Coefficients(c["K_tc"], c["K_rc"], c["K_ac"], k_te, k_re, k_ae)
        return Coefficients(*oblique(self.data, normal_rake, inclination, h), k_te, k_re, k_ae)


def oblique(data: dict, normal_rake: float, inclination: float, h: float) -> tuple:
    """K_tc, K_rc, K_ac (N/mm²) from orthogonal data (Altintas eq. 2.21-2.22, η = i).

    αn in degrees enters the empirical laws: βa = b0 + b1·αn, rc = (c0 + c1·αn)·h^(c2 + c3·αn);
    the shear angle is tan φn = rc·cos αn / (1 − rc·sin αn), the normal friction angle
    tan βn = tan βa·cos η.
    """
    a_deg = math.degrees(normal_rake)
    b0, b1 = data["friction_angle"]
    c0, c1, c2, c3 = data["chip_ratio"]
    tau = data["shear_stress"]
    beta_a = math.radians(b0 + b1 * a_deg)
    rc = (c0 + c1 * a_deg) * h ** (c2 + c3 * a_deg)
    phi = math.atan2(rc * math.cos(normal_rake), 1.0 - rc * math.sin(normal_rake))
    eta = inclination  # Stabler's rule
    beta = math.atan(math.tan(beta_a) * math.cos(eta))
    root = math.sqrt(
        math.cos(phi + beta - normal_rake) ** 2 + (math.tan(eta) * math.sin(beta)) ** 2
    )
    scale = tau / (math.sin(phi) * root)
    k_tc = scale * (
        math.cos(beta - normal_rake) + math.tan(inclination) * math.tan(eta) * math.sin(beta)
    )
    k_rc = scale * math.sin(beta - normal_rake) / math.cos(inclination)
    k_ac = scale * (
        math.cos(beta - normal_rake) * math.tan(inclination) - math.tan(eta) * math.sin(beta)
    )
    return k_tc, k_rc, k_ac


_REQUIRED = {
    "direct": {"cutting": ("K_tc", "K_rc", "K_ac"), "edge": ("K_te", "K_re", "K_ae")},
    "orthogonal": {"edge": ("K_te", "K_re", "K_ae")},
}
_ORTHOGONAL_LISTS = {"friction_angle": 2, "chip_ratio": 4}


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise OperationError(f"{where} must be a finite number, got {value!r}", ("material",))
    return float(value)


def _material(name: str, entry: Any, origin: str) -> Material:
    """Check one file entry and make it a `Material`; raises `OperationError`."""
    where = f"material {name!r} in {origin}"
    if not isinstance(entry, dict) or entry.get("model") not in _REQUIRED:
        raise OperationError(
            f"{where} needs a 'model' of {' or '.join(map(repr, _REQUIRED))}", ("material",)
        )
    source = entry.get("source")
    if not isinstance(source, str) or not source.strip():
        raise OperationError(f"{where} must cite its 'source'", ("material",))
    for group, keys in _REQUIRED[entry["model"]].items():
        table = entry.get(group)
        if not isinstance(table, dict):
            raise OperationError(f"{where} lacks the {group!r} coefficients", ("material",))
        for key in keys:
            _number(table.get(key), f"{where}: {group}.{key}")
    if entry["model"] == "orthogonal":
        _number(entry.get("shear_stress"), f"{where}: shear_stress")
        for key, count in _ORTHOGONAL_LISTS.items():
            values = entry.get(key)
            if not isinstance(values, list) or len(values) != count:
                raise OperationError(f"{where}: {key} must be {count} numbers", ("material",))
            for v in values:
                _number(v, f"{where}: {key}")
    data = {k: v for k, v in entry.items() if k not in ("model", "source")}
    return Material(name, entry["model"], data, source)


def read(path: str | os.PathLike) -> dict[str, Material]:
    """The materials of one library file; raises `OperationError` on any defect."""
    origin = os.fspath(path)
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise OperationError(
            f"cannot read materials file {origin!r}: {exc}", ("material",)
        ) from None
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        raise OperationError(
            f"{origin!r} is not a materials file (schema {SCHEMA!r} expected)", ("material",)
        )
    entries = doc.get("materials")
    if not isinstance(entries, dict) or not entries:
        raise OperationError(f"{origin!r} has no 'materials' object", ("material",))
    return {name: _material(name, entry, origin) for name, entry in entries.items()}


_LIBRARY: dict[str, Material] = read(BUILT_IN)


def add_file(path: str | os.PathLike) -> tuple[str, ...]:
    """Add (or replace) the materials of a user's file; returns their names."""
    added = read(path)
    _LIBRARY.update(added)
    return tuple(added)


def names() -> tuple[str, ...]:
    """Names of the materials in the library, built-in first."""
    return tuple(_LIBRARY)


def get(name: str) -> Material:
    """The material called ``name``; raises `OperationError` naming the field ``material``."""
    try:
        return _LIBRARY[name]
    except (KeyError, TypeError):
        raise OperationError(
            f"material {name!r} is unknown; choose one of {', '.join(_LIBRARY)} "
            "or add a materials file",
            ("material",),
        ) from None
