"""Point labels placed beside their points where they overlap nothing, in screen pixels.

`place` tries, for every point in turn, sixteen positions on a near ring around it, then on
farther ones (`RING`, starting away from the points' centre), all at once as arrays: a full
frame's twelve labels took ~90 ms of the UI thread one candidate box at a time.
"""

from __future__ import annotations

import math

import numpy as np

# label positions tried around a point: (gap in pixels, angle in eighths of π from "away")
RING = np.array(
    [
        (gap, k)
        for gap in (5, 16, 30, 46)
        for k in (0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6, -6, 7, -7, 8)
    ],
    dtype=float,
)
MARKER = 6.0  # px: half the side of the box a marker covers
ADJACENT = 12.0  # px: a label farther from its point than this gets a leader line
MISLEADING = 2.0  # px²: a label nearer to another point costs as much as a sliver of overlap


def overlaps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Overlap areas (K, M) in pixels² of boxes ``a`` (K, 4) and ``b`` (M, 4).

    A box is ``(left, top, right, bottom)``.
    """
    w = np.minimum(a[:, None, 2], b[None, :, 2]) - np.maximum(a[:, None, 0], b[None, :, 0])
    h = np.minimum(a[:, None, 3], b[None, :, 3]) - np.maximum(a[:, None, 1], b[None, :, 1])
    return np.where((w > 0) & (h > 0), w * h, 0.0)


def nearer_to_another(centres: np.ndarray, own: int, points: np.ndarray) -> np.ndarray:
    """Whether each of ``centres`` (K, 2) is nearer to a point other than ``points[own]``.

    ``points`` (N, 2) in pixels; returns (K,) bool.
    """
    distance = np.hypot(*(centres[:, None, :] - points[None, :, :]).transpose(2, 0, 1))
    others = np.delete(distance, own, axis=1)
    return (others < distance[:, own, None]).any(axis=1)


def place(points: np.ndarray, sizes: np.ndarray, inside: tuple) -> np.ndarray:
    """Boxes (N, 4) of labels of sizes ``sizes`` (N, 2) beside ``points`` (N, 2), pixels.

    Greedy, in the points' order: each label takes the first position of `RING` whose box
    covers no marker (`MARKER`) and no label placed before, stays inside the box ``inside``
    ``(left, top, right, bottom)`` and is nearer to its own point than to any other (so that
    a reader pairs them right); failing that the one that covers, sticks out and misleads
    least (`MISLEADING`).
    """
    centre = points.mean(axis=0)
    taken = np.hstack([points - MARKER, points + MARKER])
    frame = np.array([inside], dtype=float)
    gaps, turns = RING[:, 0], RING[:, 1]
    boxes = np.empty((len(points), 4))
    for i, (p, (w, h)) in enumerate(zip(points, sizes, strict=True)):
        away = math.atan2(*(p - centre)[::-1]) if np.any(p != centre) else 0.0
        angle = away + turns * math.pi / 8
        c = p + np.column_stack([(w / 2 + gaps) * np.cos(angle), (h / 2 + gaps) * np.sin(angle)])
        candidates = np.hstack([c - (w / 2, h / 2), c + (w / 2, h / 2)])
        # summed in order, as one at a time: cumsum adds the columns left to right
        cost = np.cumsum(overlaps(candidates, taken), axis=1)[:, -1]
        cost += w * h - overlaps(candidates, frame)[:, 0]  # the part outside the plot
        cost += np.where(nearer_to_another(c, i, points), MISLEADING, 0.0)
        # the first free one, else the first of the least costly before it (the costs carry
        # rounding: a free box may cost -1e-14)
        free = np.flatnonzero(cost == 0)
        boxes[i] = candidates[np.argmin(cost[: free[0] + 1 if len(free) else len(cost)])]
        taken = np.vstack([taken, boxes[i]])
    return boxes


def leader_ends(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """Segments (2k, 2) from each point to its label box where a reader needs one, pixels.

    A label away from its point (farther than `ADJACENT`) or nearer to another point is
    joined to its own by a line to the box's point nearest to it.
    """
    centres = (boxes[:, :2] + boxes[:, 2:]) / 2
    ends = []
    for i, (p, box) in enumerate(zip(points, boxes, strict=True)):
        edge = np.clip(p, box[:2], box[2:])
        misleading = nearer_to_another(centres[i : i + 1], i, points)[0]
        if np.hypot(*(edge - p)) > ADJACENT or misleading:
            ends += [p, edge]
    return np.array(ends).reshape(-1, 2)
