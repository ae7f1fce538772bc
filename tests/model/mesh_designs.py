"""A seeded sweep of random valid designs, shared by the mesh tests."""

from __future__ import annotations

import numpy as np

from endmill_gui.model import DesignError, ToolDesign


def random_designs(count: int = 20, seed: int = 5) -> list[ToolDesign]:
    rng = np.random.default_rng(seed)
    designs: list[ToolDesign] = []
    while len(designs) < count:
        ball = rng.random() < 0.2
        rs = 0.0 if ball else float(rng.uniform(1.0, 10.0))
        r = (
            float(rng.uniform(0.5, 5.0))
            if ball
            else float(rng.choice([0.0, rng.uniform(0.1, 3.0)]))
        )
        rk = rs + r
        try:
            d = ToolDesign.from_sizes(
                fillet_center_radius=rs,
                corner_radius=r,
                flute_length=float(rng.uniform(max(r, 2.0), 40.0)),
                taper_angle=float(rng.choice([0.0, rng.uniform(0.5, 8.0)])),
                helix_angle=float(rng.uniform(0.0, 50.0)),
                flutes=int(rng.integers(2, 7)),
                hand=str(rng.choice(["right", "left"])),
                edge_law="constant-lead" if ball or rng.random() < 0.3 else "constant-helix",
                core_radius=float(rng.uniform(0.45, 0.7)) * rk,
                core_contact_angle=float(rng.uniform(5.0, 20.0)),
                rake_angle=float(rng.uniform(-5.0, 15.0)),
                relief_angle=float(rng.uniform(5.0, 15.0)),
                clearance_angle=float(rng.uniform(20.0, 35.0)),
                rake_length=float(rng.uniform(0.1, 0.2)) * rk,
                clearance_length=float(rng.uniform(0.1, 0.25)) * rk,
                land_length=float(rng.uniform(0.03, 0.1)) * rk,
                neck_runout_length=float(rng.uniform(0.8, 1.5)) * rk,
                shank_radius=float(rng.uniform(0.8, 1.1)) * rk,
                shank_length=float(rng.uniform(5.0, 30.0)),
            )
        except DesignError:
            continue
        designs.append(d)
    return designs
