"""OpenCascade B-rep of the tool for CAD and CAM: faces, sewing, checks, STEP and IGES.

`body.tool_solid(d)` builds the checked, named solid; `exchange.write_step` / `write_iges`
write it. Imports OCP (``cadquery-ocp-novtk``); never Qt or PyVista, and the model never
imports this package (import-linter contracts in pyproject.toml).
"""
