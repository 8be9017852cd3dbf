"""The figures of one sweep folder (`nefsim sweep SPEC.yaml --out DIR`).

For each axis with at least two distinct values (``<axis>`` is its short name: the key path
without its leading section, dots as underscores, e.g. ``ctrl_n_neurons``, ``ki_transform``,
``model``):

* ``metrics_<axis>`` (10 x 6 in): the seven control metrics (PO %, rise time s, settling time
  s, SSE, IAE, ITAE in the signal's unit, ISC in N^2 s) against the axis, one line per (metric,
  backend); the colour is the metric's (theta<i> has link i's colour, x is black), the line
  and marker style the backend's.
* ``cpu_<axis>`` (10 x 6 in): wall time, real-time factor, peak RSS, peak allocated heap,
  spikes per neuron and CPU energy, one line per backend.
* ``loihi_<axis>`` (7 x 5 in), when loihi rows have ``loihi.*`` values: energy per inference
  (uJ), the theoretical and experimental areas (mm^2) and the cores.

A key path ending in ``n_neurons`` is drawn on a log2 axis; other numeric axes on a linear
one; anything else (model files, YAML values) as categories in the sweep's order, with short
labels (model files by their name without the folder, .yaml and the part all names share).
Rows whose status is not ``ok`` are left out of the lines and marked with a red x at the
bottom of each panel. Several seeds of a point are averaged, with their range as an error bar.
A y axis whose positive values span more than two decades is logarithmic.

The paper's values (sweep.json ``paper_tables``) are black open markers labelled "paper" in
each panel whose column the table has; see ``_paper_points`` for how rows are matched.

sweep.json (optional; without it the columns before ``seed`` are the axes and nothing is
overlaid): ``spec`` (its name titles the figures), ``axes``, ``metrics``, ``paper_tables``:
[{``file``, ``key``, ``axis``, and optionally ``label`` (legend text), ``metric`` (the one
metric the table is about) and ``match`` ({axis value: key value}, for a categorical axis)}].
Also optional: ``metric_units`` ({metric: unit of its signal}; default rad for theta*, m for
x) and ``control_unit`` (default N), for the SSE/IAE/ITAE/ISC labels.
"""

import math
import os
import re
import textwrap

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, FuncFormatter, MaxNLocator, NullLocator

from . import style
from .errors import PlotError
from .loaders import is_number, model_stem, numbers_in, read_table_csv, to_number

# (field, label, unit template): {s} is the signal's unit, {c} the control's.
CONTROL_FIELDS = (
    ("overshoot_percent", "overshoot PO", "%"),
    ("rise_time", "rise time $T_r$", "s"),
    ("settling_time", "settling time $T_s$", "s"),
    ("steady_state_error", "steady-state error SSE", "{s}"),
    ("iae", "IAE", "{s}·s"),
    ("itae", "ITAE", "{s}·s²"),
    ("isc", "ISC", "{c}²·s"),
)
CPU_COLUMNS = (
    ("wall_seconds", "wall time", "s"),
    ("real_time_factor", "real-time factor", "×"),
    ("peak_rss_mib", "peak RSS", "MiB"),
    ("peak_allocated_mib", "peak allocated heap", "MiB"),
    ("spikes_per_neuron", "spikes per neuron", ""),
    ("cpu_energy_j", "CPU energy", "J"),
)
LOIHI_COLUMNS = (
    ("loihi.energy_per_inference_uj", "energy per inference", "µJ"),
    ("loihi.area_theoretical_mm2", "theoretical area", "mm²"),
    ("loihi.area_experimental_mm2", "experimental area", "mm²"),
    ("loihi.cores", "cores", ""),
)
NON_AXIS_COLUMNS = ("seed", "backend", "status")
MAX_GROUPS_PER_METRIC = 4
FAILED_COLOUR = "#C00000"
BACKEND_COLOURS = {"reference": "#0072B2", "loihi": "#D55E00", "loihi_float": "#009E73"}
_THETA = re.compile(r"^theta(\d+)$")


