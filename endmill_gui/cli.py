"""``endmill``: headless report, exports and screenshots of a design.

Examples::

    endmill report design.json --json
    endmill export --preset ball --mesh ball.stl --edges edges.json --inertia along_z.csv
    endmill screenshot design.json tool.png --view tip --size 800x600
    endmill cut design.json --material Ti-6Al-4V --rpm 1273 --fz 0.039 --ae 2 --ap 1 --json
    endmill cut --operation thesis-ch5 --csv forces.csv
    endmill export design.json --step tool.step --fctb tool.fctb --tolerance 0.002
    endmill report --preset ball --iso13399

Bad input (unreadable or damaged file, invalid field) prints one line on stderr and exits
with status 2; no output file is left behind.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from . import cad  # its constants only: OCP is imported with its modules
from .mechanics import CutAnalysis, Operation, analyse, materials, study
from .mechanics.document import Document
from .mechanics.forces import range_warnings
from .mechanics.operation import PRESETS as OPERATION_PRESETS
from .mechanics.operation import cutting_speed, preset_design
from .mechanics.tables import write_forces
from .model import inertia
from .model.design.tool import FieldInfo, ToolDesign
from .model.edges import curves as edges
from .model.edges import spline as edge_spline
from .model.end import ball as ball_end
from .model.end import edge_spline as end_edge_spline
from .model.end import geometry as end_geometry
from .model.end import sizes as end_sizes
from .model.errors import DesignError
from .model.export import tool_library
from .model.export.tables import check_writable, design_name, write_inertia, write_versus
from .model.mesh import body as solid
from .model.mesh import ground as end_mesh

EXIT_BAD_INPUT = 2
VERSUS_FLUTES = range(2, 9)


def _load_document(args: argparse.Namespace) -> Document:
    """The design file (design + cutting conditions) or the preset with default conditions."""
    if args.preset is not None:
        if args.design is not None:
            raise DesignError("give either a design file or --preset, not both")
        return Document(ToolDesign.preset(args.preset))
    if args.design is None:
        raise DesignError("a design file or --preset NAME is required")
    return Document.load(args.design)


def _load(args: argparse.Namespace) -> ToolDesign:
    return _load_document(args).design


def report_data(d: ToolDesign) -> dict:
    """Everything `report` prints, as plain JSON values (mm, mm², mm⁴, rad, deg)."""
    summary = inertia.summary(d)
    ref = summary.reference
    props = {n: float(getattr(ref, n)) for n in ("area", "ix", "iy", "ixy", "i1", "i2", "angle")}
    versus = {}
    for point in inertia.versus(d, "flutes", VERSUS_FLUTES):
        versus[str(point.value)] = (
            {"i1": point.properties.i1, "i2": point.properties.i2, "area": point.properties.area}
            if point.valid
            else {"error": point.error}
        )
    fit = edge_spline.fit(d, d.spline_tolerance, d.spline_method)
    body = end_mesh.tool_mesh(d, "full")
    lag_end = float(edges.lag_angle(d, d.flute_end))
    return {
        "sizes": {
            "reference_radius": d.reference_radius,
            "diameter": d.diameter,
            "top_radius": d.top_radius,
            "tangency_offset": d.tangency_offset,
            "flute_end": d.flute_end,
            "neck_end": d.neck_end,
            "overall_length": d.shank_end - d.tip_z,
            "core_ratio": d.core_ratio,
        },
        "lag_angle_at_flute_end": {"rad": lag_end, "deg": math.degrees(lag_end)},
        "reference_section": props,
        "inertia_along_z": {
            "i2_min": summary.i2_min,
            "z_weakest": summary.z_weakest,
            "i2_max": summary.i2_max,
            "shank": summary.shank,
        },
        "versus_flutes": versus,
        "edge_spline": {
            "method": fit.method,
            "tolerance": fit.tolerance,
            "degree": fit.degree,
            "n_control_points": fit.n_control_points,
            "max_error": fit.max_error,
        },
        "end_geometry": _end_report(d),
        "mesh": {
            "points": len(body.points),
            "triangles": len(body.triangles),
            "volume": body.volume,
        },
        "iso13399": {p.symbol: p.value for p in tool_library.iso13399(d)},
    }


def _end_report(d) -> dict:
    """The end teeth and gash of the report (`end.geometry`), in mm and degrees."""
    if not end_geometry.has_end(d):  # the corner is the end (`end.ball`)
        return {
            "end_teeth": "none (the corner is the end: a ground centre and flank)",
            "centre_radius": ball_end.centre_radius(d),
            "chisel_z": ball_end.centre_z(d),
            "web_thickness": ball_end.web_thickness(d),
            "flank_pieces_per_tooth": ball_end.flank_pieces(d),
            "tip_zone_top": end_geometry.zone_top(d),
        }
    e = end_sizes.sizes(d)
    splines = end_edge_spline.fit(d, d.spline_tolerance)
    return {
        "centre_cutting_teeth": int(end_geometry.centre_cutting(d).sum()),
        "dish_angle_deg": d.dish_angle,
        "end_land_width": e.land,
        "centre_gap_radius": e.gap,
        "gash_depth": e.gash_depth,
        **({"long_gash_depth": e.long_gash_depth} if d.centre_teeth > 0 else {}),
        "tip_zone_top": end_geometry.zone_top(d),
        "end_edge_control_points": [f.n_control_points for f in splines],
        "end_edge_max_error": max(f.max_error for f in splines),
    }


# Units of the report's values, by key (the JSON report carries the same keys, in these units).
REPORT_UNITS = {
    **dict.fromkeys(
        ("reference_radius", "diameter", "top_radius", "tangency_offset", "flute_end",
         "neck_end", "overall_length", "z_weakest", "tolerance", "max_error",
         "end_land_width", "centre_gap_radius", "gash_depth", "long_gash_depth", "tip_zone_top",
         "end_edge_max_error"),
        "mm",
    ),
    **dict.fromkeys(("ix", "iy", "ixy", "i1", "i2", "i2_min", "i2_max", "shank"), "mm⁴"),
    "area": "mm²",
    "volume": "mm³",
    "rad": "rad",
    "deg": "°",
    "dish_angle_deg": "°",
    "angle": "rad",
    **{s: "°" if unit == "deg" else unit for s, (_, unit) in tool_library.ISO_SYMBOLS.items()},
}  # fmt: skip


def _with_unit(key: str, value: object) -> str:
    if value is None:
        return "unknown"
    text = f"{value:.6g}" if isinstance(value, float) else str(value)
    unit = REPORT_UNITS.get(key)
    return f"{text} {unit}" if unit else text


def _print_report(data: dict) -> None:
    for group, values in data.items():
        print(group.replace("_", " "))
        for key, value in values.items():
            if isinstance(value, dict):
                text = ", ".join(f"{k} {_with_unit(k, v)}" for k, v in value.items())
            else:
                text = _with_unit(key, value)
            print(f"  {key.replace('_', ' ')}: {text}")


def _report(args: argparse.Namespace) -> None:
    if args.iso13399:
        _report_iso13399(_load(args), args.json)
        return
    data = report_data(_load(args))
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        _print_report(data)


def _report_iso13399(d: ToolDesign, as_json: bool) -> None:
    """The ISO 13399 tool-library properties: symbol, value and meaning."""
    properties = tool_library.iso13399(d)
    if as_json:
        print(json.dumps(tool_library.iso13399_dict(d), indent=2))
        return
    for p in properties:
        print(f"  {p.symbol:<5} {_with_unit(p.symbol, p.value):<14} {p.meaning}")


def _export(args: argparse.Namespace) -> None:
    d = _load(args)
    outputs = [args.mesh, args.edges, args.inertia, args.versus, args.design_out]
    if not any([*outputs, args.step, args.iges, args.fctb]):
        raise DesignError(
            "nothing to export; give --mesh, --edges, --inertia, --versus, --design, "
            "--step, --iges or --fctb"
        )
    # every argument and output is checked before the first (slow) build
    versus_values = _versus_values(d, args.field, args.values) if args.versus else None
    if args.fctb and Path(args.fctb).suffix.lower() != ".fctb":
        raise DesignError(f"a FreeCAD tool bit must end in .fctb, got {args.fctb!r}", ())
    if args.mesh:
        _render_export().check_mesh_suffix(args.mesh)
    if args.step or args.iges:
        from .cad import exchange  # OpenCascade only when needed

        exchange.check_suffixes(step=args.step, iges=args.iges)
    for path in [*outputs, args.step, args.iges, args.fctb]:
        if path:
            check_writable(path)
    name = design_name(args.design, args.preset)
    jobs = [
        (args.mesh, lambda: _render_export().mesh(d, args.mesh, args.quality)),
        (args.edges, lambda: _render_export().edges(d, args.edges)),
        (args.inertia, lambda: write_inertia(d, args.inertia)),
        (args.versus, lambda: write_versus(d, args.versus, args.field, versus_values)),
        (args.design_out, lambda: d.to_json(args.design_out)),
        (args.fctb, lambda: tool_library.write_fctb(d, args.fctb, name)),
    ]
    if args.step or args.iges:
        from .cad import body

        cad_solid = body.tool_solid(d, args.tolerance, end_cuts=not args.unground)
        jobs += [
            (args.step, lambda: exchange.write_step(cad_solid, args.step, name)),
            (args.iges, lambda: exchange.write_iges(cad_solid, args.iges, name)),
        ]
    _write_all([(path, write) for path, write in jobs if path])


def _render_export():
    from .render import export  # PyVista only when needed

    return export


def _write_all(jobs: list[tuple[str, Callable[[], object]]]) -> None:
    """Run the writers in turn; if one fails, remove the files the earlier ones created."""
    created = []
    try:
        for path, write in jobs:
            existed = os.path.lexists(path)
            write()
            if not existed:
                created.append(path)
    except BaseException:
        for path in created:
            Path(path).unlink(missing_ok=True)
        raise


def _versus_values(d: ToolDesign, field: str, text: str | None) -> list[float]:
    """The values of ``--versus``: ``--values`` parsed, or a default range for ``field``."""
    if field not in ToolDesign.numeric_field_names():
        raise DesignError(f"--field {field!r} is not a numeric design field", ())
    if text:
        try:
            return [float(v) for v in text.split(",")]
        except ValueError:
            raise DesignError(
                f"--values must be comma-separated numbers, got {text!r}", (field,)
            ) from None
    if field == "flutes":
        return list(VERSUS_FLUTES)
    return _around(getattr(d, field), ToolDesign.field_info(field))


def _around(value, info: FieldInfo) -> list[float]:
    """Nine values from half to one and a half times ``value`` (1 for ``None`` or 0).

    Clipped to the field's range; whole numbers (without repeats) for an integer field.
    """
    base = float(value or 1.0)
    values = np.clip(np.linspace(0.5 * base, 1.5 * base, 9), info.minimum, info.maximum)
    if info.integer:
        values = np.unique(np.round(values))
    return [float(v) for v in values]


def _tolerance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"tolerance must be a number, got {text!r}") from None
    lo, hi = cad.TOLERANCE_RANGE
    if not lo <= value <= hi:
        raise argparse.ArgumentTypeError(f"tolerance {text} must be {lo:g} .. {hi:g} mm")
    return value


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1200x900, got {text!r}") from None
    if not (16 <= w <= 8192 and 16 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"size {text!r} must be 16..8192 pixels each way")
    return w, h


def _view(text: str) -> str:
    """A camera preset of `render.scene.VIEWS` (imported only when ``--view`` is given)."""
    from .render.scene import VIEWS

    if text not in VIEWS:
        raise argparse.ArgumentTypeError(f"view {text!r} is unknown; one of {', '.join(VIEWS)}")
    return text


def _scale(text: str) -> int:
    try:
        scale = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"scale must be a whole number, got {text!r}") from None
    if not 1 <= scale <= 8:
        raise argparse.ArgumentTypeError(f"scale {scale} must be 1..8")
    return scale


def _screenshot(args: argparse.Namespace) -> None:
    d = _load(args)
    if Path(args.output).suffix.lower() != ".png":
        raise DesignError(f"the screenshot must be a .png file, got {args.output!r}", ())
    check_writable(args.output)
    from .render.screenshot import screenshot

    screenshot(
        d, args.output, args.view, args.size, args.transparent, args.scale,
        parallel=not args.perspective, axes=args.axes,
    )  # fmt: skip


# ``endmill cut`` options and the `Operation` fields they set
CUT_OPTIONS = {
    "material": "material",
    "rpm": "rpm",
    "fz": "feed_per_tooth",
    "ae": "radial_depth",
    "ap": "axial_depth",
    "stickout": "stickout",
    "mode": "mode",
    "young": "young_modulus",
}


def _cut_document(args: argparse.Namespace) -> Document:
    """Design and operation of ``endmill cut``: file or preset, then the options' changes."""
    for path in args.materials or ():
        materials.add_file(path)
    if args.operation is not None and args.design is None and args.preset is None:
        doc = Document(preset_design(args.operation), Operation.preset(args.operation))
    else:
        doc = _load_document(args)
        if args.operation is not None:
            doc = Document(doc.design, Operation.preset(args.operation))
    changes = {
        field: getattr(args, option)
        for option, field in CUT_OPTIONS.items()
        if getattr(args, option) is not None
    }
    return Document(doc.design, doc.operation.with_changes(**changes))


