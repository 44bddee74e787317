"""The one exception type for bad user input (exit status 2 at the command line)."""


class SeamirrorError(ValueError):
    """A bad input: its message is one line that names the offending value."""