def draw_sweep(sweep, out_dir, fmt, report):
    if not sweep.rows:
        report.skip("sweep figures", "%s has no rows" % sweep.path)
        return
    axes = _axes(sweep)
    metrics = _metrics(sweep)
    tables = _paper_tables(sweep, report)
    varied = [a for a in axes if len(a.categories) >= 2]
    for a in axes:
        if len(a.categories) < 2:
            report.skip("metrics_%s, cpu_%s" % (a.short, a.short),
                        "axis %s has only one value (%s)" % (a.path, _shorten(a.categories[0] if a.categories else "none", 40)))
    if not axes:
        report.skip("sweep figures", "results.csv has no axis columns before 'seed'")
        return
    for a in varied:
        others = [b for b in varied if b is not a]
        report.guard("metrics_" + a.short, _metrics_figure, sweep, a, others, metrics, tables,
                     out_dir, fmt, report)
        report.guard("cpu_" + a.short, _cpu_figure, sweep, a, others, tables, out_dir, fmt, report)
        report.guard("loihi_" + a.short, _loihi_figure, sweep, a, others, tables, out_dir, fmt,
                     report)


# ---------------------------------------------------------------------------------------------
# Axes and metrics

class Axis:
    def __init__(self, path, short, values):
        self.path = path
        self.short = short
        self.values = values  # per row, the raw text
        seen = []
        for v in values:
            if v != "" and v not in seen:
                seen.append(v)
        self.categories = seen
        numeric = bool(seen) and all(is_number(v) for v in seen) and path != "model"
        if numeric and path.split(".")[-1] == "n_neurons" and all(float(v) > 0 for v in seen):
            self.kind = "log2"
        elif numeric:
            self.kind = "linear"
        else:
            self.kind = "category"
        self.tick_labels, self.removed = _category_labels(path, seen)

    def position(self, value):
        if value == "" or value is None:
            return None
        if self.kind == "category":
            return float(self.categories.index(value)) if value in self.categories else None
        x = to_number(value)
        return x if math.isfinite(x) else None

    @property
    def label(self):
        parts = self.path.split(".")
        if self.path == "model":
            return "model" + (" (%s)" % self.removed if self.removed else "")
        text = self.path
        if len(parts) == 3 and parts[0] == "ensembles":
            what = {"n_neurons": "neurons in %s", "intercepts": "intercepts of %s",
                    "max_rates": "maximum rates of %s", "radius": "radius of %s"}.get(parts[2])
            if what:
                text = what % parts[1]
        if len(parts) == 3 and parts[0] == "connections" and parts[2] == "transform":
            text = "transform of connection %s" % parts[1]
        extra = [x for x in (self.removed, "Hz" if parts[-1] == "max_rates" else "") if x]
        return text + (" (%s)" % ", ".join(extra) if extra else "")


def _short_name(path, taken):
    parts = path.split(".")
    if parts[0] in ("ensembles", "nodes", "connections", "probes", "metrics") and len(parts) > 1:
        parts = parts[1:]
    name = re.sub(r"[^A-Za-z0-9_-]+", "_", "_".join(parts)).strip("_") or "axis"
    base, i = name, 2
    while name in taken:
        name = "%s_%d" % (base, i)
        i += 1
    taken.add(name)
    return name


def _axes(sweep):
    meta_axes = sweep.meta.get("axes")
    if isinstance(meta_axes, list) and meta_axes and all(isinstance(a, str) for a in meta_axes):
        missing = [a for a in meta_axes if a not in sweep.header]
        if missing:
            raise PlotError("%s: sweep.json names axis '%s', which results.csv has no column for"
                            % (sweep.folder, missing[0]))
        paths = list(meta_axes)
    else:
        stop = next((i for i, h in enumerate(sweep.header) if h in NON_AXIS_COLUMNS),
                    len(sweep.header))
        paths = sweep.header[:stop]
    taken = set()
    return [Axis(p, _short_name(p, taken), sweep.column(p)) for p in paths]


def _metrics(sweep):
    fields = {f for f, _, _ in CONTROL_FIELDS}
    found = []
    for h in sweep.header:
        if "." in h:
            name, field = h.rsplit(".", 1)
            if field in fields and name != "loihi" and name not in found:
                found.append(name)
    meta = sweep.meta.get("metrics")
    if isinstance(meta, list) and meta and all(isinstance(m, str) for m in meta):
        return [m for m in meta if m in found] + [m for m in found if m not in meta]
    return found


def metric_colour(name, others):
    m = _THETA.match(name)
    if m:
        return style.link_colour(int(m.group(1)))
    if name == "theta":
        return style.link_colour(1)
    if name == "x":
        return style.CART_COLOUR
    i = others.index(name) if name in others else 0
    return style.OTHER_COLOURS[i % len(style.OTHER_COLOURS)]


