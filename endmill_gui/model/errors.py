"""The one exception the model raises for a design it cannot build, and a count check."""

import numbers


class DesignError(ValueError):
    """A design value or combination of values that cannot make a tool.

    The message names the offending field(s) in the user's terms and says what would make
    the design valid; ``fields`` holds their names so that a GUI can mark them.

    Parameters
    ----------
    message : str
        What is wrong and what to change.
    fields : tuple of str
        Names of the `ToolDesign` fields at fault.
    """

    def __init__(self, message: str, fields: tuple[str, ...] | list[str] = ()):
        super().__init__(message)
        self.fields = tuple(fields)


def check_count(value, least: int, what: str) -> None:
    """Raise `DesignError` unless ``value`` is a whole number (not a bool) of at least ``least``.

    ``what`` names the count in the message, e.g. ``"n_levels"``.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < least:
        raise DesignError(f"{what} must be a whole number >= {least}, got {value!r}", ())