def cut_data(doc: Document, torsion: bool = True) -> tuple[dict, CutAnalysis]:
    """What `cut` prints as plain JSON values, and the analysis they come from.

    The values are the Cutting dock's key numbers.
    """
    result = analyse(doc.design, doc.operation, torsion=torsion)
    data = {
        "operation": doc.operation.to_dict(),
        "cutting_speed_m_per_min": cutting_speed(doc.design, doc.operation),
        "warnings": list(range_warnings(doc.design, doc.operation)),
        "results": result.summary(),
    }
    return data, result


def _cut(args: argparse.Namespace) -> None:
    doc = _cut_document(args)
    if args.csv:
        check_writable(args.csv)
    values = _versus_values(doc.design, args.versus, args.values) if args.versus else None
    data, result = cut_data(doc, torsion=not args.no_torsion)
    if values is not None:
        data["versus"] = {
            "field": args.versus,
            "points": [
                {"value": p.value, "peak_force_N": p.peak_force,
                 "max_tip_deflection_mm": p.max_tip_deflection, "error": p.error}
                for p in study.versus(doc.design, doc.operation, args.versus, values)
            ],
            "note": study.note(doc.operation, args.versus),
        }  # fmt: skip
    if args.csv:
        write_forces(args.csv, result.forces)
    for warning in data["warnings"]:
        print(f"endmill: warning: {warning}", file=sys.stderr)
    if args.json:
        print(json.dumps(data, indent=2))
        return
    print("operation")
    for key, value in data["operation"].items():
        unit = Operation.field_info(key).unit
        print(f"  {key.replace('_', ' ')}: {value}{' ' + unit if unit else ''}")
        if key == "rpm":
            print(f"  cutting speed: {data['cutting_speed_m_per_min']:.1f} m/min")
    print("results")
    for key, value in data["results"].items():
        if isinstance(value, dict):
            value = ", ".join(f"{k} {v:.6g}" for k, v in value.items())
        elif isinstance(value, float):
            value = f"{value:.6g}"
        print(f"  {key}: {value}")
    if "versus" in data:
        print(f"versus {data['versus']['field']}: value, peak force N, max tip deflection mm")
        if data["versus"]["note"]:
            print(f"  note: {data['versus']['note']}")
        for p in data["versus"]["points"]:
            tail = p["error"] or f"{p['peak_force_N']:.6g}  {p['max_tip_deflection_mm']:.6g}"
            print(f"  {p['value']:g}: {tail}")


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors in one line with exit status 2."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"endmill: error: {message}\n")


