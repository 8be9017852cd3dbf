"""The figures of one run folder (`nefsim run MODEL.yaml --out DIR`).

File names (in OUT, each ``<name>.<fmt>``; all 7 x 5 in, see style.py):

* ``states``: the cart position x (m) on top, every link angle theta_i (rad) below, over time.
  With several plant state probes: ``states_<probe>``.
* ``control_<spikes probe>`` per spikes probe, or ``control`` when there is none: the control
  force (a metric's ``control`` probe, labelled with its plant's input, e.g. F in N) above a
  spike raster of the probe's ensemble (at most 64 neurons, evenly spaced). When the whole run
  would make the raster unreadable (over 20 s, or a tenth of the rows with more than ~250
  spikes), the raster and a second force panel show the first window that is readable, and
  the top panel shades it on the whole run.
* ``tuning_<ensemble>``: the ensemble's tuning curves (at most 64 neurons).
* ``phase``: each link angle against the cart position, one panel per link, start and end
  marked (``phase_<probe>`` with several plant state probes).
* ``weights_<probe>`` per weights probe: the learned decoders over time (at most 32 entries)
  above the norm of each output row. The matrix's shape comes from probe_info ``shape``
  ([rows, cols]); without it, from the one ensemble size that divides the probe's size.
* ``signals``: every other probe (decoded values, node outputs, voltages) over time.

A figure that cannot be drawn is reported with its reason; so is a panel left out.
"""

import math
import re
import textwrap

import numpy as np

from . import style
from .loaders import read_tuning

MAX_RASTER_NEURONS = 64
MAX_TUNING_CURVES = 64
MAX_WEIGHT_LINES = 32
MAX_SIGNAL_PANELS = 6
MAX_SIGNAL_LINES = 8
# A raster row stays readable up to about this many spikes over the window (the raster is
# about 900 px wide at 150 dpi); the busiest tenth of the rows may exceed it.
MAX_EVENTS_PER_ROW = 250
MAX_RASTER_WINDOW = 20.0
RASTER_WINDOWS = (20.0, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01)

_THETA = re.compile(r"^theta(\d+)$")
_INDEX = re.compile(r"\[(\d+)\]\s*$")


def draw_run(run, out_dir, fmt, report):
    plant_probes = _plant_state_probes(run)
    report.guard("states", _states, run, plant_probes, out_dir, fmt, report)
    found = []
    report.guard("control force", lambda: found.append(_control_force(run, report)))
    force = found[0] if found else None
    report.guard("control", _control, run, force, out_dir, fmt, report)
    report.guard("tuning", _tuning, run, out_dir, fmt, report)
    report.guard("phase", _phase, run, plant_probes, out_dir, fmt, report)
    report.guard("weights", _weights, run, out_dir, fmt, report)
    report.guard("signals", _signals, run, plant_probes, force, out_dir, fmt, report)


# ---------------------------------------------------------------------------------------------
# Helpers

def subsample(n, k):
    """At most k of n indices, evenly spaced, always including the first and the last."""
    if n <= k:
        return list(range(n))
    return sorted(set(int(round(i)) for i in np.linspace(0, n - 1, k)))


def _strip_slice(target):
    return re.sub(r"\[.*\]$", "", str(target or "")).strip()


def _title(fig, run, what):
    text = "%s: %s" % (run.model_stem, what)
    if run.status != "ok":
        text += "\n" + textwrap.shorten("run " + run.status, 110, placeholder=" ...")
    fig.suptitle(text)


def _with_unit(label, unit):
    return "%s (%s)" % (label, unit) if unit else label


def _math_label(label):
    """theta1 -> $\\theta_1$; other labels as they are."""
    m = _THETA.match(label)
    if m:
        return r"$\theta_{%s}$" % m.group(1)
    if label == "x":
        return "$x$"
    return label


