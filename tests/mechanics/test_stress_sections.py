"""The bending stress over the vertices of the turned sections (`analysis._bending_stress`).

It takes the vertices before their lag-angle turn and turns J⁻¹m back instead; the reference
here is the former way, kept only in this test: |(p − c)·J⁻¹m| over the vertices p of the
turned `section.rings`. Two flutes make the sections anisotropic (J is no multiple of 1).
"""

import numpy as np
import pytest

from endmill_gui.mechanics import Operation, analysis
from endmill_gui.mechanics.deflection import slice_loads, tool_beam
from endmill_gui.mechanics.forces import cutting_forces, revolution, right_handed
from endmill_gui.model import ToolDesign, ball_end, inertia, section

DESIGNS = [
    ToolDesign().with_changes(flutes=2),
    ToolDesign().with_changes(flutes=3, hand="left", helix_angle=50.0),
    ToolDesign.preset("ball").with_changes(flutes=2),
    ToolDesign.preset("thesis-table-4.3"),
]


def _reference(d, op, z, slice_z, loads) -> np.ndarray:
    z = np.maximum(z, ball_end.lowest_z(d) + 1e-3)
    beam = tool_beam(d, op, slice_z)
    m = beam.moment(beam.z_clamp - z, beam.z_clamp - slice_z, loads)
    rec = inertia.along_z(d, z)
    ixc = rec.ix - rec.area * rec.cy**2
    iyc = rec.iy - rec.area * rec.cx**2
    ixyc = rec.ixy - rec.area * rec.cx * rec.cy
    j = np.stack([np.stack([iyc, ixyc], -1), np.stack([ixyc, ixc], -1)], -2)
    g = np.linalg.solve(j, m[..., None])[..., 0]
    p = section.rings(d, z) - np.stack([rec.cx, rec.cy], -1)[:, None, :]
    return np.abs(np.einsum("kmc,kc->km", p, g)).max(axis=1)


@pytest.mark.parametrize("d", DESIGNS, ids=lambda d: f"{d.flutes}-{d.hand}-{d.end_type}")
def test_bending_stress_equals_the_turned_vertices_way(d):
    op = Operation()
    d_right, _ = right_handed(d)
    f = cutting_forces(d_right, op, revolution(36))
    loads = slice_loads(f)[f.peak_index]
    z = np.linspace(d.tip_z, d.tip_z + op.stickout, 80)
    got = analysis._bending_stress(d_right, op, z, f.slice_z, loads)
    ref = _reference(d_right, op, z, f.slice_z, loads)
    assert got == pytest.approx(ref, rel=1e-10, abs=1e-12 * ref.max())
