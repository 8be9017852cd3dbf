"""`python3 -m nefsim_plot DIR [--out OUT] [--format png|svg|pdf]` (what `nefsim plot` runs)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
