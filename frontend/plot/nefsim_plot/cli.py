"""The command line: arguments, the folder's kind, the output folder, messages, exit codes."""

import argparse
import os
import sys
import tempfile
import warnings

from .errors import PlotError

PROG = "nefsim plot"
EXIT_OK = 0
EXIT_FIGURE_FAILED = 1
EXIT_ERROR = 2

DESCRIPTION = """\
Draw the figures of a run folder (`nefsim run MODEL.yaml --out DIR`) or a sweep folder
(`nefsim sweep SPEC.yaml --out DIR`) with matplotlib, one file per figure."""

EPILOG = """\
run figures: states, control[_<spikes probe>], tuning_<ensemble>, phase, weights_<probe>, signals
sweep figures: metrics_<axis>, cpu_<axis>, loihi_<axis> (one set per axis with 2+ values)
sizes: 7 x 5 in (1050 x 750 px), metrics_* and cpu_* 10 x 6 in (1500 x 900 px); png at 150 dpi
exit: 0 drawn (figures that cannot be drawn are listed as skipped, with the reason),
      1 a figure failed to draw (a bug; the others are written), 2 bad arguments or input"""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise PlotError(message)


def _parser():
    p = _Parser(prog=PROG, description=DESCRIPTION, epilog=EPILOG,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="RUN_OR_SWEEP_DIR",
                   help="a run folder (with summary.json) or a sweep folder (with results.csv)")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="where to write the figures (default: RUN_OR_SWEEP_DIR/figures)")
    p.add_argument("--format", metavar="FMT", default="png",
                   help="png (default, 150 dpi), svg or pdf")
    return p


def _prepare_matplotlib():
    """Matplotlib wants a writable config folder; use a temporary one rather than warn."""
    if "MPLCONFIGDIR" in os.environ:
        return
    home = os.path.expanduser("~")
    config = os.path.join(os.environ.get("XDG_CONFIG_HOME") or os.path.join(home, ".config"),
                          "matplotlib")
    probe = config if os.path.isdir(config) else os.path.dirname(config)
    while probe and not os.path.isdir(probe):
        probe = os.path.dirname(probe)
    if not probe or not os.access(probe, os.W_OK):
        os.environ["MPLCONFIGDIR"] = tempfile.mkdtemp(prefix="nefsim-plot-mpl-")


def _import_drawing():
    _prepare_matplotlib()
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        raise PlotError("%s (needs numpy and matplotlib for %s)" % (e, sys.executable)) from None
    from . import run_figures, style, sweep_figures

    return run_figures, style, sweep_figures


def run(argv=None, stdout=None):
    """The command; returns the exit code. Raises PlotError for a bad argument or input."""
    from .loaders import detect, load_run, load_sweep
    from .report import Report

    args = _parser().parse_args(argv)
    fmt = args.format.lower().lstrip(".")
    if fmt not in ("png", "svg", "pdf"):
        raise PlotError("unknown --format '%s' (use png, svg or pdf)" % args.format)
    folder = args.dir
    kind = detect(folder)
    if kind == "run":
        data = load_run(folder)
        what = "run of %s" % os.path.basename(data.model) + (
            "" if data.status == "ok" else ", failed")
    else:
        data = load_sweep(folder)
        what = "sweep, %d row%s" % (len(data.rows), "" if len(data.rows) == 1 else "s")
    out = args.out if args.out else os.path.join(folder, "figures")
    if os.path.exists(out) and not os.path.isdir(out):
        raise PlotError("--out %s exists and is not a folder" % out)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise PlotError("cannot create the output folder %s: %s" % (out, e.strerror or e)) from None
    if not os.access(out, os.W_OK):
        raise PlotError("cannot write to the output folder %s" % out)

    run_figures, style, sweep_figures = _import_drawing()
    report = Report(stdout)
    print("%s %s (%s)" % (PROG, folder, what), file=report.stream, flush=True)
    with warnings.catch_warnings():
        if not os.environ.get("NEFSIM_PLOT_DEBUG"):
            warnings.simplefilter("ignore")
        if kind == "run":
            run_figures.draw_run(data, out, fmt, report)
        else:
            sweep_figures.draw_sweep(data, out, fmt, report)
    n = len(report.written)
    print("  %d figure%s in %s, %d skipped%s" % (
        n, "" if n == 1 else "s", out, len(report.skipped),
        ", %d failed" % len(report.failed) if report.failed else ""), file=report.stream, flush=True)
    return EXIT_FIGURE_FAILED if report.failed else EXIT_OK


def main(argv=None):
    try:
        return run(argv)
    except PlotError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr, flush=True)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("%s: error: interrupted" % PROG, file=sys.stderr, flush=True)
        return 130
    except Exception as e:  # noqa: BLE001  (one line, never a traceback)
        if os.environ.get("NEFSIM_PLOT_DEBUG"):
            raise
        msg = str(e).strip().splitlines()[0] if str(e).strip() else ""
        print("%s: error: internal error: %s%s" % (PROG, type(e).__name__, ": " + msg if msg else ""),
              file=sys.stderr, flush=True)
        return EXIT_FIGURE_FAILED