def _time_axis(ax, t, label=True):
    if len(t):
        lo, hi = float(min(0.0, t[0])), float(t[-1])
        if hi > lo:
            ax.set_xlim(lo, hi)
    if label:
        ax.set_xlabel("time (s)")


def _plant_state_probes(run):
    """[(probe, plant node, labels, units)] for each probe of a plant's output."""
    found = []
    for name, info in run.probe_info.items():
        node = _strip_slice(info.get("target"))
        if node in run.plants and info.get("attr", "output") == "output":
            plant = run.plants.get(node) or {}
            labels = info.get("labels") or plant.get("state") or []
            units = info.get("units") or plant.get("state_units") or []
            found.append((name, node, [str(x) for x in labels], [str(u) for u in units]))
    return found


def _no_plant_reason(run):
    if not run.probe_info and run.probes:
        return "summary.json has no probe_info (written by an older nefsim)"
    if not run.plants:
        return "no plant"
    return "no probe records a plant's state (plants: %s)" % ", ".join(sorted(run.plants))


def _unit(units, i):
    return units[i] if i < len(units) else ""


def _state_columns(labels):
    cart = labels.index("x") if "x" in labels else None
    links = []
    for i, lab in enumerate(labels):
        m = _THETA.match(lab)
        if m:
            links.append((int(m.group(1)), i))
    return cart, sorted(links)


def _probe_columns(run, name, report, what):
    """The value columns of a probe's file (its header without t); None (reported) when missing."""
    header = run.probe_header(name)
    if header is None:
        report.skip(what, "missing probe file %s" % run.probe_path(name))
        return None
    return header[1:]


def _read_probe(run, name, report, what, columns=None):
    series = run.read_probe(name, columns)
    if series is None:
        report.skip(what, "missing probe file %s" % run.probe_path(name))
        return None
    if len(series[0]) == 0:
        report.skip(what, "probe '%s' has no samples (%s)" % (name, run.probe_path(name)))
        return None
    return series


# ---------------------------------------------------------------------------------------------
# states

def _plant_states(run, plant_probes, what, report, missing):
    """Yields (stem, node, units, cart, links, t, v) for each plant-state probe a figure can
    draw; `missing(cart, links)` says what a state lacks for the figure (None: nothing), and
    every probe that cannot be drawn is reported as skipped."""
    if not plant_probes:
        report.skip(what, _no_plant_reason(run))
        return
    for name, node, labels, units in plant_probes:
        stem = what if len(plant_probes) == 1 else what + "_" + name
        cart, links = _state_columns(labels)
        lacks = missing(cart, links)
        if lacks:
            report.skip(stem, "the state of '%s' has no %s" % (node, lacks))
            continue
        series = _read_probe(run, name, report, stem)
        if series is not None:
            yield (stem, node, units, cart, links) + tuple(series)


def _states(run, plant_probes, out_dir, fmt, report):
    def missing(cart, links):
        return "cart position x or link angle theta<i>" if cart is None and not links else None

    for stem, node, units, cart, links, t, v in _plant_states(run, plant_probes, "states", report, missing):
        fig = style.new_figure()
        rows = (1 if cart is not None else 0) + (1 if links else 0)
        axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
        k = 0
        if cart is not None:
            ax = axes[k]
            k += 1
            ax.plot(t, v[:, cart], color=style.CART_COLOUR, label="cart position $x$")
            ax.set_ylabel(_with_unit("cart position $x$", _unit(units, cart)))
            ax.axhline(0.0, color="0.6", linewidth=0.6, zorder=1)
            ax.legend(loc="upper right")
        if links:
            ax = axes[k]
            for link, col in links:
                ax.plot(t, v[:, col], color=style.link_colour(link),
                        label=r"link %d, $\theta_{%d}$" % (link, link))
            unit = _unit(units, links[0][1])
            ax.set_ylabel(_with_unit("link angle" + ("s" if len(links) > 1 else "")
                                     + r" $\theta_i$", unit))
            ax.axhline(0.0, color="0.6", linewidth=0.6, zorder=1)
            ax.legend(loc="upper right", ncol=min(len(links), 4))
        for ax in axes:
            _time_axis(ax, t, label=ax is axes[-1])
        _title(fig, run, "state of %s over time" % node)
        report.wrote(style.save(fig, out_dir, stem, fmt))


