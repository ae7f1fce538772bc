"""The exported tables and edge B-splines read back against the analytic edges."""

import csv
import io
import json
import math

import numpy as np
import pytest
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

from endmill_gui.model import ToolDesign, edges, envelope, exports


@pytest.mark.parametrize("hand", ["right", "left"])
def test_every_tooth_spline_follows_its_own_edge(hand):
    d = ToolDesign(flutes=3, hand=hand)
    doc = json.loads(exports.edges_json_text(d))
    assert [t["tooth"] for t in doc["teeth"]] == [0, 1, 2]
    # tooth 0's analytic edge, densely along the meridian (spacing far below ε)
    s_torus, s_cone = envelope.meridian_length(d)
    z = envelope.z_at_meridian(d, np.linspace(0.0, s_torus + s_cone, 200_001))
    r, psi = envelope.radius(d, z), edges.lag_angle(d, z)
    u = np.linspace(0.0, 1.0, 2001)
    for tooth in doc["teeth"]:
        angle = psi + 2 * math.pi * tooth["tooth"] / d.flutes  # eq. 2.4 turned by 2πk/n
        exact = cKDTree(np.column_stack([r * np.cos(angle), r * np.sin(angle), z]))
        curve = BSpline(np.array(doc["knots"]), np.array(tooth["control_points"]), doc["degree"])
        distance, _ = exact.query(curve(u))
        assert distance.max() <= d.spline_tolerance * 1.01


def test_edge_csv_rows_are_points_of_eq_2_4():
    d = ToolDesign(flutes=2)
    rows = np.array(list(csv.reader(io.StringIO(exports.edges_csv_text(d, 50))))[1:], float)
    assert np.bincount(rows[:, 0].astype(int)).tolist() == [50, 50]
    tooth, x, y, z = rows.T
    r, angle = envelope.radius(d, z), edges.lag_angle(d, z) + 2 * math.pi * tooth / d.flutes
    np.testing.assert_allclose(x, r * np.cos(angle), rtol=0, atol=1e-12)
    np.testing.assert_allclose(y, r * np.sin(angle), rtol=0, atol=1e-12)
    assert z.min() == d.tip_z
    assert z.max() == pytest.approx(d.flute_end, abs=1e-12)
