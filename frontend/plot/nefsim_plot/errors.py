"""The one exception a bad input raises; the command prints it as one line and exits 2."""


class PlotError(Exception):
    """A problem with the input or the output folder, worded for the user (what and where)."""
