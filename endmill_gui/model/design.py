"""`ToolDesign`: the immutable, validated parameter set of one end mill.

Every field is flat (mm and degrees) and carries metadata (label, thesis symbol, unit, range,
slider step, group, tooltip) from which the GUI builds its parameter panel. Optional flute
control-point fields are ``None`` when the documented automatic rule places them
(see `endmill_gui.model.flute`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from .errors import DesignError, format_number, format_range
from .files import atomic_write_text

SCHEMA = "endmill-studio/design"
SCHEMA_VERSION = 1

GROUPS = (
    "Envelope",
    "Helix & edges",
    "Flute profile",
    "Flute control points & weights",
    "Neck & shank",
    "Spline conversion",
)


@dataclass(frozen=True)
class FieldInfo:
    """What the GUI and the documentation need to know about one design field.

    Attributes
    ----------
    label : str
        Short human name.
    symbol : str
        Thesis symbol (Du, 2011), empty when the thesis has none.
    unit : str
        ``"mm"``, ``"deg"`` or ``""``.
    minimum, maximum : float
        Valid range (inclusive) for numeric fields.
    step : float
        Slider step.
    group : str
        Panel group, one of `GROUPS`.
    tooltip : str
        Meaning of the field.
    choices : tuple of str
        Allowed values of a text field; empty for numeric fields.
    auto : bool
        ``True`` when ``None`` is allowed and means "placed by the automatic rule".
    integer : bool
        ``True`` for whole-number fields.
    """

    label: str
    symbol: str
    unit: str
    minimum: float
    maximum: float
    step: float
    group: str
    tooltip: str
    choices: tuple[str, ...] = ()
    auto: bool = False
    integer: bool = False

    @property
    def numeric(self) -> bool:
        """Whether the field holds a number (not a choice)."""
        return not self.choices

    @property
    def decimals(self) -> int:
        """Decimals a spin box needs to show one slider step."""
        if self.integer:
            return 0
        return max(0, -math.floor(math.log10(self.step))) + 1


def _num(default, label, symbol, unit, lo, hi, step, group, tooltip, *, auto=False, integer=False):
    info = FieldInfo(label, symbol, unit, lo, hi, step, group, tooltip, auto=auto, integer=integer)
    return dataclasses.field(default=default, metadata={"info": info})


def _choice(default, label, choices, group, tooltip):
    info = FieldInfo(label, "", "", math.nan, math.nan, 1.0, group, tooltip, choices=choices)
    return dataclasses.field(default=default, metadata={"info": info})


_ENV, _HELIX, _PROFILE, _CTRL, _NECK, _SPLINE = GROUPS


def _control_distance(k: int, where: str):
    return _num(
        None, f"P{k} distance", f"P{k}", "mm", 0.0, 50.0, 0.05, _CTRL,
        f"Distance of flute control point P{k} from {where} along its constraint line "
        "(thesis eq. 3.8-3.13). Empty = automatic rule.",
        auto=True,
    )  # fmt: skip


def _free_point(k: int, coordinate: str):
    if coordinate == "radius":
        return _num(
            None, f"P{k} radius", f"P{k}", "mm", 0.0, 100.0, 0.05, _CTRL,
            f"Distance of the free flute control point P{k} from the tool axis, at the "
            "reference radius R_K (thesis eq. 3.9-3.10). Empty = automatic rule.",
            auto=True,
        )  # fmt: skip
    return _num(
        None, f"P{k} angle", f"P{k}", "deg", -180.0, 180.0, 0.1, _CTRL,
        f"Polar angle of the free flute control point P{k}, measured like the core contact "
        "angle from tooth tip A (thesis eq. 3.9-3.10). Empty = automatic rule.",
        auto=True,
    )  # fmt: skip


def _weight(k: int):
    return _num(
        1.0, f"Weight w{k}", f"w{k}", "", 0.05, 20.0, 0.05, _CTRL,
        f"NURBS weight of control point P{k} (thesis eq. 3.14); 1 = polynomial, larger pulls "
        "the flute toward the point.",
    )  # fmt: skip


@dataclass(frozen=True)
class ToolDesign:
    """One solid carbide end mill, fully described (thesis ch. 2-4).

    All lengths are in mm, all angles in degrees. The default is a 4-flute Ø12 mm corner-radius
    end mill. Construction validates every field and the buildability of the flute profile;
    an invalid design raises `DesignError` naming the fields to change.
    """

    # --- envelope (thesis ch. 2.2) ---------------------------------------------------------
    fillet_center_radius: float = _num(
        5.5, "Fillet centre radius", "Rs", "mm", 0.0, 50.0, 0.05, _ENV,
        "Radial distance from the tool axis to the centre of the corner fillet. "
        "0 makes a ball end (with the corner radius as ball radius).",
    )  # fmt: skip
    corner_radius: float = _num(
        0.5, "Corner radius", "R", "mm", 0.0, 25.0, 0.05, _ENV,
        "Radius of the corner fillet (torus). 0 makes a flat end.",
    )  # fmt: skip
    flute_length: float = _num(
        26.0, "Flute length", "L", "mm", 0.5, 200.0, 0.5, _ENV,
        "L of the envelope (thesis eq. 2.1-2.2): the flutes run from the tip, z = -R, to "
        "z = L - Ls, so the fluted part is L + R - Ls long (L + R on a cylinder).",
    )  # fmt: skip
    taper_angle: float = _num(
        0.0, "Taper angle", "α", "deg", 0.0, 30.0, 0.1, _ENV,
        "Cone half-angle of a tapered tool; 0 = cylindrical.",
    )  # fmt: skip
    # --- helix and cutting edges (thesis ch. 2.3-2.4) ---------------------------------------
    helix_angle: float = _num(
        35.0, "Helix angle", "θ", "deg", 0.0, 60.0, 0.5, _HELIX,
        "Angle between the cutting edge and the meridian of the envelope (thesis ch. 2.3). "
        "With the constant-lead law it sets the lead, 2π·R_K / tanθ: the helix angle of a "
        "cylinder of radius R_K with that lead.",
    )  # fmt: skip
    flutes: int = _num(
        4, "Flutes", "n", "", 2, 12, 1, _HELIX,
        "Number of teeth (and flutes).", integer=True,
    )  # fmt: skip
    hand: str = _choice(
        "right", "Hand", ("right", "left"), _HELIX,
        "Helix hand; the cut hand follows it (right-hand helix, right-hand cut).",
    )  # fmt: skip
    edge_law: str = _choice(
        "constant-helix", "Edge law", ("constant-helix", "constant-lead"), _HELIX,
        "constant-helix: the same helix angle everywhere on the envelope (thesis eq. 2.13, "
        "2.23). constant-lead: the lag angle grows linearly with z (Engin & Altintas); a ball "
        "end needs it, because the constant-helix lag angle is infinite at a ball tip.",
    )  # fmt: skip
    # --- flute profile at the reference radius R_K (thesis ch. 3.3) ------------------------
    core_radius: float = _num(
        3.6, "Core radius", "r0", "mm", 0.05, 100.0, 0.05, _PROFILE,
        "Radius of the core circle that the flute touches at C, at the reference radius R_K.",
    )  # fmt: skip
    core_contact_angle: float = _num(
        12.0, "Core contact angle", "α0", "deg", -30.0, 170.0, 0.5, _PROFILE,
        "Polar angle of C, where the flute touches the core, measured from tooth tip A "
        "toward the next tooth (thesis eq. 3.7).",
    )  # fmt: skip
    rake_angle: float = _num(
        8.0, "Rake angle", "α1", "deg", -20.0, 30.0, 0.5, _PROFILE,
        "Radial rake angle of the rake face AB (thesis eq. 3.6).",
    )  # fmt: skip
    relief_angle: float = _num(
        10.0, "Relief angle", "α2", "deg", 0.0, 45.0, 0.5, _PROFILE,
        "Primary relief angle of the land EF behind the next tooth tip F (thesis eq. 3.2).",
    )  # fmt: skip
    clearance_angle: float = _num(
        25.0, "Clearance angle", "α3", "deg", 0.0, 80.0, 0.5, _PROFILE,
        "Secondary clearance angle of DE (thesis eq. 3.4).",
    )  # fmt: skip
    rake_length: float = _num(
        1.0, "Rake face length", "l_AB", "mm", 0.01, 50.0, 0.05, _PROFILE,
        "Length of the straight rake face AB.",
    )  # fmt: skip
    clearance_length: float = _num(
        1.2, "Clearance length", "l_ED", "mm", 0.0, 50.0, 0.05, _PROFILE,
        "Length of the secondary clearance DE.",
    )  # fmt: skip
    land_length: float = _num(
        0.5, "Land length", "l_EF", "mm", 0.0, 50.0, 0.05, _PROFILE,
        "Length of the primary relief land EF.",
    )  # fmt: skip
    # --- flute NURBS control points and weights (thesis eq. 3.8-3.14) -----------------------
    p1_distance: float | None = _control_distance(1, "D, beyond D on the line ED")
    p2_radius: float | None = _free_point(2, "radius")
    p2_angle: float | None = _free_point(2, "angle")
    p3_radius: float | None = _free_point(3, "radius")
    p3_angle: float | None = _free_point(3, "angle")
    p4_distance: float | None = _control_distance(4, "C, toward D on the core tangent at C")
    p5_distance: float | None = _control_distance(5, "C, toward B on the core tangent at C")
    p6_distance: float | None = _control_distance(6, "B, beyond B on the line AB")
    w1: float = _weight(1)
    w2: float = _weight(2)
    w3: float = _weight(3)
    w4: float = _weight(4)
    w5: float = _weight(5)
    w6: float = _weight(6)
    # --- neck (flute run-out) and shank (thesis ch. 4.5) -----------------------------------
    neck_runout_length: float = _num(
        6.0, "Run-out length", "", "mm", 0.1, 200.0, 0.1, _NECK,
        "Axial length over which the grinding wheel lifts out of the flute above the fluted "
        "part; the flute depth falls to zero along the wheel's arc. The wheel radius follows.",
    )  # fmt: skip
    shank_radius: float = _num(
        6.0, "Shank radius", "", "mm", 0.1, 100.0, 0.05, _NECK,
        "Radius of the cylindrical shank the neck runs into.",
    )  # fmt: skip
    shank_length: float = _num(
        45.0, "Shank length", "", "mm", 0.5, 400.0, 0.5, _NECK,
        "Axial length of the cylindrical shank.",
    )  # fmt: skip
    # --- cutting-edge B-spline conversion (thesis ch. 2.5) ---------------------------------
    spline_method: str = _choice(
        "lsq", "Fit method", ("lsq", "taylor", "interpolate"), _SPLINE,
        "lsq: least-squares B-spline with optimised knots (fewest control points). "
        "taylor: the thesis's piecewise Taylor series (ch. 2.5). interpolate: the "
        "conventional interpolation of sampled edge points.",
    )  # fmt: skip
    spline_tolerance: float = _num(
        0.01, "Fit tolerance", "ε", "mm", 1e-5, 2.0, 0.001, _SPLINE,
        "Largest allowed distance between the B-spline and the exact cutting edge.",
    )  # fmt: skip
    taylor_order: int = _num(
        5, "Taylor order", "k", "", 2, 9, 1, _SPLINE,
        "Order of the Taylor series of the thesis's conversion method.", integer=True,
    )  # fmt: skip

    _presets: ClassVar[dict[str, dict[str, Any]]] = {}

    # --------------------------------------------------------------------------------------
    def __post_init__(self):
        for f in dataclasses.fields(self):
            info = f.metadata["info"]
            _check_field(f.name, getattr(self, f.name), info)
            value = getattr(self, f.name)
            if info.integer:  # 4.0 from a file or a spin box is the whole number 4
                object.__setattr__(self, f.name, int(value))
            elif info.numeric and value is not None and type(value) not in (int, float):
                object.__setattr__(self, f.name, float(value))  # e.g. numpy scalars
        _check_combination(self)
        # The flute profile is the last, geometric check; imported here because the flute
        # module itself works on designs.
        from .flute import check_profile

        check_profile(self)

    # --- derived sizes (thesis ch. 2.2) ----------------------------------------------------
    @property
    def taper_rad(self) -> float:
        """Taper angle α in radians."""
        return math.radians(self.taper_angle)

    @property
    def helix_rad(self) -> float:
        """Helix angle θ in radians."""
        return math.radians(self.helix_angle)

    @property
    def reference_radius(self) -> float:
        """R_K = Rs + R·cos α (mm), the nominal tool radius at the torus/cone tangency."""
        return self.fillet_center_radius + self.corner_radius * math.cos(self.taper_rad)

    @property
    def tangency_offset(self) -> float:
        """Ls = R·sin α (mm): the torus/cone tangency is at z = -Ls."""
        return self.corner_radius * math.sin(self.taper_rad)

    @property
    def flute_end(self) -> float:
        """z at the end of the fluted part, L - Ls (mm)."""
        return self.flute_length - self.tangency_offset

    @property
    def top_radius(self) -> float:
        """R_L = R_K + L·tan α (mm), the envelope radius at the end of the flutes (eq. 2.2)."""
        return self.reference_radius + self.flute_length * math.tan(self.taper_rad)

    @property
    def diameter(self) -> float:
        """Nominal diameter D = 2·R_K (mm)."""
        return 2.0 * self.reference_radius

    @property
    def core_ratio(self) -> float:
        """Core diameter over tool diameter at the reference section, r0 / R_K."""
        return self.core_radius / self.reference_radius

    @property
    def flute_depth(self) -> float:
        """Flute depth d0 = (R_L / R_K)·(R_K - r0) (mm) at the end of the flutes."""
        return self.top_radius / self.reference_radius * (self.reference_radius - self.core_radius)

    @property
    def neck_end(self) -> float:
        """z where the run-out ends and the shank begins (mm)."""
        return self.flute_end + self.neck_runout_length

    @property
    def shank_end(self) -> float:
        """z of the shank's end face (mm)."""
        return self.neck_end + self.shank_length

    @property
    def tip_z(self) -> float:
        """z of the lowest point of the tool, -R (mm)."""
        return -self.corner_radius

    @property
    def is_ball(self) -> bool:
        """Whether the tip is a ball (Rs = 0)."""
        return self.fillet_center_radius == 0.0

    # --- copies, metadata ------------------------------------------------------------------
    def with_changes(self, **changes: Any) -> ToolDesign:
        """Return a validated copy with some fields changed; raises `DesignError`."""
        unknown = sorted(set(changes) - set(self.field_names()))
        if unknown:
            raise DesignError(f"unknown design field(s): {', '.join(unknown)}", unknown)
        return dataclasses.replace(self, **changes)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """Names of all design fields, in panel order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def field_info(cls, name: str) -> FieldInfo:
        """Metadata of one field."""
        for f in dataclasses.fields(cls):
            if f.name == name:
                return f.metadata["info"]
        raise KeyError(name)

    @classmethod
    def numeric_field_names(cls) -> tuple[str, ...]:
        """Names of the numeric fields (those one can sweep)."""
        return tuple(n for n in cls.field_names() if cls.field_info(n).numeric)

    @classmethod
    def fields_in_group(cls, group: str) -> tuple[str, ...]:
        """Names of the fields of one panel group, in order."""
        return tuple(n for n in cls.field_names() if cls.field_info(n).group == group)

    # --- presets ---------------------------------------------------------------------------
    @classmethod
    def preset(cls, name: str) -> ToolDesign:
        """The named preset; see `preset_names`."""
        from .presets import PRESETS

        try:
            return cls(**PRESETS[name])
        except KeyError:
            raise DesignError(
                f"unknown preset {name!r}; choose one of {', '.join(PRESETS)}", ()
            ) from None

    @classmethod
    def preset_names(cls) -> tuple[str, ...]:
        """Names of all presets."""
        from .presets import PRESETS

        return tuple(PRESETS)

    # --- serialisation ---------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """All fields as plain JSON-compatible values."""
        return {name: getattr(self, name) for name in self.field_names()}

    @classmethod
    def from_dict(cls, obj: Any) -> ToolDesign:
        """Build a design from `to_dict` output; every field must be present and typed."""
        if not isinstance(obj, dict):
            raise DesignError(f"a design must be a JSON object, got {type(obj).__name__}")
        names = cls.field_names()
        missing = [n for n in names if n not in obj]
        if missing:
            raise DesignError(f"design file lacks field(s): {', '.join(missing)}", missing)
        unknown = sorted(set(obj) - set(names))
        if unknown:
            raise DesignError(f"design file has unknown field(s): {', '.join(unknown)}", unknown)
        return cls(**{n: obj[n] for n in names})

    def to_json_text(self) -> str:
        """The design as a versioned JSON document."""
        doc = {"schema": SCHEMA, "version": SCHEMA_VERSION, "design": self.to_dict()}
        return json.dumps(doc, indent=2) + "\n"

    @classmethod
    def from_json_text(cls, text: str) -> ToolDesign:
        """Parse `to_json_text` output; raises `DesignError` on any defect.

        A leading UTF-8 byte-order mark is accepted; a document nested too deeply for the
        parser (e.g. ``[`` × 100000) or an integer too long to read is refused like any
        other damaged file.
        """
        try:
            doc = json.loads(text.removeprefix("\ufeff"))
        except RecursionError:
            raise DesignError("not a valid JSON design file: nested too deeply") from None
        except ValueError as exc:  # JSONDecodeError, or an integer of over 4300 digits
            raise DesignError(f"not a valid JSON design file: {exc}") from None
        if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
            raise DesignError(f"not an EndMill Studio design file (schema {SCHEMA!r} expected)")
        if doc.get("version") != SCHEMA_VERSION:
            raise DesignError(
                f"design file version {doc.get('version')!r} is not supported "
                f"(this program reads version {SCHEMA_VERSION})"
            )
        return cls.from_dict(doc.get("design"))

    def to_json(self, path: str | os.PathLike) -> Path:
        """Write the design to ``path`` atomically."""
        return atomic_write_text(path, self.to_json_text())

    @classmethod
    def from_json(cls, path: str | os.PathLike) -> ToolDesign:
        """Read a design file; a missing, unreadable or damaged file raises `DesignError`."""
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise DesignError(f"cannot read design file {os.fspath(path)!r}: {exc}") from None
        return cls.from_json_text(text)


# --- validation ----------------------------------------------------------------------------
def _describe(name: str, info: FieldInfo) -> str:
    return f"{name} ({info.symbol})" if info.symbol else name


def _check_field(name: str, value: Any, info: FieldInfo) -> None:
    """Type and range of one field; raises `DesignError` naming it."""
    what = _describe(name, info)
    if info.choices:
        if value not in info.choices:
            raise DesignError(
                f"{what} must be one of {', '.join(map(repr, info.choices))}, got {value!r}",
                (name,),
            )
        return
    if value is None and info.auto:
        return
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise DesignError(f"{what} must be a number, got {value!r}", (name,))
    if not isinstance(value, numbers.Integral) and not math.isfinite(value):
        raise DesignError(f"{what} must be a finite number, got {value!r}", (name,))
    if info.integer and value != int(value):
        raise DesignError(f"{what} must be a whole number, got {value!r}", (name,))
    if not info.minimum <= value <= info.maximum:  # exact for any int, too large for a float
        unit = f" {info.unit}" if info.unit else ""
        raise DesignError(
            f"{what} = {format_number(value)}{unit} is outside its range "
            f"{format_range(info.minimum, info.maximum, info.unit)}",
            (name,),
        )


def _check_combination(d: ToolDesign) -> None:
    """Cross-field rules of the envelope and the edge law (thesis ch. 2.2)."""
    if d.fillet_center_radius == 0.0 and d.corner_radius == 0.0:
        raise DesignError(
            "fillet_center_radius (Rs) and corner_radius (R) are both 0: the tool has no "
            "radius; make either positive",
            ("fillet_center_radius", "corner_radius"),
        )
    if d.corner_radius > d.flute_length:
        raise DesignError(
            f"corner_radius (R) = {d.corner_radius:g} mm is larger than flute_length (L) = "
            f"{d.flute_length:g} mm; make the corner radius at most the flute length",
            ("corner_radius", "flute_length"),
        )
    if d.is_ball and d.edge_law == "constant-helix" and d.helix_angle > 0.0:
        raise DesignError(
            "edge_law: with a ball end (fillet_center_radius Rs = 0) the constant-helix lag "
            "angle is infinite at the tip; choose edge_law 'constant-lead' or make "
            "fillet_center_radius positive",
            ("edge_law", "fillet_center_radius"),
        )
    if d.core_radius >= d.reference_radius:
        raise DesignError(
            f"core_radius (r0) = {d.core_radius:g} mm must be smaller than the tool radius "
            f"R_K = {d.reference_radius:g} mm",
            ("core_radius",),
        )
    if d.neck_runout_length < d.flute_depth:
        raise DesignError(
            f"neck_runout_length = {d.neck_runout_length:g} mm is shorter than the flute depth "
            f"at the end of the flutes ({d.flute_depth:.3f} mm): a grinding wheel cannot lift "
            "out of the flute along its arc that quickly; make the run-out at least that long "
            "or the core radius larger",
            ("neck_runout_length", "core_radius"),
        )
