"""What the command says: one line per written file and one per skipped figure or panel."""

import sys


class Report:
    """Collects and prints the progress lines, two spaces in, like `nefsim run`."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stdout
        self.written = []
        self.skipped = []
        self.notes = []
        self.failed = []

    def _say(self, line):
        print("  " + line, file=self.stream, flush=True)

    def wrote(self, path):
        self.written.append(path)
        self._say("wrote " + path)

    def skip(self, what, why):
        """A figure (or a panel of one) that was not drawn, and why."""
        self.skipped.append((what, why))
        self._say("skipped %s: %s" % (what, why))

    def note(self, text):
        """Something the reader of a written figure should know (a subsampling, a zoom)."""
        self.notes.append(text)
        self._say("note: " + text)

    def guard(self, what, fn, *args):
        """Run one figure's drawing; a bug in it is reported (stderr) and the others still run.

        A PlotError (a bad input) is not caught: it ends the command.
        """
        from .errors import PlotError

        try:
            fn(*args)
        except PlotError:
            raise
        except Exception as e:  # noqa: BLE001  (any bug in one figure must not hide the rest)
            import matplotlib.pyplot as plt
            import os
            import traceback

            plt.close("all")
            self.failed.append(what)
            msg = str(e).strip().splitlines()[0] if str(e).strip() else ""
            print("nefsim plot: error: internal error drawing %s: %s%s" % (
                what, type(e).__name__, ": " + msg if msg else ""), file=sys.stderr, flush=True)
            if os.environ.get("NEFSIM_PLOT_DEBUG"):
                traceback.print_exc()