# ---------------------------------------------------------------------------------------------
# control force and spike raster

class _Force:
    def __init__(self, probe, index, label, unit):
        self.probe, self.index, self.label, self.unit = probe, index, label, unit
        self.series = None


def _control_force(run, report):
    """The control force named by the first metric with a control probe, or None."""
    for spec in run.metric_specs:
        probe = spec.get("control")
        if not isinstance(probe, str) or not probe:
            continue
        index = spec.get("control_index", 0)
        index = int(index) if isinstance(index, (int, float)) else 0
        label, unit = "control", ""
        signal_info = run.probe_info.get(spec.get("signal"), {})
        plant = run.plants.get(_strip_slice(signal_info.get("target")))
        if isinstance(plant, dict) and plant.get("input"):
            inputs = plant.get("input") or []
            iunits = plant.get("input_units") or []
            j = index if index < len(inputs) else 0
            label = "force " + str(inputs[j]) if str(inputs[j]) == "F" else str(inputs[j])
            unit = str(iunits[j]) if j < len(iunits) else ""
        else:
            info = run.probe_info.get(probe, {})
            labels, units = info.get("labels") or [], info.get("units") or []
            if index < len(labels):
                label = str(labels[index])
            if index < len(units):
                unit = str(units[index])
        force = _Force(probe, index, label, unit)
        size = run.probe_info.get(probe, {}).get("size")
        if isinstance(size, int) and index >= size:
            report.skip("control force", "metric '%s' names value %d of probe '%s', which has %d"
                        % (spec.get("name"), index, probe, size))
            return None
        series = _read_probe(run, probe, report, "control force", [index])
        if series is None:
            return None
        force.series = (series[0], series[1][:, 0])
        return force
    report.skip("control force", "no metric names a control probe")
    return None


def _force_label(force):
    if force.label.startswith("force "):
        sym = force.label[len("force "):]
        return _with_unit("force $%s$" % sym, force.unit)
    return _with_unit(force.label, force.unit)


def _plot_force(ax, force, t_window=None):
    t, f = force.series
    if t_window is not None:
        keep = (t >= t_window[0]) & (t <= t_window[1])
        t, f = t[keep], f[keep]
    ax.plot(t, f, color=style.FORCE_COLOUR, linewidth=1.0)
    ax.axhline(0.0, color="0.6", linewidth=0.6, zorder=1)
    ax.set_ylabel(_force_label(force))


def _spike_probes(run):
    return [(name, info) for name, info in run.probe_info.items() if info.get("attr") == "spikes"]


def _control(run, force, out_dir, fmt, report):
    spikes = _spike_probes(run)
    if not spikes:
        report.skip("spike raster", "no spikes probe" if run.probe_info or not run.probes
                    else "summary.json has no probe_info (written by an older nefsim)")
        if force is None:
            return
        fig = style.new_figure()
        ax = fig.subplots()
        _plot_force(ax, force)
        _time_axis(ax, force.series[0])
        _title(fig, run, "control force over time")
        report.wrote(style.save(fig, out_dir, "control", fmt))
        return
    for name, info in spikes:
        _control_with_raster(run, force, name, info, out_dir, fmt, report)


