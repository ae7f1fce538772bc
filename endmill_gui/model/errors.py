"""The one exception the model raises for a design it cannot build."""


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
