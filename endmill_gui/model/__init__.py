"""The geometry and analysis core: pure functions of one immutable `ToolDesign`.

numpy and scipy only; never Qt or PyVista (an import-linter contract keeps it so).
"""

from .design import FieldInfo, ToolDesign
from .errors import DesignError

__all__ = ["DesignError", "FieldInfo", "ToolDesign"]
