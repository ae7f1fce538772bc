"""The exported tables and edge B-splines read back against the analytic edges."""

import csv
import io
import json
import math

import numpy as np
import pytest
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

from endmill_gui.model import ToolDesign
from endmill_gui.model.edges import curves as edges
from endmill_gui.model.edges import envelope
from endmill_gui.model.end import cutting_edges
from endmill_gui.model.export import tables as exports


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


def test_edge_csv_rows_are_points_of_eq_2_4_then_the_end_edges():
    d = ToolDesign(flutes=2)
    text = exports.edges_csv_text(d, 50)
    assert text.splitlines()[0] == "tooth,x,y,z,end"
    table = np.array(list(csv.reader(io.StringIO(text)))[1:], float)
    rows, ends = table[table[:, 4] == 0, :4], table[table[:, 4] == 1, :4]
    assert np.bincount(rows[:, 0].astype(int)).tolist() == [50, 50]
    for k, edge in enumerate(cutting_edges.end_edges(d, 50)):
        np.testing.assert_array_equal(ends[ends[:, 0] == k, 1:], edge)
    tooth, x, y, z = rows.T
    r, angle = envelope.radius(d, z), edges.lag_angle(d, z) + 2 * math.pi * tooth / d.flutes
    np.testing.assert_allclose(x, r * np.cos(angle), rtol=0, atol=1e-12)
    np.testing.assert_allclose(y, r * np.sin(angle), rtol=0, atol=1e-12)
    assert z.min() == d.tip_z
    assert z.max() == pytest.approx(d.flute_end, abs=1e-12)


@pytest.mark.parametrize("name", ["default", "thesis-table-4.3", "flat", "bull-nose"])
def test_end_edge_splines_follow_the_end_edges_from_the_side_edges_end(name):
    d = ToolDesign.preset(name)
    doc = json.loads(exports.edges_json_text(d))
    ends = doc["end_edges"]
    assert [e["tooth"] for e in ends] == list(range(d.flutes))
    u = np.linspace(0.0, 1.0, 4001)
    corners = edges.edge_points(d, [d.tip_z] * d.flutes)
    for e, edge in zip(ends, cutting_edges.end_edges(d, 4000), strict=True):
        t = np.linspace(0.0, 1.0, 20, endpoint=False)[:, None, None]
        dense = np.vstack([(edge[:-1] + t * np.diff(edge, axis=0)).reshape(-1, 3), edge[-1:]])
        curve = BSpline(np.array(e["knots"]), np.array(e["control_points"]), e["degree"])
        # both ways: the spline near the edge, the edge near the spline
        assert cKDTree(dense).query(curve(u))[0].max() <= d.spline_tolerance
        assert cKDTree(curve(np.linspace(0.0, 1.0, 40001))).query(dense)[0].max() <= (
            d.spline_tolerance
        )
        # it starts where tooth k's side edge ends (eq. 2.4 at z = -R) and ends inside
        k = e["tooth"]
        turned = edges.turned(corners[:1], 2 * math.pi * k / d.flutes)[0]
        np.testing.assert_allclose(curve(0.0), turned, atol=1e-9)
        np.testing.assert_allclose(curve(1.0), dense[-1], atol=1e-9)
        assert len(e["control_points"]) < 40  # the corner at the rake face is a knot, not 100


@pytest.mark.parametrize(
    ("path", "preset", "name"),
    [
        ("/work/slot cutter.endmill.json", None, "slot cutter"),
        ("tool.JSON", "ball", "tool"),  # the file wins over a preset
        ("d.endmill", None, "d.endmill"),  # only a JSON file's .endmill is the suffix's
        ("a.b.json", None, "a.b"),
        (None, "thesis-table-2.1", "thesis-table-2.1"),
        (None, None, "untitled"),  # as the window's title names it
    ],
)
def test_the_design_s_name(path, preset, name):
    assert exports.design_name(path, preset) == name


def test_a_writable_path_is_passed_and_left_as_it_was(tmp_path):
    target = tmp_path / "t.csv"
    assert exports.check_writable(target) == target
    assert list(tmp_path.iterdir()) == []  # the probe file is gone again
    target.write_text("old")
    exports.check_writable(target)  # an existing file is replaced by the atomic write
    assert target.read_text() == "old"
    with pytest.raises(IsADirectoryError, match=f"cannot write {tmp_path}: it is a folder"):
        exports.check_writable(tmp_path)