def _metric_unit(sweep, name):
    units = sweep.meta.get("metric_units")
    if isinstance(units, dict) and isinstance(units.get(name), str):
        return units[name]
    if name == "theta" or _THETA.match(name):
        return "rad"
    if name == "x":
        return "m"
    return ""


def _control_unit(sweep):
    unit = sweep.meta.get("control_unit")
    return unit if isinstance(unit, str) and unit else "N"


def _shorten(text, width):
    return textwrap.shorten(str(text), width, placeholder="…")


def _category_labels(path, values):
    """Short one-line tick labels, and the text removed from every one (for the axis label).

    Model files: the name without folder and .yaml, without the words every name shares
    ("double_pendulum_spiking_lqr" -> "double pendulum", "_spiking_lqr" removed). YAML
    values: without braces, and without a leading word every value shares
    ("{uniform: [-0.5, 0.5]}" -> "[-0.5, 0.5]", "uniform" removed); "[0.2]" -> "0.2".
    """
    removed = ""
    if path == "model":
        stems = [model_stem(v) for v in values]
        tokens = [s.split("_") for s in stems]
        if len(stems) > 1:
            # Drop the tokens every name ends with (e.g. "_spiking_lqr") or starts with.
            suffix = 0
            while (all(len(t) > suffix + 1 for t in tokens)
                   and len({tuple(t[len(t) - suffix - 1:]) for t in tokens}) == 1):
                suffix += 1
            prefix = 0
            while (all(len(t) - suffix > prefix + 1 for t in tokens)
                   and len({tuple(t[:prefix + 1]) for t in tokens}) == 1):
                prefix += 1
            if suffix or prefix:
                parts = []
                if prefix:
                    parts.append("_".join(tokens[0][:prefix]) + "_…")
                if suffix:
                    parts.append("…_" + "_".join(tokens[0][len(tokens[0]) - suffix:]))
                removed = ", ".join(parts)
                stems = ["_".join(t[prefix:len(t) - suffix]) for t in tokens]
        labels = [s.replace("_", " ") for s in stems]
        if len(set(labels)) < len(labels):  # two files of the same name: keep their folders
            labels, removed = list(values), ""
    else:
        labels = [re.sub(r"\s+", " ", re.sub(r"[{}]", "", v).replace(": ", " ")).strip() or v
                  for v in values]
        heads = {lab.split(" ", 1)[0] for lab in labels}
        if (len(labels) > 1 and len(heads) == 1 and all(" " in lab for lab in labels)
                and re.match(r"^[A-Za-z_]+$", next(iter(heads)))):
            removed = next(iter(heads))
            labels = [lab.split(" ", 1)[1] for lab in labels]
        if all(re.match(r"^\[[^,\[\]]+\]$", lab) for lab in labels):
            labels = [lab[1:-1].strip() for lab in labels]
    return [_shorten(lab, 40) for lab in labels], removed


# ---------------------------------------------------------------------------------------------
# Paper tables

class PaperTable:
    def __init__(self, entry, path, header, rows):
        self.entry, self.path, self.header, self.rows = entry, path, header, rows
        self.key = entry["key"]
        self.axis = entry["axis"]
        self.label = entry.get("label") if isinstance(entry.get("label"), str) else None
        self.stem = os.path.splitext(os.path.basename(path))[0]


def _paper_tables(sweep, report):
    entries = sweep.meta.get("paper_tables") or []
    tables = []
    for i, e in enumerate(entries):
        where = "sweep.json paper_tables[%d]" % i
        if not isinstance(e, dict) or not all(isinstance(e.get(k), str) for k in ("file", "key", "axis")):
            raise PlotError("%s: %s must be an object with string keys file, key and axis"
                            % (os.path.join(sweep.folder, "sweep.json"), where))
        path = e["file"]
        if not os.path.isabs(path):
            candidates = [os.path.join(sweep.folder, path)]
            if sweep.spec:
                candidates.append(os.path.join(os.path.dirname(sweep.spec), path))
            path = next((c for c in candidates if os.path.isfile(c)), candidates[0])
        what = "paper overlay " + os.path.basename(path)
        if not os.path.isfile(path):
            report.skip(what, "missing file %s" % path)
            continue
        try:
            header, rows = read_table_csv(path)
        except PlotError as err:
            report.skip(what, str(err))
            continue
        if e["key"] not in header:
            report.skip(what, "%s has no key column '%s'" % (path, e["key"]))
            continue
        tables.append(PaperTable(e, path, header, rows))
    return tables