def _raster_window(t, events, duration):
    """The window [t0, t0 + w] of the raster: the whole run if readable, else the first
    readable one of RASTER_WINDOWS. Returns (t0, t1, zoomed)."""
    t0 = float(min(0.0, t[0])) if len(t) else 0.0
    t_end = float(t[-1]) if len(t) else duration
    total = t_end - t0
    def per_row(w):
        # The busy rows decide: the 90th percentile of the rows' spike counts in the window.
        counts = [int(np.count_nonzero(e <= t0 + w)) for e in events] or [0]
        return float(np.percentile(counts, 90))

    if total <= MAX_RASTER_WINDOW and per_row(total) <= MAX_EVENTS_PER_ROW:
        return t0, t_end, False
    for w in RASTER_WINDOWS:
        if w < total and per_row(w) <= MAX_EVENTS_PER_ROW:
            return t0, t0 + w, True
    return t0, t0 + RASTER_WINDOWS[-1], True


def _control_with_raster(run, force, name, info, out_dir, fmt, report):
    stem = "control_" + name
    columns = _probe_columns(run, name, report, stem)
    if columns is None:
        return
    size = len(columns)
    labels = info.get("labels") or columns
    if size <= 0:
        report.skip(stem, "probe '%s' has no neurons" % name)
        return
    chosen = subsample(size, MAX_RASTER_NEURONS)
    series = _read_probe(run, name, report, stem, chosen)
    if series is None:
        return
    t, v = series
    ids = []
    for k, col in enumerate(chosen):
        m = _INDEX.search(str(labels[col])) if col < len(labels) else None
        ids.append(int(m.group(1)) if m else col)
    events = [t[v[:, k] != 0] for k in range(len(chosen))]
    ensemble = info.get("ensemble") or _strip_slice(info.get("target")).replace(".neurons", "")
    ens = run.ensembles.get(ensemble) if isinstance(run.ensembles.get(ensemble), dict) else {}
    n_total = ens.get("n_neurons") if isinstance(ens.get("n_neurons"), int) else size
    t0, t1, zoomed = _raster_window(t, events, float(run.summary.get("simulated_seconds") or 0))

    fig = style.new_figure()
    if force is not None and zoomed:
        axes = fig.subplots(3, 1, gridspec_kw={"height_ratios": [1.0, 1.0, 1.7]})
        ax_full, ax_force, ax_raster = axes
        ax_force.sharex(ax_raster)
        _plot_force(ax_full, force)
        ax_full.axvspan(t0, t1, color="0.85", zorder=0, linewidth=0)
        _time_axis(ax_full, force.series[0])
        ax_full.set_xlabel("time (s); shaded: the window below", labelpad=1)
        _plot_force(ax_force, force, (t0, t1))
        ax_force.tick_params(labelbottom=False)
    elif force is not None:
        ax_force, ax_raster = fig.subplots(2, 1, sharex=True,
                                           gridspec_kw={"height_ratios": [1.0, 1.5]})
        _plot_force(ax_force, force)
        ax_force.tick_params(labelbottom=False)
    else:
        ax_raster = fig.subplots()

    # One evenly spaced row per shown neuron; the ticks name the neurons' indices.
    rows = np.arange(len(ids))
    ax_raster.eventplot([e[(e >= t0) & (e <= t1)] for e in events], lineoffsets=rows,
                        linelengths=0.8, linewidths=0.6, colors=style.SPIKE_COLOUR)
    ax_raster.set_xlim(t0, t1)
    ax_raster.set_ylim(-0.6, len(ids) - 0.4)
    ax_raster.grid(False, axis="y")
    ticks = subsample(len(ids), 8) if len(ids) > 8 else list(rows)
    ax_raster.set_yticks(ticks)
    ax_raster.set_yticklabels([str(ids[i]) for i in ticks])
    shown = "neuron" if len(chosen) == n_total else "neuron (%d of %d)" % (len(chosen), n_total)
    ax_raster.set_ylabel(shown)
    ax_raster.set_xlabel("time (s)")
    if zoomed:
        ax_raster.set_title("spikes of %s, first %s s of %s s" % (
            ensemble, _fmt_seconds(t1 - t0), _fmt_seconds(float(t[-1]) - t0)), loc="left")
        report.note("%s: raster of the first %s s (the whole run is too dense to read)"
                    % (stem, _fmt_seconds(t1 - t0)))
    else:
        ax_raster.set_title("spikes of %s" % ensemble, loc="left")
    if len(chosen) < n_total:
        report.note("%s: %d of %d neurons of %s shown" % (stem, len(chosen), n_total, ensemble))
    what = "control force and spikes" if force is not None else "spikes"
    _title(fig, run, what)
    report.wrote(style.save(fig, out_dir, stem, fmt))


