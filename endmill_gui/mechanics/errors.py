"""The exception for cutting conditions that cannot describe a cut."""

from ..model.errors import DesignError


class OperationError(DesignError):
    """A cutting condition (or pair of them) that is out of range or does not fit the tool.

    A `DesignError`, so that everything that reports design errors reports these too;
    ``fields`` names the `Operation` fields at fault (e.g. ``("radial_depth",)``).
    """
