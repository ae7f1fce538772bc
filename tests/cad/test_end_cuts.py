"""The ground end in the B-rep: the end's cut volumes as OCC solids, cut from the tool.

Every preset with end teeth and a seeded sweep over the end fields: one sound solid
(`body.check`), its volume ∫A dz over the ground end's sections and the ground mesh's, its
sections in the tip zone those of `end.sections` (both ways), its end faces named by region
through STEP.

Tolerances: the B-rep's swept faces lie within 10 % of the export tolerance (0.005 mm) of
the model's sections and the cut faces are the cut planes themselves, so the solid's volume
is ∫A dz within ~0.0005 mm × its surface (~2,000 mm² on ~7,000 mm³: 1.4e-4); the presets
reach 1e-5 (1e-4 asserted, the issue's 0.1 % in the sweep). The ground mesh's polygons lie
up to its tolerance inside the sections: 1.5e-4 .. 3.3e-4 below ∫A unground, so 1e-3.
Sections: the export tolerance, both ways.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import Phase, example, given, settings
from OCP.TopAbs import TopAbs_FACE
from probes import (
    area_integral,
    distance_to_curves,
    distance_to_rings,
    model_rings,
    section_curves,
    tool_solid,
)
from scipy.spatial import ConvexHull
from strategies import end_designs

from endmill_gui.cad import body, end, exchange
from endmill_gui.model import DesignError, ToolDesign
from endmill_gui.model.end import geometry as end_geometry
from endmill_gui.model.end import sizes as end_sizes
from endmill_gui.model.mesh import ground as end_mesh
from endmill_gui.model.mesh.body import END_CLEARANCE, END_LAND, GASH, REGION_NAMES

ENDED = [n for n in ToolDesign.preset_names() if end_geometry.has_end(ToolDesign.preset(n))]


def ground(name: str) -> body.ToolSolid:
    return tool_solid(ToolDesign.preset(name))


def test_the_presets_with_end_teeth():
    assert ENDED == ["default", "thesis-table-4.3", "flat", "bull-nose"]


@pytest.mark.parametrize("name", ["flat", "default", "bull-nose"])
def test_each_cut_is_a_closed_solid_of_its_convex_hull(name):
    """Against scipy's convex hull of the half-space intersection's corners."""
    for c in end_geometry.cuts(ToolDesign.preset(name)):
        made = end.cut_solid(c)
        body.check(made)
        hull = ConvexHull(end_mesh.cut_vertices(c)).volume
        assert body.volume(made) == pytest.approx(hull, rel=1e-9, abs=1e-12)


def test_a_ball_end_is_ground_in_the_mesh_but_swept_in_the_b_rep():
    """The documented fallback: OCC's cut of a ball's centre and flank leaves slivers."""
    d = ToolDesign.preset("ball")  # `end.ball`: the chisel's land, clearance and face, the flank
    assert {c.kind for c in end_geometry.cuts(d)} == {"land", "clearance", "front"}
    brep = tool_solid(d)
    assert not {END_LAND, END_CLEARANCE, GASH} & set(brep.regions)
    assert brep.volume == pytest.approx(area_integral(d), rel=1e-4)  # the swept ball


def _check_ground(d: ToolDesign, brep: body.ToolSolid, rel: float) -> None:
    """Sound, ground, ∫A dz over the ground end's sections and the ground mesh's volume."""
    body.check(brep.shape, expected_faces=len(brep.faces))
    top = end_geometry.zone_top(d)
    tip = area_integral(d, d.tip_z, top, end_cuts=True)
    assert brep.volume == pytest.approx(tip + area_integral(d, top), rel=rel)
    assert brep.volume == pytest.approx(end_mesh.tool_mesh(d, "full").volume, rel=1e-3)
    assert tip < 0.99 * area_integral(d, d.tip_z, top)  # the end was ground
    for region in (END_LAND, END_CLEARANCE, GASH):
        assert region in brep.regions
    assert len(set(brep.names)) == len(brep.names)


@pytest.mark.parametrize("name", ENDED)
def test_the_ground_end_is_one_sound_solid_of_the_models_volume(name):
    _check_ground(ToolDesign.preset(name), ground(name), rel=1e-4)


def _check_tip_sections(d: ToolDesign, shape, heights) -> None:
    for z in heights:
        rings = model_rings(d, float(z), end_cuts=True)
        curves = section_curves(shape, float(z), 5e-3)
        pts = np.vstack(curves)
        assert distance_to_rings(pts, rings).max() < body.DEFAULT_TOLERANCE, z
        assert distance_to_curves(np.vstack(rings), curves).max() < body.DEFAULT_TOLERANCE, z


@pytest.mark.parametrize("name", ENDED)
def test_tip_zone_sections_lie_on_the_clipped_sections(name):
    """Sections through the teeth, the gash and the web against `end.sections`, both ways."""
    d = ToolDesign.preset(name)
    top = end_geometry.zone_top(d)
    e = end_sizes.sizes(d)
    centre = e.z0 + e.outer * e.dish  # the end edges meet the axis here
    heights = [d.tip_z + 0.2, centre + 0.1, *np.linspace(centre + 0.5, top - 0.05, 3)]
    _check_tip_sections(d, ground(name).shape, heights)


def test_the_web_joins_the_long_teeth_across_the_axis():
    """2 of 4 centre-cutting: the section through the centre holes is one piece at the axis."""
    d = ToolDesign.preset("thesis-table-4.3")
    e = end_sizes.sizes(d)
    z = e.z0 + 0.5 * e.gash_depth
    curves = section_curves(ground("thesis-table-4.3").shape, z, 1e-3)
    pts = np.vstack(curves)
    near = pts[np.hypot(*pts.T) < 2.0 * e.gap]
    # the column's two walls at ±W from the axis (`web_stop`), nothing closer: no edge along it
    assert np.hypot(*near.T).min() == pytest.approx(e.stop, rel=1e-3)


def test_end_faces_are_named_by_region():
    brep = ground("default")
    for region in (END_LAND, END_CLEARANCE, GASH):
        names = [n for n, r in zip(brep.names, brep.regions, strict=True) if r == region]
        assert names
        assert all(n.startswith(REGION_NAMES[region]) for n in names)
    for k in range(1, ToolDesign().flutes + 1):  # the sweep's faces keep their own names
        assert f"rake face {k}" in brep.names
        assert f"land {k}" in brep.names


@pytest.mark.parametrize("name", ["default", "flat"])
def test_end_face_names_survive_the_step_round_trip(name, tmp_path):
    brep = ground(name)
    shape, names = exchange.read_step(exchange.write_step(brep, tmp_path / "t.step"))
    body.check(shape, expected_faces=len(brep.faces))
    assert len(body.shapes(shape, TopAbs_FACE)) == len(names)
    assert sorted(names) == sorted(brep.names)
    for region in ("end land", "end clearance", "gash"):
        assert any(n.startswith(region) for n in names), region
    assert body.volume(shape) == pytest.approx(brep.volume, rel=1e-7)


def test_the_unground_body_is_still_there_on_request():
    d = ToolDesign.preset("flat")
    plain = tool_solid(d, end_cuts=False)
    assert not {END_LAND, END_CLEARANCE, GASH} & set(plain.regions)
    assert plain.volume == pytest.approx(area_integral(d), rel=1e-4)


# a 2-flute flat Ø10 with a 0.626·D core: OCC's boolean of the fused end cuts loses the
# flute's intersection with the face the land and clearance share on the mid-gap plane,
# and cuts nothing (12 free edges), on the tip zone and on the whole solid alike
FLAT_2_FLUTE = ToolDesign().with_changes(
    end_type="flat", corner_radius=0.0, diameter=10.0, shank_diameter=10.0, flutes=2,
    core_ratio=0.626,
)  # fmt: skip


@pytest.mark.parametrize("helix", [25.0, 27.8, 30.0])
def test_a_two_flute_end_the_fused_cuts_fail_on_is_ground_all_the_same(helix):
    d = FLAT_2_FLUTE.with_changes(helix_angle=helix)
    _check_ground(d, body.tool_solid(d), rel=1e-4)


# ends of a seeded sweep (`probes.step_sweep`) that OCC's cuts did not grind: 2 flutes and
# no centre-cutting tooth, flat and tapered (the gash cut's column wall x' >= 0 is its
# mid-gap plane, sewn twice until `end.cut_solid` took it once: a shell of no thickness on
# the tool, or a cut of two shells); 3 flutes, one to the centre, the column half the
# centre gap wide (the short teeth's centre holes closed to a line on the gash's corner, an
# edge on four faces, until `end.sizes.COLUMN_CORNER`); gash rakes within a few 1e-4
# degrees of 0, a gash face nearly the land's and front's plane y' = 0 (sound solids 2 % off
# their volume), and a clearance 6e-5 degrees steeper than the relief (13 free edges), until
# `end.sizes.SAME_SLOPE`
SWEPT_ENDS = {
    "tapered-two-flutes": ToolDesign().with_changes(
        diameter=18.43602266810185, corner_radius=0.925766183104227,
        flute_length=57.49885726237672, taper_angle=0.6920300827123494,
        helix_angle=37.265711911469104, flutes=2, core_ratio=0.6424346103585351,
        core_contact_angle=10.72679876310913, relief_angle=7.914630914456916,
        clearance_angle=22.123780629364052, clearance_length_ratio=0.2,
        land_length_ratio=0.07166666666666666, p3_angle=-1.5995633408522394, w3=0.05,
        w5=2.7368805758013623, w6=0.05, neck_runout_length=8.352429651563508,
        shank_diameter=16.704859303127016, shank_length=64.39699104674044, centre_teeth=0,
        end_clearance_angle=22.190470958095077, gash_angle=44.0,
        ball_centre_ratio=0.04158, spline_tolerance=0.013920716085939179, taylor_order=2,
    ),
    "two-flutes-no-centre": ToolDesign().with_changes(
        end_type="flat", diameter=10.0, corner_radius=0.0, flute_length=22.0, helix_angle=38.0,
        flutes=2, core_contact_angle=15.0, neck_runout_length=5.0, shank_diameter=10.0,
        shank_length=40.0, dish_angle=5.410630547111367, centre_teeth=0,
        centre_gap_ratio=0.016616646814414708, end_relief_angle=8.644476606385878,
        end_clearance_angle=17.288953212771755, gash_angle=55.61792691897928,
        gash_depth_ratio=0.36849164273121104, long_gash_depth_ratio=0.15,
        gash_rake_angle=6.244683835240565,
    ),
    "three-flutes-narrow-gap": ToolDesign().with_changes(
        end_type="flat", diameter=20.0, corner_radius=0.0, flute_length=30.0, helix_angle=30.0,
        flutes=3, hand="left", core_ratio=0.7, core_contact_angle=10.0, rake_angle=12.0,
        relief_angle=12.0, clearance_angle=30.0, rake_length_ratio=0.075,
        land_length_ratio=0.05, neck_runout_length=10.0, shank_diameter=20.0,
        shank_length=40.0, dish_angle=5.410630547111367, centre_teeth=1,
        centre_gap_ratio=0.016616646814414708, end_relief_angle=6.0912361477086145,
        end_clearance_angle=14.735712754094493, gash_angle=55.61792691897928,
        gash_depth_ratio=0.36849164273121104, long_gash_depth_ratio=0.15,
        gash_rake_angle=6.244683835240565,
    ),
    "three-flutes-nearly-flat-rake": ToolDesign().with_changes(
        flutes=3, dish_angle=5.0, centre_gap_ratio=0.05196609491506547,
        end_relief_angle=14.175480289162687, end_clearance_angle=33.99326077082465,
        gash_angle=69.0, gash_depth_ratio=0.2273437590596915,
        long_gash_depth_ratio=0.3216851321153178, gash_rake_angle=3e-4,
    ),
    "six-flutes-clearance-nearly-the-relief": ToolDesign().with_changes(
        flutes=6, hand="left", dish_angle=1.3109253109356586e-278, centre_teeth=0,
        centre_gap_ratio=0.014578231500003211, end_relief_angle=12.124858084519921,
        end_clearance_angle=12.124919119676171, gash_angle=65.09657183107328,
        gash_depth_ratio=0.18705530020625535, long_gash_depth_ratio=0.15,
        gash_rake_angle=16.197098246685186,
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", SWEPT_ENDS)
def test_swept_ends_the_exact_cuts_did_not_grind_are_sound(name):
    d = SWEPT_ENDS[name]
    _check_ground(d, body.tool_solid(d), rel=1e-4)


def test_grinding_names_the_fields_to_move_when_every_way_fails(monkeypatch):
    def failing(*args, **kwargs):
        raise DesignError("the CAD solid is not sound: 12 edges not shared by two faces", ())

    monkeypatch.setattr(end, "cut_regions", failing)
    d = ToolDesign.preset("flat")
    with pytest.raises(DesignError, match="gash depth.*unground") as raised:
        end.grind(tool_solid(d, end_cuts=False), d)
    assert "gash_depth_ratio" in raised.value.fields
    assert "12 edges not shared" in str(raised.value)


@settings(
    max_examples=1,  # and the two pinned examples: seconds each
    deadline=None,
    derandomize=True,
    database=None,
    phases=[Phase.explicit, Phase.generate],  # no shrinking: an example takes seconds
)
@example(  # OCC's boolean on the tip zone alone leaves a face out: `end.grind` cuts it all
    ToolDesign().with_changes(
        flutes=2, centre_teeth=2, dish_angle=3.328319703865306, end_relief_angle=1.2,
        end_clearance_angle=7.34119515472472, gash_rake_angle=0.1666879486425934,
        gash_angle=37.47762676685028, gash_depth_ratio=0.20826217346581122,
        centre_gap_ratio=0.04520881871951031,
    )
)  # fmt: skip
@example(  # no centre-cutting tooth: per-tooth centre holes met on the axis (a free edge)
    ToolDesign.preset("flat").with_changes(
        flutes=4, centre_teeth=0, centre_gap_ratio=0.066, dish_angle=5.0,
        end_relief_angle=5.74, end_clearance_angle=24.85, gash_angle=30.0,
        gash_depth_ratio=0.272, gash_rake_angle=0.0,
    )
)  # fmt: skip
@given(end_designs(bases=("flat", "default", "bull-nose")))
def test_swept_end_fields_give_sound_ground_solids(d):
    brep = body.tool_solid(d)
    _check_ground(d, brep, rel=1e-3)
    e = end_sizes.sizes(d)
    _check_tip_sections(d, brep.shape, [d.tip_z + 0.2, e.z0 + 0.6 * e.gash_depth])
