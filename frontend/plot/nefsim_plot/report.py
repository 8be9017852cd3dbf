"""What the command says: one line per written file and one per skipped figure or panel."""

import sys


class Report:
    """Collects and prints the progress lines, two spaces in, like `nefsim run`."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stdout
        self.written = []
        self.skipped = []
        self.notes = []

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
