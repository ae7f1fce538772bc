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


def format_number(value, spec: str = "g") -> str:
    """``value`` formatted with ``spec`` for a message, never as "-0" (e.g. ``-0.0`` → ``"0"``).

    Whole numbers too large for a float keep their leading digits and their digit count.
    """
    if isinstance(value, numbers.Integral) and abs(value) >= 10**16:
        digits = str(abs(value))
        sign = "-" if value < 0 else ""
        return f"{sign}{digits[:8]}… ({len(digits)} digits)"
    text = format(value, spec)
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def format_range(lo, hi, unit: str = "") -> str:
    """``"lo .. hi unit"`` for a message, both ends by `format_number` (no "-0")."""
    text = f"{format_number(lo)} .. {format_number(hi)}"
    return f"{text} {unit}" if unit else text