def _paper_points(table, axis, column, metric, first_metric):
    """(x positions, values) of a paper table for one panel, or None.

    * The table applies to the axis it names, and to the panel whose column it has: the
      results.csv column without its metric prefix (``iae`` for ``theta.iae``), or the same
      name for the CPU and loihi columns.
    * A table with a ``metric`` column applies row by row to that metric; an entry with a
      ``metric`` key to that one; otherwise to the sweep's first metric.
    * Rows whose ``status`` is not ``ok`` are left out.
    * Keys match by number on a numeric axis (every row is drawn, also keys the sweep did not
      run). On a categorical axis a key matches a category by its text, by a model file's name,
      through the entry's optional ``match`` object (axis value -> key), or by the numbers
      written in both (``{uniform: [-0.5, 0.5]}`` and ``-0.5 to 0.5``).
    """
    if table.axis != axis.path:
        return None
    field = column.split(".", 1)[1] if metric is not None else column
    if field not in table.header:
        return None
    if metric is not None:
        wanted = table.entry.get("metric")
        if isinstance(wanted, str):
            if wanted != metric:
                return None
        elif "metric" not in table.header and metric != first_metric:
            return None
    match = table.entry.get("match") if isinstance(table.entry.get("match"), dict) else {}
    xs, ys = [], []
    for row in table.rows:
        if metric is not None and "metric" in table.header and row.get("metric") != metric:
            continue
        if "status" in table.header and row.get("status", "ok") not in ("ok", ""):
            continue
        y = to_number(row.get(field))
        if not math.isfinite(y):
            continue
        key = row.get(table.key, "")
        if axis.kind == "category":
            x = None
            for i, cat in enumerate(axis.categories):
                if (key == cat or str(match.get(cat, "\0")) == key
                        or (axis.path == "model" and model_stem(cat) == model_stem(key))
                        or (numbers_in(key) and numbers_in(key) == numbers_in(cat))):
                    x = float(i)
                    break
        else:
            x = to_number(key)
            if not math.isfinite(x) or (axis.kind == "log2" and x <= 0):
                x = None
        if x is not None:
            xs.append(x)
            ys.append(y)
    return (np.array(xs), np.array(ys)) if xs else None


# ---------------------------------------------------------------------------------------------
# Drawing

class Group:
    def __init__(self, label, colour, line, rows, dodge=0.0):
        self.label, self.colour, self.line, self.rows = label, colour, line, rows
        self.dodge = dodge  # horizontal offset on a categorical axis, so markers do not hide


def _dodge(i, n):
    return 0.0 if n <= 1 else (i - (n - 1) / 2.0) * min(0.12, 0.5 / n)


SUBSET_MARKERS = ("o", "s", "^", "D", "v", "P")
SUBSET_FILLS = ("full", "none", "left", "bottom", "right", "top")


def _mark_subset(line, k, axis):
    """Tell apart the combinations of the other axes. With lines, the line style stays the
    backend's and the marker shape is the combination's; on the model axis (markers only),
    the marker shape stays the backend's and its filling is the combination's."""
    if axis.path == "model":
        line["fillstyle"] = SUBSET_FILLS[k % len(SUBSET_FILLS)]
    else:
        line["marker"] = SUBSET_MARKERS[k % len(SUBSET_MARKERS)]


def _has_values(sweep, rows, columns):
    return any(math.isfinite(to_number(sweep.rows[r].get(c, ""))) for r in rows for c in columns)


def _failed(row):
    return row.get("status", "ok") != "ok"


def _other_groups(sweep, others, rows):
    """Row subsets for each combination of the other varied axes, or one subset (averaged)."""
    combos = []
    for r in rows:
        key = tuple(sweep.rows[r].get(b.path, "") for b in others)
        if key not in combos:
            combos.append(key)
    if len(combos) <= 1 or len(combos) > MAX_GROUPS_PER_METRIC:
        return [("", rows)], len(combos) > MAX_GROUPS_PER_METRIC
    out = []
    for key in combos:
        label = ", ".join("%s=%s" % (b.path.split(".")[-1], _shorten(b.tick_labels[b.categories.index(k)]
                                                       if k in b.categories else k, 18))
                          for b, k in zip(others, key))
        out.append((label, [r for r in rows if tuple(sweep.rows[r].get(b.path, "") for b in others) == key]))
    return out, False


