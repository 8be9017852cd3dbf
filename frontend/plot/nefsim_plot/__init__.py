"""nefsim_plot: the figures of `nefsim plot RUN_OR_SWEEP_DIR [--out DIR] [--format png|svg|pdf]`.

`nefsim plot` runs ``/usr/bin/python3 -m nefsim_plot DIR --out OUT --format FMT`` with this
package's parent folder on PYTHONPATH. It needs only the standard library, numpy and
matplotlib (the Agg backend).

The folder is a run (it has ``summary.json``) or a sweep (it has ``results.csv``). The figures
go to OUT (default ``DIR/figures``), one file per figure, ``<name>.<fmt>``, each written under a
temporary name and renamed into place:

* run: ``states``, ``control`` or ``control_<spikes probe>``, ``tuning_<ensemble>``,
  ``phase``, ``weights_<weights probe>``, ``signals`` (run_figures.py);
* sweep: ``metrics_<axis>``, ``cpu_<axis>``, ``loihi_<axis>`` (sweep_figures.py).

Sizes (style.py): 7 x 5 in, so 1050 x 750 px in png at 150 dpi; the sweep's ``metrics_*`` and
``cpu_*`` grids are 10 x 6 in, 1500 x 900 px. ``expected_size_px(stem)`` gives a file's size.

Output on stdout: a first line ``nefsim plot DIR (run of MODEL | sweep, N rows)``, then one line
per file, ``  wrote PATH``, one per figure or panel left out, ``  skipped WHAT: WHY``, notes
(``  note: ...``, e.g. a subsampled raster), and a last line ``  N figures in OUT, M skipped``.

Errors: a missing folder, a folder that is neither a run nor a sweep, an unreadable or corrupt
summary.json, sweep.json or CSV, or a bad argument print one line
``nefsim plot: error: <what and where>`` on stderr and exit 2. A probe file that summary.json
names but that is missing only skips its figure. A figure that fails to draw (a bug) prints
``nefsim plot: error: internal error drawing ...`` and the command exits 1 after drawing the
rest. Otherwise the exit status is 0, also when every figure was skipped for a reason.
Set NEFSIM_PLOT_DEBUG=1 to see matplotlib's warnings and tracebacks.
"""

__all__ = ["main", "expected_size_px"]


def main(argv=None):
    from .cli import main as _main

    return _main(argv)


def expected_size_px(stem, dpi=150):
    """(width, height) in pixels of a png figure named ``stem`` (no extension)."""
    from .style import FIGURE_SIZES

    kind = "wide" if stem.startswith(("metrics_", "cpu_")) else "standard"
    w, h = FIGURE_SIZES[kind]
    return int(round(w * dpi)), int(round(h * dpi))
