"""Independent probes for the CAD tests: OCC sections, ∫A dz, seeded sweeps of designs."""

from __future__ import annotations

import functools
from unittest import mock

import numpy as np
from helpers import gauss_legendre
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st
from hypothesis.internal.conjecture import providers
from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.BRepAlgoAPI import BRepAlgoAPI_Section
from OCP.GCPnts import GCPnts_AbscissaPoint
from OCP.gp import gp_Dir, gp_Pln, gp_Pnt
from OCP.TopAbs import TopAbs_EDGE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS
from scipy.spatial import cKDTree
from shapely.geometry import Point, Polygon
from strategies import designs, end_designs

from endmill_gui.cad import body, exchange
from endmill_gui.model import DesignError, ToolDesign, inertia
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.end import geometry as end_geometry
from endmill_gui.model.end import sections as end_section
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.model.section import cut as section
from endmill_gui.model.section import flute, neck


def section_curves(shape, z: float, spacing: float = 2e-3) -> list[np.ndarray]:
    """Polylines (N_i, 2), points about ``spacing`` mm apart, of the edges where the plane z
    cuts ``shape``."""
    cut = BRepAlgoAPI_Section(shape, gp_Pln(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), False)
    cut.Approximation(True)
    cut.Build()
    out = []
    explorer = TopExp_Explorer(cut.Shape(), TopAbs_EDGE)
    while explorer.More():
        curve = BRepAdaptor_Curve(TopoDS.Edge(explorer.Current()))
        count = max(2, int(GCPnts_AbscissaPoint.Length_s(curve) / spacing) + 1)
        values = [
            curve.Value(u)
            for u in np.linspace(curve.FirstParameter(), curve.LastParameter(), count)
        ]
        pts = np.array([(p.X(), p.Y(), p.Z()) for p in values])
        assert np.allclose(pts[:, 2], z, atol=1e-7)
        out.append(pts[:, :2])
        explorer.Next()
    return out


def section_points(shape, z: float, spacing: float = 2e-3) -> np.ndarray:
    """All points (N, 2) of `section_curves`."""
    return np.vstack(section_curves(shape, z, spacing))


def distance_to_segments(points: np.ndarray, a: np.ndarray, b: np.ndarray, near: int = 6):
    """Distance (mm) of each point (N, 2) to the nearest of the segments a[i] → b[i].

    Only the segments at the ``near`` nearest segment starts and ends of each point are
    measured (a KD-tree finds them): exact where segments are short next to the curvature.
    """
    ends = np.vstack([a, b])
    _, nearest = cKDTree(ends).query(points, k=min(near, len(ends)))
    index = nearest % len(a)
    sa, sb = a[index], b[index]
    ab = sb - sa
    p = points[:, None, :]
    t = np.clip(((p - sa) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-300), 0.0, 1.0)
    return np.linalg.norm(p - (sa + t[..., None] * ab), axis=-1).min(axis=1)


def distance_to_curves(points: np.ndarray, curves: list[np.ndarray]) -> np.ndarray:
    """Distance (mm) of each point (N, 2) to the polylines of `section_curves`."""
    a = np.vstack([c[:-1] for c in curves])
    b = np.vstack([c[1:] for c in curves])
    return distance_to_segments(points, a, b)


def exact_section(d, z: float, tol: float = 1e-5) -> np.ndarray:
    """The section at ``z`` (M, 2) as the model defines it, without its vertex form.

    In the neck: shapely's union of the fluted section (the reference polygon at ``tol``
    scaled to the outer radius and turned by ψ) with the disk's circle (sag < 1e-6 mm), its
    edges split to 0.01 mm; elsewhere `section.cut.polygon_at`.
    """
    if not d.flute_end < z < d.neck_end:
        return section.polygon_at(d, z, tol)
    outer = float(neck.outer_radius(d, z))
    psi = float(edges.lag_angle(d, z))
    c, s = np.cos(psi), np.sin(psi)
    fluted = flute.reference_polygon(d, tol) @ np.array([[c, s], [-s, c]]) * outer
    fluted = fluted / d.reference_radius
    disk = Point(0.0, 0.0).buffer(float(neck.disk_radius(d, z)) * outer, quad_segs=4096)
    union = Polygon(fluted).union(disk).segmentize(0.01)  # short edges for the KD-tree
    assert union.geom_type == "Polygon"
    assert not union.interiors
    return np.asarray(union.exterior.coords)[:-1]


def fine_ring(ring: np.ndarray, step: float = 0.01) -> np.ndarray:
    """The closed ring (M, 2) with its edges split to ``step`` mm (short edges for a KD-tree)."""
    out = []
    for p, q in zip(ring, np.roll(ring, -1, axis=0), strict=True):
        k = max(1, int(np.ceil(np.linalg.norm(q - p) / step)))
        out.append(p + np.linspace(0.0, 1.0, k, endpoint=False)[:, None] * (q - p))
    return np.vstack(out)


