"""Every valid design exports: a seeded sweep of designs through the B-rep and STEP.

`probes.step_sweep` draws the designs (every end type, 2 .. 8 flutes, both hands, tapers,
corner radii, the end's fields); each is built with its ground end (`body.tool_solid`),
written as STEP, read back, checked sound (`body.check`) and its volume compared with ∫A dz
over the model's sections (`probes.exported_volume_error`). ``STEP_SWEEP`` designs (20 by
default; ``make sweep`` asks for 200) of seed ``STEP_SWEEP_SEED``.
"""

from __future__ import annotations

import os

import pytest
from probes import SWEEP_VOLUME, design_fields, exported_volume_error, step_sweep

from endmill_gui.model import DesignError

COUNT = int(os.environ.get("STEP_SWEEP", "20"))
SEED = int(os.environ.get("STEP_SWEEP_SEED", "2411"))
DESIGNS = step_sweep(COUNT, SEED)


@pytest.mark.slow
@pytest.mark.parametrize("index", range(COUNT))
def test_a_swept_design_exports_a_sound_step_solid_of_its_volume(index, tmp_path):
    d = DESIGNS[index]
    try:
        error = exported_volume_error(d, tmp_path)
    except (DesignError, AssertionError) as failure:
        pytest.fail(f"{design_fields(d)}: {failure}")
    assert error < SWEEP_VOLUME, f"{design_fields(d)}: the volume is off ∫A dz by {error:.2e}"