def _power_of_ten(values):
    """(scale, label suffix) that brings the values near 1, e.g. (1e-4, " (×10⁻⁴)")."""
    v = np.abs(np.asarray(values, dtype=float))
    v = v[np.isfinite(v)]
    top = float(v.max()) if v.size else 0.0
    if top == 0.0:
        return 1.0, ""
    k = int(math.floor(math.log10(top)))
    if -2 <= k <= 3:
        return 1.0, ""
    return 10.0 ** k, r" ($\times 10^{%d}$)" % k


def _fmt_seconds(s):
    return ("%.3g" % s) if s < 100 else ("%.0f" % s)


# ---------------------------------------------------------------------------------------------
# tuning curves

def _neuron_kind(ens):
    neuron = str(ens.get("neuron") or "")
    kind = neuron.split("(", 1)[0].strip()
    return kind.upper() if kind in ("lif", "alif") else kind.replace("_", " ")


def _tuning(run, out_dir, fmt, report):
    if not run.tuning:
        report.skip("tuning", "no ensembles" if not run.ensembles
                    else "summary.json lists no tuning curves")
        return
    for ensemble in run.tuning:
        stem = "tuning_" + ensemble
        data, path = read_tuning(run, ensemble)
        if data is None:
            report.skip(stem, "missing file %s" % path)
            continue
        x, rates, labels = data
        if len(x) == 0 or rates.shape[1] == 0:
            report.skip(stem, "%s has no curves" % path)
            continue
        entry = run.tuning.get(ensemble) if isinstance(run.tuning.get(ensemble), dict) else {}
        ens = run.ensembles.get(ensemble) if isinstance(run.ensembles.get(ensemble), dict) else {}
        n_total = ens.get("n_neurons") if isinstance(ens.get("n_neurons"), int) else rates.shape[1]
        chosen = subsample(rates.shape[1], MAX_TUNING_CURVES)
        fig = style.new_figure()
        ax = fig.subplots()
        palette = _curve_palette(len(chosen))
        for k, col in enumerate(chosen):
            ax.plot(x, rates[:, col], color=palette[k], linewidth=0.8, alpha=0.9)
        along = entry.get("along", "x")
        radius = entry.get("radius")
        if along == "encoder":
            ax.set_xlabel("projection of x on the neuron's encoder"
                          + (" (radius %g)" % radius if isinstance(radius, (int, float)) else ""))
        else:
            ax.set_xlabel("represented value $x$"
                          + (" (radius %g)" % radius if isinstance(radius, (int, float)) else ""))
        ax.set_ylabel("firing rate (Hz)")
        ax.set_xlim(float(x[0]), float(x[-1]))
        ax.set_ylim(bottom=0)
        kind = _neuron_kind(ens)
        what = "tuning curves of %s (%d %sneurons" % (ensemble, n_total, kind + " " if kind else "")
        if len(chosen) < n_total:
            what += ", %d shown)" % len(chosen)
            report.note("%s: %d of %d neurons shown" % (stem, len(chosen), n_total))
        else:
            what += ")"
        _title(fig, run, what)
        report.wrote(style.save(fig, out_dir, stem, fmt))


def _curve_palette(n):
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    if n <= 1:
        return [cmap(0.3)]
    # Interleave so neighbouring curves differ: 0, n/2, 1, n/2 + 1, ...
    order = np.argsort(np.argsort([(i % 2) * n + i for i in range(n)]))
    return [cmap(0.92 * order[i] / (n - 1)) for i in range(n)]