def parser() -> argparse.ArgumentParser:
    """The command-line parser."""
    p = _Parser(prog="endmill", description="EndMill Studio, headless.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def design_args(q):
        q.add_argument("design", nargs="?", help="design JSON file (or --preset)")
        q.add_argument("--preset", choices=ToolDesign.preset_names(), help="use a preset")

    r = sub.add_parser("report", help="derived sizes, sections, inertia, edge spline")
    design_args(r)
    r.add_argument("--json", action="store_true", help="machine-readable output")
    r.add_argument(
        "--iso13399", action="store_true",
        help="only the ISO 13399 tool-library properties (symbol, value, meaning)",
    )  # fmt: skip
    r.set_defaults(run=_report)

    e = sub.add_parser("export", help="write meshes, edges, tables or the design")
    design_args(e)
    e.add_argument("--mesh", help="body mesh: .stl .ply .obj .vtp .gltf .glb")
    e.add_argument(
        "--quality", choices=tuple(solid.QUALITIES), default="full",
        help="mesh resolution: coarse (as the viewport draws it, smaller files), preview or full",
    )  # fmt: skip
    e.add_argument("--edges", help="cutting edges: .csv points or .json B-splines")
    e.add_argument("--inertia", help="section properties along z, CSV")
    e.add_argument("--versus", help="reference-section properties versus --field, CSV")
    e.add_argument("--field", default="flutes", help="numeric field for --versus")
    e.add_argument("--values", help="comma-separated values for --versus")
    e.add_argument("--design", dest="design_out", help="the design as JSON")
    e.add_argument("--step", help="B-rep solid as STEP AP214 (.step .stp), named faces")
    e.add_argument("--iges", help="B-rep solid as IGES (.igs .iges)")
    e.add_argument(
        "--tolerance", type=_tolerance, default=cad.DEFAULT_TOLERANCE,
        help="largest distance of the STEP/IGES faces from the model's sections, mm",
    )  # fmt: skip
    e.add_argument(
        "--unground", action="store_true",
        help="STEP/IGES of the swept body with its flat or corner end, no end teeth or gash "
        "(the end is ground by default when the design has end teeth)",
    )  # fmt: skip
    e.add_argument("--fctb", help="FreeCAD CAM tool bit (.fctb)")
    e.set_defaults(run=_export)

    s = sub.add_parser("screenshot", help="off-screen render to PNG")
    s.add_argument("design", nargs="?", help="design JSON file (or --preset)")
    s.add_argument("output", help="PNG file")
    s.add_argument("--preset", choices=ToolDesign.preset_names(), help="use a preset")
    s.add_argument(
        "--view", type=_view, default="iso",
        help="camera preset: iso (tip side, true isometric), front, side, top, tip",
    )  # fmt: skip
    s.add_argument("--perspective", action="store_true", help="perspective, not parallel")
    s.add_argument("--axes", action="store_true", help="x-y-z axis triad in the corner")
    s.add_argument("--size", type=_size, default=(1200, 900), help="WxH pixels")
    s.add_argument("--scale", type=_scale, default=1, help="image scale factor 1..8")
    s.add_argument("--transparent", action="store_true", help="transparent background")
    s.set_defaults(run=_screenshot)

    c = sub.add_parser("cut", help="milling forces, deflection, stress and torsion of a cut")
    design_args(c)
    c.add_argument(
        "--operation",
        choices=tuple(OPERATION_PRESETS),
        help="cutting-conditions preset (with its tool when no design is given)",
    )
    c.add_argument("--material", help="workpiece material, e.g. Ti-6Al-4V, Al7075-T6")
    c.add_argument("--materials", action="append", help="extra materials JSON file")
    c.add_argument("--rpm", type=float, help="spindle speed (rpm)")
    c.add_argument("--fz", type=float, help="feed per tooth (mm)")
    c.add_argument("--ae", type=float, help="radial depth of cut (mm)")
    c.add_argument("--ap", type=float, help="axial depth of cut (mm)")
    c.add_argument("--stickout", type=float, help="tip to holder face (mm)")
    c.add_argument("--mode", choices=("down", "up"), help="down (climb) or up milling")
    c.add_argument("--young", type=float, help="tool Young's modulus (GPa)")
    c.add_argument("--no-torsion", action="store_true", help="skip the FE torsion analysis")
    c.add_argument("--versus", help="numeric design field to sweep: peak force, tip deflection")
    c.add_argument("--values", help="comma-separated values for --versus")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.add_argument("--csv", help="forces per cutter angle, CSV")
    c.set_defaults(run=_cut)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the ``endmill`` command; returns the exit status (2 for bad input)."""
    args = parser().parse_args(argv)
    try:
        args.run(args)
    except DesignError as exc:
        print(f"endmill: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        print(f"endmill: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