def _backends(sweep, rows):
    seen = []
    for r in rows:
        b = sweep.rows[r].get("backend", "") or "reference"
        if b not in seen:
            seen.append(b)
    return seen


def _series(sweep, axis, column, rows):
    """Positions, means, lows, highs over the ok rows of a group (seeds averaged)."""
    points = {}
    for r in rows:
        row = sweep.rows[r]
        if _failed(row):
            continue
        x = axis.position(row.get(axis.path, ""))
        y = to_number(row.get(column, ""))
        if x is None:
            continue
        points.setdefault(x, []).append(y)
    xs = sorted(points)
    mean, lo, hi = [], [], []
    for x in xs:
        ys = [y for y in points[x] if math.isfinite(y)]
        mean.append(float(np.mean(ys)) if ys else math.nan)
        lo.append(min(ys) if ys else math.nan)
        hi.append(max(ys) if ys else math.nan)
    return np.array(xs, dtype=float), np.array(mean), np.array(lo), np.array(hi)


def _failed_positions(sweep, axis, rows):
    xs = set()
    for r in rows:
        if _failed(sweep.rows[r]):
            x = axis.position(sweep.rows[r].get(axis.path, ""))
            if x is not None:
                xs.add(x)
    return sorted(xs)


def _format_x(ax, axis, narrow):
    if axis.kind == "category":
        n = len(axis.categories)
        ax.set_xticks(range(n))
        ax.set_xlim(-0.5, n - 0.5)
        room = (36 if narrow else 80) / max(n, 1)  # characters per category at 8 pt
        wrapped = ["\n".join(textwrap.wrap(lab, max(int(room), 6), break_long_words=False,
                                           break_on_hyphens=False)) for lab in axis.tick_labels]
        lines = [w.split("\n") for w in wrapped]
        if all(len(ls) <= 2 and max(len(x) for x in ls) <= room for ls in lines):
            ax.set_xticklabels(wrapped)
        else:
            # A rotated label needs about its height / sin(angle) of width: 35 degrees while
            # there is room, steeper for many categories.
            angle = 35 if room >= 6 else (60 if room >= 3 else 90)
            ax.set_xticklabels(axis.tick_labels, rotation=angle, ha="right" if angle < 90 else "center",
                               rotation_mode="anchor" if angle < 90 else "default")
        ax.grid(False, axis="x")
        return
    values = sorted(float(v) for v in axis.categories)
    if axis.kind == "log2":
        ax.set_xscale("log", base=2)
        ax.xaxis.set_major_locator(FixedLocator(values))
        ax.xaxis.set_minor_locator(NullLocator())
        max_labels = 6 if narrow else 11
        step = int(math.ceil(len(values) / max_labels))
        shown = set(values[::step])
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: "%g" % v if v in shown else ""))
        lo, hi = values[0], values[-1]
        ax.set_xlim(lo / 2 ** 0.35, hi * 2 ** 0.35)


def _auto_log_y(ax, values):
    """A log y axis for positive values spanning more than two decades; otherwise a linear
    one whose tick labels are scaled by a power of ten when the values are tiny or huge.
    Returns the text to append to the axis label (e.g. " ×10⁻³") or ""."""
    v = np.array([x for x in values if math.isfinite(x)])
    if len(v) >= 2 and np.all(v > 0) and v.max() / v.min() > 100:
        ax.set_yscale("log")
        return ""
    top = float(np.abs(v).max()) if len(v) else 0.0
    if top == 0.0:
        return ""
    k = int(math.floor(math.log10(top)))
    if -2 <= k <= 3:
        return ""
    scale = 10.0 ** k
    ax.yaxis.set_major_formatter(FuncFormatter(lambda y, _: "%g" % round(y / scale, 6)))
    return r"$\times 10^{%d}$" % k


