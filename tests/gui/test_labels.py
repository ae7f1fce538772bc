"""Label placement (`plots.labels`) against the one-box-at-a-time placement it replaced."""

import math

import numpy as np
import pytest

from endmill_gui.gui.plots import labels

_TURNS = (0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6, -6, 7, -7, 8)
_RING = [(gap, k) for gap in (5, 16, 30, 46) for k in _TURNS]


def _overlap(a, b):
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0.0


def _nearer_to_another(c, i, points):
    own = math.hypot(*(c - points[i]))
    return any(math.hypot(*(c - p)) < own for j, p in enumerate(points) if j != i)


def reference(points, sizes, inside):
    """The greedy placement as the section view did it before, one candidate at a time."""
    centre = np.mean(points, axis=0)
    taken = [(*(p - 6), *(p + 6)) for p in points]
    boxes = []
    for i, (p, (w, h)) in enumerate(zip(points, sizes, strict=True)):
        away = math.atan2(*(p - centre)[::-1]) if np.any(p != centre) else 0.0
        best, best_cost = None, math.inf
        for gap, k in _RING:
            angle = away + k * math.pi / 8
            c = p + np.array([(w / 2 + gap) * math.cos(angle), (h / 2 + gap) * math.sin(angle)])
            box = (c[0] - w / 2, c[1] - h / 2, c[0] + w / 2, c[1] + h / 2)
            cost = sum(_overlap(box, other) for other in taken)
            cost += w * h - _overlap(box, inside)
            if _nearer_to_another(c, i, points):
                cost += 2.0
            if cost < best_cost:
                best, best_cost = box, cost
            if cost == 0:
                break
        taken.append(best)
        boxes.append(best)
    return np.array(boxes)


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("spread", [40.0, 120.0, 400.0], ids=["crowded", "close", "loose"])
def test_place_picks_the_reference_boxes(seed, spread):
    rng = np.random.default_rng(seed)
    points = rng.uniform(0.0, spread, (12, 2)) + (20.0, 20.0)
    sizes = np.column_stack([rng.uniform(9.0, 22.0, 12), rng.uniform(11.0, 15.0, 12)])
    inside = (0.0, 0.0, spread + 40.0, 0.75 * spread + 40.0)
    np.testing.assert_allclose(
        labels.place(points, sizes, inside), reference(points, sizes, inside), atol=1e-9
    )


def test_leaders_join_labels_away_from_their_points():
    points = np.array([[0.0, 0.0], [100.0, 0.0]])
    boxes = np.array([[5.0, -5.0, 15.0, 5.0], [160.0, -5.0, 170.0, 5.0]])  # 5 px and 60 px off
    np.testing.assert_allclose(labels.leader_ends(points, boxes), [[100.0, 0.0], [160.0, 0.0]])
    misleading = np.array([[5.0, -5.0, 15.0, 5.0], [2.0, -5.0, 12.0, 5.0]])  # nearer to A
    np.testing.assert_allclose(labels.leader_ends(points, misleading), [[100.0, 0.0], [12.0, 0.0]])