# ---------------------------------------------------------------------------------------------
# phase portraits

def _grid(n):
    if n <= 3:
        return 1, n
    cols = int(math.ceil(math.sqrt(n)))
    return int(math.ceil(n / cols)), cols


def _phase(run, plant_probes, out_dir, fmt, report):
    def missing(cart, links):
        return "cart position x" if cart is None else None if links else "link angle theta<i>"

    for stem, node, units, cart, links, t, v in _plant_states(run, plant_probes, "phase", report, missing):
        fig = style.new_figure()
        rows, cols = _grid(len(links))
        axes = fig.subplots(rows, cols, squeeze=False).ravel()
        for ax, (link, col) in zip(axes, links):
            xs, th = v[:, cart], v[:, col]
            colour = style.link_colour(link)
            ax.plot(xs, th, color=colour, linewidth=0.9)
            ax.plot(xs[0], th[0], "o", color=colour, markersize=6, label="start", zorder=3)
            ax.plot(xs[-1], th[-1], "s", color="white", markeredgecolor=colour,
                    markeredgewidth=1.2, markersize=5.5, label="end", zorder=3)
            ax.set_xlabel(_with_unit("cart position $x$", _unit(units, cart)))
            ax.set_ylabel(_with_unit(r"$\theta_{%d}$" % link, _unit(units, col)))
            ax.set_title("link %d" % link, loc="left")
            if ax is axes[0]:
                ax.legend(loc="best")
        for ax in axes[len(links):]:
            ax.set_visible(False)
        _title(fig, run, "phase portrait%s (angle against cart position)"
               % ("s" if len(links) > 1 else ""))
        report.wrote(style.save(fig, out_dir, stem, fmt))


# ---------------------------------------------------------------------------------------------
# learned weights

def _weights_shape(run, info, size):
    shape = info.get("shape")
    if (isinstance(shape, list) and len(shape) == 2 and all(isinstance(s, int) for s in shape)
            and shape[0] * shape[1] == size):
        return shape[0], shape[1]
    rows, cols = info.get("rows"), info.get("cols")
    if isinstance(rows, int) and isinstance(cols, int) and rows * cols == size:
        return rows, cols
    # Without the shape: a pre ensemble's neuron count that divides the size, if only one does.
    counts = {e.get("n_neurons") for e in run.ensembles.values() if isinstance(e, dict)}
    fits = sorted(n for n in counts if isinstance(n, int) and n > 0 and size % n == 0)
    if len(fits) == 1:
        return size // fits[0], fits[0]
    return None


