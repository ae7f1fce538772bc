"""PyVista layer: meshes from the model's arrays, the shared scene, exports, screenshots.

Never imports Qt (an import-linter contract keeps it so).
"""

from .mesh import body_polydata, edges_polydata, envelope_polydata, section_polydata

__all__ = ["body_polydata", "edges_polydata", "envelope_polydata", "section_polydata"]