def model_rings(d, z: float, end_cuts: bool = False) -> list[np.ndarray]:
    """The model's section at ``z`` as closed rings (M_i, 2), edges of at most 0.01 mm.

    `exact_section`, or with ``end_cuts`` in the tip zone `end.sections.rings_at` (1e-5 mm
    polygons): the ground end's sections, several rings.
    """
    if end_cuts and end_geometry.cuts(d) and z < end_geometry.zone_top(d):
        return [fine_ring(r) for r in end_section.rings_at(d, z, 1e-5)]
    return [exact_section(d, z)]


def distance_to_rings(points: np.ndarray, rings: list[np.ndarray]) -> np.ndarray:
    """Distance (mm) of each point (N, 2) to the nearest of the closed rings."""
    a = np.vstack(rings)
    return distance_to_segments(points, a, np.vstack([np.roll(r, -1, axis=0) for r in rings]))


def polygon_area(points: np.ndarray) -> float:
    """Shoelace area of a closed polygon (M, 2)."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def tool_solid(d, end_cuts: bool = True) -> body.ToolSolid:
    """`body.tool_solid` at the default tolerance, built once per design for the whole run.

    Every CAD test module asks here, so a preset's solid (seconds to build) is built once;
    a design without cuts has one solid, ground or not.
    """
    return _tool_solid(d, end_cuts and bool(end_geometry.cuts(d)))


@functools.cache
def _tool_solid(d, end_cuts: bool) -> body.ToolSolid:
    return body.tool_solid(d, end_cuts=end_cuts)


@functools.cache
def area_integral(d, z0=None, z1=None, end_cuts: bool = False) -> float:
    """∫A(z) dz (mm³) from the model's section areas (`inertia.along_z`), whole tool default.

    The sections of the swept body unless ``end_cuts`` (the ground end's, `end.sections`).
    Gauss–Legendre (8 nodes) on pieces of at most 0.5 mm between the heights where A(z)
    has kinks: the flute and neck ends and, over the ground tip zone, its top and the cuts'
    corners. It agrees with adaptive quadrature (scipy's ``quad``) within 1.9e-6 of the
    volume for every preset, its ranges in the tests and a seeded sweep of designs.
    """
    z0 = d.tip_z if z0 is None else z0
    z1 = d.shank_end if z1 is None else z1
    breaks = [z0, z1, d.flute_end, d.neck_end]
    cuts = end_geometry.cuts(d) if end_cuts else []
    if cuts:
        breaks.append(end_geometry.zone_top(d))
        breaks.extend(np.concatenate([end_mesh.cut_vertices(c)[:, 2] for c in cuts]))
    z, w = gauss_legendre([b for b in breaks if z0 <= b <= z1])
    return float(w @ inertia.along_z(d, z, end_cuts=end_cuts).area)


def design_sweep(count: int, seed: int):
    """Seeded random valid designs: presets of every end type with their stable fields varied."""
    rng = np.random.default_rng(seed)
    bases = ("default", "flat", "ball", "bull-nose", "tapered-ball", "thesis-table-2.1")
    designs = []
    while len(designs) < count:
        base = ToolDesign.preset(bases[len(designs) % len(bases)])
        changes = {
            "flute_length": float(rng.uniform(0.5, 1.5)) * base.flute_length,
            "helix_angle": float(rng.uniform(10.0, 45.0)),
            "flutes": int(rng.integers(2, 7)),
            "hand": str(rng.choice(["right", "left"])),
            "core_contact_angle": float(rng.uniform(5.0, 20.0)),
            "rake_angle": float(rng.uniform(-5.0, 15.0)),
            "relief_angle": float(rng.uniform(5.0, 15.0)),
            "clearance_angle": float(rng.uniform(20.0, 35.0)),
            "shank_length": float(rng.uniform(5.0, 30.0)),
            "shank_diameter": float(rng.uniform(0.8, 1.1)) * base.diameter,
            # from a wheel meeting the shank at a right angle (l = depth) to a long run-out
            "neck_runout_length": float(rng.choice([1.0, rng.uniform(1.0, 3.0)]))
            * base.flute_depth,
        }
        if base.edge_law == "constant-helix" and rng.random() < 0.3:
            changes["edge_law"] = "constant-lead"
        try:
            designs.append(base.with_changes(**changes))
        except DesignError:
            continue
    return designs


SWEEP_FLUTES = (2, 8)  # the flute counts the STEP sweep draws
SWEEP_VOLUME = 1e-3  # relative: the B-rep's volume against ∫A dz (`test_end_cuts`'s sweep)
ENDED_BASES = ("flat", "default", "bull-nose", "thesis-table-4.3")


@st.composite
def sweep_design(draw) -> ToolDesign:
    """A valid design for the STEP sweep: `strategies.designs` (every field, every end type,
    both hands, tapers, corner radii, either edge law) or `strategies.end_designs` (the end's
    fields over a grinder's ranges), with 2 .. 8 flutes and either hand."""
    d = draw(st.one_of(designs(), end_designs(bases=ENDED_BASES)))
    flutes = draw(st.integers(*SWEEP_FLUTES))
    hand = draw(st.sampled_from(("right", "left")))
    try:
        return d.with_changes(flutes=flutes, hand=hand)
    except DesignError:
        assume(False)
        raise  # unreachable: assume(False) stops the example


def step_sweep(count: int, seed: int) -> list[ToolDesign]:
    """``count`` different valid designs drawn by `sweep_design`, the same for the same seed."""
    drawn: list[ToolDesign] = []

    @hypothesis_seed(seed)
    @settings(
        max_examples=4 * count,  # duplicates are dropped; the draws stop at ``count``
        database=None,
        deadline=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )
    @given(sweep_design())
    def draw(d):
        if len(drawn) < count and d not in drawn:
            drawn.append(d)

    # Hypothesis also draws numbers it finds in the modules loaded so far (its "local
    # constants"): under pytest those are every collected test module, so the same seed would
    # give other designs in `make test` than in `make sweep`. Drawn without them, the designs
    # depend on the seed alone.
    with mock.patch.object(providers, "_get_local_constants", providers.Constants):
        draw()
    if len(drawn) < count:
        raise RuntimeError(f"the sweep drew {len(drawn)} different designs, not {count}")
    return drawn


def design_fields(d: ToolDesign) -> str:
    """The fields of ``d`` that differ from the defaults, ``name=value`` (a failure's report)."""
    default = ToolDesign()
    changed = [
        f"{n}={getattr(d, n)!r}"
        for n in ToolDesign.field_names()
        if getattr(d, n) != getattr(default, n)
    ]
    return "ToolDesign(" + ", ".join(changed) + ")"


def exported_volume_error(d: ToolDesign, folder) -> float:
    """Build ``d``'s B-rep (ground end), write it as STEP, read it back and check it.

    The read solid must be sound (`body.check`: BRepCheck valid, one solid and one shell,
    every edge on two faces, every face written) and its volume is compared with ∫A dz over
    the sections of the body the B-rep makes: the ground end's where the design has end
    teeth, the swept body's where it has none (a ball's or a large corner's end is not
    ground in the B-rep). Returns the volume's relative error.
    """
    brep = body.tool_solid(d)
    path = exchange.write_step(brep, folder / "sweep.step")
    shape, names = exchange.read_step(path)
    body.check(shape, expected_faces=len(brep.faces))
    assert sorted(names) == sorted(brep.names)
    ground = end_geometry.has_end(d) and bool(end_geometry.cuts(d))
    if ground:
        top = end_geometry.zone_top(d)
        reference = area_integral(d, d.tip_z, top, end_cuts=True) + area_integral(d, top)
    else:
        reference = area_integral(d)
    return abs(body.volume(shape) / reference - 1.0)


def section_errors(d, shape, z, end_cuts: bool = False) -> tuple[float, float]:
    """(max distance of the B-rep's section from the model's, and of the model's from it).

    The model's is the ground end's (`model_rings`) with ``end_cuts``.
    """
    rings = model_rings(d, z, end_cuts)
    curves = section_curves(shape, z, 5e-3)  # chords of 5 µm: sag < 1e-5 mm
    pts = np.vstack(curves)
    assert len(pts) > 100
    to_model = distance_to_rings(pts, rings).max()
    from_model = distance_to_curves(np.vstack(rings), curves).max()
    return float(to_model), float(from_model)


def check_sections(d, shape, tol, rng, count: int = 3, end_cuts: bool = False) -> None:
    """Sections at random heights: in the fluted part, in the neck, anywhere (``count`` of them).

    Against the ground end's sections in the tip zone with ``end_cuts``.
    """
    heights = [
        rng.uniform(d.tip_z + 0.05 * d.corner_radius + 1e-3, d.flute_end),
        rng.uniform(d.flute_end, d.neck_end),
        rng.uniform(d.tip_z + 1e-3, d.shank_end - 1e-3),
    ]
    for z in heights[:count]:
        to_model, from_model = section_errors(d, shape, z, end_cuts)
        assert to_model < tol, f"z = {z:.4f}"
        assert from_model < tol, f"z = {z:.4f}"
