"""OpenCascade B-rep of the tool for CAD and CAM: faces, sewing, checks, STEP and IGES.

`body.tool_solid(d)` builds the checked, named solid; `exchange.write_step` / `write_iges`
write it. Imports OCP (``cadquery-ocp-novtk``); never Qt or PyVista, and the model never
imports this package (import-linter contracts in pyproject.toml).
"""

DEFAULT_TOLERANCE = 0.005  # mm: largest distance of the B-rep from the model's sections
# mm: the tolerances a solid can be built for; below 1e-4 mm the neck's tooth tips would dive
# into the disk (`neck`) too close to the shank's circle for OCC's fuse
TOLERANCE_RANGE = (1e-4, 0.1)