def _weights(run, out_dir, fmt, report):
    probes = [(n, i) for n, i in run.probe_info.items() if i.get("attr") == "weights"]
    if not probes:
        return  # Not a learning run: nothing to say.
    for name, info in probes:
        stem = "weights_" + name
        columns = _probe_columns(run, name, report, stem)
        if columns is None:
            continue
        size = len(columns)
        shape = _weights_shape(run, info, size)
        rows, cols = shape if shape else (1, size)
        per_row = max(1, MAX_WEIGHT_LINES // rows) if rows <= MAX_WEIGHT_LINES else 1
        row_ids = subsample(rows, MAX_WEIGHT_LINES)
        col_ids = subsample(cols, per_row)
        chosen = [r * cols + j for r in row_ids for j in col_ids]
        series = _read_probe(run, name, report, stem)
        if series is None:
            continue
        t, v = series
        fig = style.new_figure()
        ax_w, ax_n = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1.6, 1.0]})
        colours = style.OTHER_COLOURS
        w_scale, w_note = _power_of_ten(v)
        for r in row_ids:
            colour = colours[r % len(colours)] if rows > 1 else style.LINK_COLOURS[0]
            for j in col_ids:
                ax_w.plot(t, v[:, r * cols + j] / w_scale, color=colour, linewidth=0.7,
                          alpha=0.85)
        norms = np.sqrt((v.reshape(len(t), rows, cols) ** 2).sum(axis=2))
        n_scale, n_note = _power_of_ten(norms)
        for r in range(rows) if rows <= 8 else row_ids[:8]:
            colour = colours[r % len(colours)] if rows > 1 else style.LINK_COLOURS[0]
            ax_n.plot(t, norms[:, r] / n_scale, color=colour, label="output %d" % r)
        ax_w.axhline(0.0, color="0.6", linewidth=0.6, zorder=1)
        ax_w.set_ylabel("decoder weight" + w_note)
        ax_n.set_ylabel(r"row norm $\|L_r\|$" + n_note)
        ax_n.set_ylim(bottom=0)
        ax_w.tick_params(labelbottom=False)
        _time_axis(ax_n, t)
        if 1 < rows <= 8:
            ax_n.legend(loc="best", ncol=min(rows, 4))
        target = info.get("target", name)
        shown = len(chosen)
        desc = ("%d × %d" % (rows, cols)) if shape else ("%d" % size)
        ax_w.set_title("%s: %s weights of connection %s%s" % (
            name, desc, target, "" if shown == size else ", %d shown" % shown), loc="left")
        if shown < size:
            report.note("%s: %d of %d weights shown" % (stem, shown, size))
        if shape is None and size > 1:
            report.note("%s: summary.json gives no shape for the weights; drawn as one row" % stem)
        _title(fig, run, "learned decoders over time")
        report.wrote(style.save(fig, out_dir, stem, fmt))


# ---------------------------------------------------------------------------------------------
# other signals

def _signals(run, plant_probes, force, out_dir, fmt, report):
    drawn = {p[0] for p in plant_probes}
    if force is not None:
        drawn.add(force.probe)
    others = [(n, i) for n, i in run.probe_info.items()
              if n not in drawn and i.get("attr", "output") in ("decoded", "output", "voltage")]
    if not others:
        report.skip("signals", "no probes besides the plant state and the control force")
        return
    if len(others) > MAX_SIGNAL_PANELS:
        report.note("signals: the first %d of %d probes shown" % (MAX_SIGNAL_PANELS, len(others)))
        others = others[:MAX_SIGNAL_PANELS]
    loaded = []
    for name, info in others:
        columns = _probe_columns(run, name, report, "signals: probe " + name)
        if columns is None:
            continue
        size = len(columns)
        chosen = subsample(size, MAX_SIGNAL_LINES)
        series = _read_probe(run, name, report, "signals: probe " + name, chosen)
        if series is None:
            continue
        loaded.append((name, info, size, chosen, series))
    if not loaded:
        report.skip("signals", "no probe file could be read")
        return
    fig = style.new_figure()
    axes = fig.subplots(len(loaded), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (name, info, size, chosen, (t, v)) in zip(axes, loaded):
        labels = info.get("labels") or []
        units = info.get("units") or []
        for k, col in enumerate(chosen):
            lab = str(labels[col]) if col < len(labels) else "%s[%d]" % (name, col)
            ax.plot(t, v[:, k], color=style.OTHER_COLOURS[k % len(style.OTHER_COLOURS)],
                    linewidth=1.0, label=lab)
        unit = next((str(u) for u in units if u), "")
        attr = info.get("attr", "output")
        what = {"decoded": "decoded value", "voltage": "membrane voltage"}.get(attr, attr)
        ax.set_ylabel(_with_unit(name, unit))
        note = "" if len(chosen) == size else " (%d of %d shown)" % (len(chosen), size)
        ax.set_title("%s of %s%s" % (what, info.get("target", name), note), loc="left")
        if 1 < len(chosen) <= 8:
            ax.legend(loc="upper right", ncol=min(len(chosen), 4))
        _time_axis(ax, t, label=ax is axes[-1])
    _title(fig, run, "probed signals over time")
    report.wrote(style.save(fig, out_dir, "signals", fmt))