def _draw_panel(ax, sweep, axis, items, paper, failed_rows, failed_at_value=False):
    """One panel: a line per (column, group), the paper's points as (marker index, (x, y)),
    and a red x where a row failed: at the bottom (its metrics are partial), or with
    ``failed_at_value`` at its own value (a cost measured all the same, e.g. an area).
    Returns the values drawn."""
    values = []
    for column, g in items:
        if column not in sweep.header:
            continue
        xs, mean, lo, hi = _series(sweep, axis, column, g.rows)
        if len(xs) == 0 or not np.any(np.isfinite(mean)):
            continue
        if axis.kind == "category":
            xs = xs + g.dodge
        ls = "none" if axis.path == "model" else g.line["linestyle"]
        ax.plot(xs, mean, linestyle=ls, marker=g.line["marker"], color=g.colour,
                markersize=4 if axis.path != "model" else 5, linewidth=1.1,
                fillstyle=g.line.get("fillstyle", "full"))
        spread = np.isfinite(lo) & (hi > lo)
        if np.any(spread):
            ax.errorbar(xs[spread], mean[spread],
                        yerr=[mean[spread] - lo[spread], hi[spread] - mean[spread]],
                        fmt="none", ecolor=g.colour, elinewidth=0.8, capsize=2)
        values.extend(v for v in np.concatenate([lo, hi]) if math.isfinite(v))
    for k, (px, py) in paper:
        ax.plot(px, py, linestyle="none", marker=style.PAPER_MARKERS[k % len(style.PAPER_MARKERS)],
                markerfacecolor="none", markeredgecolor=style.PAPER_COLOUR, markersize=5,
                markeredgewidth=0.9, zorder=4)
        values.extend(float(v) for v in py)
    bottom = set(_failed_positions(sweep, axis, failed_rows))
    if failed_at_value:
        columns = {c for c, _ in items}
        fx, fy = [], []
        for r in failed_rows:
            row = sweep.rows[r]
            if not _failed(row):
                continue
            x = axis.position(row.get(axis.path, ""))
            for c in columns:
                y = to_number(row.get(c, ""))
                if x is not None and math.isfinite(y):
                    fx.append(x)
                    fy.append(y)
        if fx:
            ax.plot(fx, fy, linestyle="none", marker="x", color=FAILED_COLOUR, markersize=6,
                    markeredgewidth=1.4, zorder=5)
            values.extend(fy)
            bottom -= set(fx)
    if bottom:
        bx = sorted(bottom)
        ax.plot(bx, [0.04] * len(bx), linestyle="none", marker="x", color=FAILED_COLOUR,
                markersize=6, markeredgewidth=1.4, transform=ax.get_xaxis_transform(),
                clip_on=False, zorder=5)
    if not values:
        ax.text(0.5, 0.5, "no values", transform=ax.transAxes, ha="center", va="center",
                color="0.5")
    _format_x(ax, axis, narrow=True)
    scale = _auto_log_y(ax, values)
    if bottom and values:
        # Room below the data for the failed-row marks.
        ax.relim()
        ax.autoscale_view()
        lo, hi = ax.get_ylim()
        if ax.get_yscale() == "log" and lo > 0:
            ax.set_ylim(lo / (hi / lo) ** 0.1, hi)
        else:
            ax.set_ylim(lo - 0.1 * (hi - lo), hi)
    return scale


def _legend_handles(groups, paper_labels, any_failed, model_axis, failed_label):
    handles = []
    for g in groups:
        handles.append(Line2D([], [], color=g.colour, marker=g.line["marker"],
                              markersize=4 if not model_axis else 5,
                              fillstyle=g.line.get("fillstyle", "full"),
                              linestyle="none" if model_axis else g.line["linestyle"], label=g.label))
    for k, label in enumerate(paper_labels):
        handles.append(Line2D([], [], linestyle="none", marker=style.PAPER_MARKERS[k % len(style.PAPER_MARKERS)],
                              markerfacecolor="none", markeredgecolor=style.PAPER_COLOUR,
                              markersize=5, label=label))
    if any_failed:
        handles.append(Line2D([], [], linestyle="none", marker="x", color=FAILED_COLOUR,
                              markersize=6, markeredgewidth=1.4, label=failed_label))
    return handles


def _paper_label(table, tables_in_figure):
    if table.label:
        return table.label
    return "paper" if len(tables_in_figure) == 1 else "paper (%s)" % table.stem


