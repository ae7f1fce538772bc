"""Composite Gauss–Legendre quadrature for the tests' integrals along z.

The integrands (section areas, torque over stiffness) are smooth between known heights
(the flute and neck ends, the cuts' corners, the cutting slices) and are evaluated at every
node in one vectorised call, instead of adaptive quadrature's thousands of single heights.
"""

from __future__ import annotations

import numpy as np


def gauss_legendre(breaks, piece: float = 0.5, nodes: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Nodes z (mm) and weights (mm) over [min, max] of ``breaks``: ``nodes`` per piece.

    The pieces lie between the sorted ``breaks`` (heights, mm), each interval split into
    equal pieces of at most ``piece`` mm; ∫ f dz ≈ Σ weights · f(z).
    """
    breaks = np.unique(np.asarray(breaks, dtype=float))
    parts = np.ceil(np.diff(breaks) / piece).astype(int)
    spans = zip(breaks[:-1], breaks[1:], parts, strict=True)
    grid = np.concatenate([*(np.linspace(a, b, n + 1)[:-1] for a, b, n in spans), breaks[-1:]])
    x, w = np.polynomial.legendre.leggauss(nodes)
    mid, half = (grid[1:] + grid[:-1]) / 2, np.diff(grid) / 2
    return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()
