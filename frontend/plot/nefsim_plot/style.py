"""The paper style: fonts, sizes, colours, and how a figure is saved.

Every figure has a fixed size, whatever the data (``FIGURE_SIZES``, in inches; ``DPI`` for
png, so a png is exactly ``round(w * DPI) x round(h * DPI)`` pixels):

* ``standard``: 7 x 5 in, 1050 x 750 px. Every run figure and the sweep's ``loihi_*`` figure.
* ``wide``: 10 x 6 in, 1500 x 900 px. The sweep's ``metrics_*`` and ``cpu_*`` grids.

Colours are the Okabe-Ito palette (safe for colour-blind readers). Link i of a pendulum has
``link_colour(i)`` in every figure (states, phase portraits, the sweep's ``theta<i>`` metric
lines); the cart position ``x`` is black, the control force orange.
"""

import os
import re
import tempfile

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend must be set first)

from .errors import PlotError  # noqa: E402

DPI = 150
FIGURE_SIZES = {
    "standard": (7.0, 5.0),
    "wide": (10.0, 6.0),
}
FORMATS = ("png", "svg", "pdf")

CART_COLOUR = "#000000"
FORCE_COLOUR = "#E69F00"
SPIKE_COLOUR = "#000000"
PAPER_COLOUR = "#000000"
LINK_COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#56B4E9", "#F0E442", "#7F7F7F")
# Metrics that are not a link angle or the cart position, and any other series.
OTHER_COLOURS = ("#7F3C8D", "#11A579", "#3969AC", "#F2B701", "#E73F74", "#80BA5A", "#E68310",
                 "#008695", "#CF1C90", "#A5AA99")

BACKEND_STYLES = {
    "reference": {"linestyle": "-", "marker": "o"},
    "loihi": {"linestyle": "--", "marker": "s"},
    "loihi_float": {"linestyle": ":", "marker": "^"},
}
OTHER_BACKEND_STYLES = ({"linestyle": "-.", "marker": "v"}, {"linestyle": (0, (1, 1)), "marker": "P"})
PAPER_MARKERS = ("D", "v", "^", "s", "P")

RC = {
    "figure.facecolor": "white",
    "axes.facecolor": "white",
    "savefig.facecolor": "white",
    "font.family": "serif",
    "font.serif": ["STIXGeneral", "DejaVu Serif", "Times New Roman", "serif"],
    "mathtext.fontset": "stix",
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 7.5,
    "legend.frameon": True,
    "legend.framealpha": 0.9,
    "legend.edgecolor": "0.8",
    "figure.titlesize": 10,
    "axes.grid": True,
    "grid.color": "0.88",
    "grid.linewidth": 0.6,
    "axes.axisbelow": True,
    "axes.linewidth": 0.8,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.2,
    "lines.markersize": 4,
    "xtick.direction": "out",
    "ytick.direction": "out",
    "axes.formatter.useoffset": False,
    "axes.formatter.limits": (-3, 4),
    "svg.hashsalt": "nefsim",
    "svg.fonttype": "path",
    "pdf.fonttype": 42,
    "path.simplify": True,
}


def apply():
    plt.rcParams.update(RC)


def link_colour(i):
    """Link i (1-based) of a pendulum."""
    return LINK_COLOURS[(max(int(i), 1) - 1) % len(LINK_COLOURS)]


def backend_style(backend, others):
    """Line and marker style of a backend; ``others`` lists the unknown backends in order."""
    if backend in BACKEND_STYLES:
        return BACKEND_STYLES[backend]
    i = others.index(backend) if backend in others else 0
    return OTHER_BACKEND_STYLES[i % len(OTHER_BACKEND_STYLES)]


def new_figure(kind="standard", **kwargs):
    """A figure of a fixed size with constrained layout (nothing overlaps, nothing clipped)."""
    apply()
    fig = plt.figure(figsize=FIGURE_SIZES[kind], dpi=DPI, layout="constrained", **kwargs)
    fig.get_layout_engine().set(w_pad=0.04, h_pad=0.04, wspace=0.03, hspace=0.03)
    return fig


_METADATA = {
    "png": {"Software": "nefsim plot"},
    "svg": {"Date": None, "Creator": "nefsim plot"},
    "pdf": {"CreationDate": None, "ModDate": None, "Creator": "nefsim plot", "Producer": "nefsim plot"},
}


def save(fig, out_dir, stem, fmt):
    """Write the figure to OUT/<stem>.<fmt> atomically (a temporary name, then a rename).

    The figure is never cropped (no bbox_inches="tight"), so its size is the documented one.
    Characters other than letters, digits and ``_.+-`` in the stem become ``_``.
    Returns the path written. Closes the figure.
    """
    stem = re.sub(r"[^A-Za-z0-9_.+-]+", "_", stem).strip("._") or "figure"
    path = os.path.join(out_dir, stem + "." + fmt)
    fd, tmp = tempfile.mkstemp(prefix="." + stem + ".", suffix="." + fmt + ".tmp", dir=out_dir)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=fmt, dpi=DPI, metadata=_METADATA[fmt])
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the file the usual mode
        os.replace(tmp, path)
    except OSError as e:
        _remove(tmp)
        raise PlotError("cannot write %s: %s" % (path, e.strerror or e)) from None
    except BaseException:
        _remove(tmp)
        raise
    finally:
        plt.close(fig)
    return path


def _current_umask():
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


def _remove(path):
    try:
        os.unlink(path)
    except OSError:
        pass
