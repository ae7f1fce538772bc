"""St Venant torsion by sectionproperties against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from endmill_gui.mechanics import torsion
from endmill_gui.model import ToolDesign, inertia


def _ellipse(a: float, b: float, n: int = 300) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([a * np.cos(t), b * np.sin(t)])


def test_torsion_constant_of_a_circle():
    """J = π r⁴/2 and τ_max = 2T/(π r³)."""
    r = 6.0
    t = torsion.torsion(_ellipse(r, r))
    assert t.j == pytest.approx(math.pi * r**4 / 2, rel=1e-3)
    assert t.shear_per_torque == pytest.approx(2 / (math.pi * r**3), rel=2e-2)


def test_torsion_constant_of_an_ellipse():
    """J = π a³ b³/(a² + b²) (St Venant): a non-circular check of the warping analysis."""
    a, b = 8.0, 4.0
    t = torsion.torsion(_ellipse(a, b))
    assert t.j == pytest.approx(math.pi * a**3 * b**3 / (a * a + b * b), rel=1e-3)
    assert t.shear_per_torque == pytest.approx(2 / (math.pi * a * b * b), rel=2e-2)


def test_flute_section_is_softer_than_its_polar_moment_and_scales_with_r_to_the_4th():
    d = ToolDesign.preset("thesis-table-4.3")
    ref = inertia.reference_properties(d)
    t = torsion.reference_torsion(d)
    assert 0.5 * (ref.ix + ref.iy) < t.j < ref.ix + ref.iy  # J < Ip for a non-circle
    hits = torsion._unit_torsion.cache_info().hits
    bigger = torsion.reference_torsion(
        ToolDesign.preset("thesis-table-4.3").with_changes(flute_length=40.0)
    )
    assert torsion._unit_torsion.cache_info().hits == hits + 1  # same shape: cached
    assert bigger.j == t.j


def test_along_z_shank_is_the_circle_and_fluted_scales():
    d = ToolDesign.preset("thesis-table-2.1")  # tapered: S(z) varies along the flutes
    ref = torsion.reference_torsion(d)
    z = np.array([0.0, 20.0, d.shank_end - 1.0])
    j, tau = torsion.along_z(d, z, ref)
    scale = (d.reference_radius + (z[1] + d.tangency_offset) * math.tan(d.taper_rad)) / (
        d.reference_radius
    )
    assert j[1] == pytest.approx(ref.j * scale**4, rel=1e-12)
    assert tau[1] == pytest.approx(ref.shear_per_torque / scale**3, rel=1e-12)  # τ ∝ 1/S³
    assert j[2] == pytest.approx(math.pi * d.shank_radius**4 / 2, rel=1e-12)
    assert tau[2] == pytest.approx(2 / (math.pi * d.shank_radius**3), rel=1e-12)