def _panel_grid(fig, n, cols):
    """n panel axes in a grid of `cols`, and an axes for the legend (an empty cell or a row)."""
    rows = int(math.ceil(n / cols))
    if rows * cols > n:
        gs = fig.add_gridspec(rows, cols)
        axes = [fig.add_subplot(gs[i // cols, i % cols]) for i in range(n)]
        legend_ax = fig.add_subplot(gs[rows - 1, n % cols:])
    else:
        gs = fig.add_gridspec(rows + 1, cols, height_ratios=[1.0] * rows + [0.28])
        axes = [fig.add_subplot(gs[i // cols, i % cols]) for i in range(n)]
        legend_ax = fig.add_subplot(gs[rows, :])
    legend_ax.axis("off")
    return axes, legend_ax


def _place_legend(legend_ax, handles, wide_cell):
    if not handles:
        return
    ncol = 1 if not wide_cell else min(len(handles), 4)
    if not wide_cell and len(handles) > 18:
        ncol = 2
    legend_ax.legend(handles=handles, loc="center", ncol=ncol, frameon=False,
                     handlelength=2.2, borderaxespad=0.0)


def _rows_for(sweep, backends=None):
    return [i for i, r in enumerate(sweep.rows)
            if backends is None or (r.get("backend", "") or "reference") in backends]


def _summary_title(fig, sweep, what, axis, averaged, others):
    text = "%s: %s against %s" % (sweep.title, what, axis.label)
    if averaged:
        text += " (averaged over %s)" % ", ".join(b.short for b in others)
    fig.suptitle(text)


def _metrics_figure(sweep, axis, others, metrics, tables, out_dir, fmt, report):
    stem = "metrics_" + axis.short
    if not metrics:
        report.skip(stem, "results.csv has no control metric columns")
        return
    rows = _rows_for(sweep)
    backends = _backends(sweep, rows)
    unknown = [b for b in backends if b not in style.BACKEND_STYLES]
    other_names = [m for m in metrics if not (m in ("theta", "x") or _THETA.match(m))]
    subsets, averaged = _other_groups(sweep, others, rows)
    groups = []
    for m in metrics:
        for b in backends:
            for k, (olabel, subset) in enumerate(subsets):
                sub = [r for r in subset if (sweep.rows[r].get("backend", "") or "reference") == b]
                if not sub:
                    continue
                if not _has_values(sweep, sub, [m + "." + f for f, _, _ in CONTROL_FIELDS]):
                    continue  # e.g. theta2 in the rows of a one-link model
                line = dict(style.backend_style(b, unknown))
                colour = metric_colour(m, other_names)
                if len(subsets) > 1:
                    _mark_subset(line, k, axis)
                label = m + ", " + b
                label += (", " + olabel) if olabel else ""
                groups.append((m, Group(label, colour, line, sub)))
    for i, (_, g) in enumerate(groups):
        g.dodge = _dodge(i, len(groups))
    fig = style.new_figure("wide")
    panels, legend_ax = _panel_grid(fig, len(CONTROL_FIELDS), 4)
    first = metrics[0]
    used_tables = []
    per_panel = []
    for ax, (field, label, unit) in zip(panels, CONTROL_FIELDS):
        paper = []
        for m in metrics:
            for t in tables:
                pts = _paper_points(t, axis, m + "." + field, m, first)
                if pts is not None:
                    paper.append((t, pts))
                    if t not in used_tables:
                        used_tables.append(t)
        per_panel.append((ax, field, label, unit, paper))
    for ax, field, label, unit, paper in per_panel:
        items = [(m + "." + field, g) for m, g in groups]
        scale = _draw_panel(ax, sweep, axis, items,
                            [(used_tables.index(t), pts) for t, pts in paper], rows)
        units = _field_units(sweep, metrics, unit)
        ax.set_ylabel(_unit_label(label, units, scale))
        ax.set_xlabel(axis.label if axis.path != "model" else "")
    any_failed = any(_failed(sweep.rows[r]) for r in rows)
    paper_labels = [_paper_label(t, used_tables) for t in used_tables]
    handles = _legend_handles([g for _, g in groups], paper_labels, any_failed, axis.path == "model",
                              "failed run (metrics left out)")
    _place_legend(legend_ax, handles, wide_cell=False)
    _summary_title(fig, sweep, "control metrics", axis, averaged, others)
    _note_overlays(report, stem, used_tables)
    report.wrote(style.save(fig, out_dir, stem, fmt))


def _unit_label(label, unit, scale):
    """'IAE (rad·s)', or with tick labels scaled: 'SSE (×10⁻³ rad)'."""
    inside = " ".join(x for x in (scale, unit) if x)
    return label + (" (%s)" % inside if inside else "")


def _field_units(sweep, metrics, template):
    if "{s}" not in template and "{c}" not in template:
        return template
    if "{c}" in template:
        return template.replace("{c}", _control_unit(sweep))
    by_unit = {}
    for m in metrics:
        by_unit.setdefault(_metric_unit(sweep, m), []).append(m)
    filled = {u: (template.replace("{s}", u) if u else template.replace("{s}·", "").replace("{s}", ""))
              for u in by_unit}
    if len(by_unit) == 1:
        return next(iter(filled.values()))
    return "; ".join("%s: %s" % (",".join(ms), filled[u]) for u, ms in by_unit.items())


def _column_figure(sweep, axis, others, tables, columns, rows, stem, what, kind, cols,
                   out_dir, fmt, report):
    present = [(c, lab, unit) for c, lab, unit in columns if sweep.has_values(c)]
    if not present:
        return False
    backends = _backends(sweep, rows)
    unknown = [b for b in backends if b not in style.BACKEND_STYLES]
    subsets, averaged = _other_groups(sweep, others, rows)
    groups = []
    k = 0
    for b in backends:
        for j, (olabel, subset) in enumerate(subsets):
            sub = [r for r in subset if (sweep.rows[r].get("backend", "") or "reference") == b]
            if not sub or not _has_values(sweep, sub, [c for c, _, _ in present]):
                continue
            # Colour: the backend (or, with other axes, the combination); line: the backend.
            colour = (BACKEND_COLOURS.get(b, style.OTHER_COLOURS[k % len(style.OTHER_COLOURS)])
                      if len(subsets) == 1 else style.OTHER_COLOURS[j % len(style.OTHER_COLOURS)])
            line = dict(style.backend_style(b, unknown))
            if len(subsets) > 1:
                _mark_subset(line, j, axis)
            label = b + ((", " + olabel) if olabel else "")
            groups.append(Group(label, colour, line, sub))
            k += 1
    for i, g in enumerate(groups):
        g.dodge = _dodge(i, len(groups))
    fig = style.new_figure(kind)
    panels, legend_ax = _panel_grid(fig, len(present), cols)
    used = []
    for ax, (column, label, unit) in zip(panels, present):
        paper = []
        for t in tables:
            pts = _paper_points(t, axis, column, None, None)
            if pts is not None:
                if t not in used:
                    used.append(t)
                paper.append((t, pts))
        scale = _draw_panel(ax, sweep, axis, [(column, g) for g in groups],
                            [(used.index(t), pts) for t, pts in paper], rows,
                            failed_at_value=True)
        if column == "loihi.cores":
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylabel(_unit_label(label, unit, scale))
        ax.set_xlabel(axis.label if axis.path != "model" else "")
    any_failed = any(_failed(sweep.rows[r]) for r in rows)
    handles = _legend_handles(groups, [_paper_label(t, used) for t in used], any_failed,
                              axis.path == "model", "failed run (not in the lines)")
    _place_legend(legend_ax, handles, wide_cell=len(present) % cols == 0 or cols - len(present) % cols > 1)
    _summary_title(fig, sweep, what, axis, averaged, others)
    _note_overlays(report, stem, used)
    report.wrote(style.save(fig, out_dir, stem, fmt))
    return True


def _note_overlays(report, stem, tables):
    if tables:
        report.note("%s: the paper's values from %s" % (
            stem, ", ".join(os.path.basename(t.path) for t in tables)))


def _cpu_figure(sweep, axis, others, tables, out_dir, fmt, report):
    stem = "cpu_" + axis.short
    if not _column_figure(sweep, axis, others, tables, CPU_COLUMNS, _rows_for(sweep), stem,
                          "CPU figures", "wide", 3, out_dir, fmt, report):
        report.skip(stem, "results.csv has no CPU columns with values")


def _loihi_figure(sweep, axis, others, tables, out_dir, fmt, report):
    stem = "loihi_" + axis.short
    rows = [i for i, r in enumerate(sweep.rows) if (r.get("backend", "") or "").startswith("loihi")]
    if not rows:
        return  # Not a loihi sweep: nothing to say.
    if not _column_figure(sweep, axis, others, tables, LOIHI_COLUMNS, rows, stem,
                          "Loihi energy and area", "standard", 2, out_dir, fmt, report):
        report.skip(stem, "the loihi rows have no loihi.* values")
