#!/usr/bin/env python3
"""Compare the paper's tables with nefsim sweep outputs and write RESULTS.md.

Usage:
    /usr/bin/python3 examples/paper/make_results.py [OUT_DIR] [--output FILE] [--tables DIR]

OUT_DIR (default: out/paper under the repository root) holds one subfolder per spec in
examples/paper/ (ensemble_size/, links/, ...), each with the results.csv that
`nefsim sweep SPEC --out OUT_DIR/<spec>` writes, and optionally timing.txt written by
run_all.sh ("<name> <seconds>" per line). The paper's numbers come from
examples/paper/paper_tables/<label with ':' as '_'>.csv (see the README there). Standard
library only.
"""

import argparse
import csv
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))

# The account of each table, printed under it after "Notes:".
NOTES = {
    "tab:NengoMetricTable": (
        "The shape agrees: control improves up to a few tens of neurons and then levels off, and IAE "
        "agrees within about 12 % from 8 neurons up. The absolute effort does not: our ISC is about 14x "
        "lower. The paper's own PID gains (Kp 190.61, Kd 78.26 against our plant's LQR gains 56.16 and "
        "19.14, see tab:ki_metrics) are 3.4x ours, which is about 12x in force squared, so its plant "
        "(whose cart mass it does not state) or its Q and R differ from ours. "
        "Our 2-neuron controller drops the pole with seed 0 (and seeds 2 and 4-7 of 0-8); seeds 1, 3 and "
        "8 balance, seed 1 with IAE 0.360 against the paper's 0.357. With the paper's description of the two neurons, one "
        "for each sign (`--set 'ensembles.ctrl.encoders=[[1], [-1]]'`), it balances with IAE 0.200. With "
        "two neurons, everything depends on the two sampled encoders and intercepts. "
        "Our overshoot is the excursion past 0 as a percentage of the initial angle, which is not how "
        "the paper's PO is defined (its intercept tables print it negative), so compare trends, not values."
    ),
    "tab:sim_perf": (
        "We run about 75x (2048 neurons) to 1300x (a few neurons) faster than real time, recording "
        "every neuron's spikes, where the paper's Nengo ran at about 0.5x. Our RSS is "
        "12-50 MiB against 340-1317 MiB. Timing and energy vary from run to run on this shared 2-core "
        "machine. Peak allocation grows with ensemble size in both: we measure the live heap by "
        "interposing malloc; Nengo's figure comes from a profiler. "
        "Our energy uses the paper's formula (wall x utilization x TDP) with a 65 W TDP, so it scales "
        "with our much shorter wall times. "
        "The paper's spikes per neuron, printed x10^5, would be 60-120 kHz per neuron, which LIF "
        "neurons with a 2 ms refractory period cannot fire. Ours, 770-1300 in 10 s, are the 80-130 Hz "
        "mean rates of the 200-400 Hz tuning curves."
    ),
    "tab:core_area_metrics": (
        "Both areas agree with the paper's within about 3 % from 128 neurons up. They come from the "
        "same formulas (compartments / density, and 0.41 mm^2 x utilization x cores). "
        "We map 3 cores where the paper reports 1: one for the ensemble, one for the force readout to "
        "the plant, one for the probe's readout. nengo-loihi's allocator also gives every block its own "
        "core; the paper apparently counts the ensemble's core only. At 2048 neurons the ensemble "
        "splits into 2 pieces, as in the paper. Our utilization is averaged over all used cores. "
        "Our energy per inference, D18's per-operation energies times the operations the emulator "
        "counts (README, Loihi), is 14-22x below the paper's. We have not found what else the "
        "paper's estimate includes."
    ),
    "tab:performance_metrics_linspace": (
        "The trends agree. The error metrics change little from +-1 to +-0.5. Both have their shortest "
        "settling time at +-0.25 and their highest ITAE and ISC at +-0.1, where every neuron fires over "
        "the whole range and the command gets noisy. "
        "The paper's +-1 row cannot be built as written: an evenly spaced intercept of exactly 1 belongs "
        "to a neuron that never fires, which nefsim refuses and Nengo's gain formula turns into a "
        "division by zero. The +-0.99 row stands in for it."
    ),
    "tab:performance_metrics_normal": (
        "Both spend the most control effort at std 0, where all intercepts are 0 and every neuron fires "
        "for one sign only. There our ISC is 5.7x its std 0.4 value and the paper's is 1.8x. The errors "
        "change little from std 0.2 up in both. Absolute ISC and overshoot differ for the reasons given "
        "under tab:NengoMetricTable (plant and gains, and the PO definition)."
    ),
    "tab:performance_metrics_uniform": (
        "The closest match: IAE agrees within about 4 % on every row. In both, +-0.1 has the largest IAE "
        "and ITAE and +-0.25 the shortest settling time. Our +-0.1 run never stays inside the 5 % band "
        "(the paper reports 5.42 s): its spike noise alone exceeds 5 % of the 0.2 rad start."
    ),
    "tab:performance_metrics_firing": (
        "As in the paper, the range of maximum rates hardly matters for the errors: IAE spans under 2 % "
        "across rows in ours and under 3 % in the paper. Our ISC rises as rates fall, from 15.4 N^2.s at "
        "400 Hz to 19.3 N^2.s at 200 Hz: fewer spikes give a noisier command. The paper's ISC moves by "
        "2.6 %, within its noise."
    ),
    "tab:ki_metrics": (
        "The paper's IAE falls by 9 % from Ki 0 to 1; ours rises by 15 %. Its Kp and Kd belong to its "
        "own plant, so the paper's integral acts on a much stiffer loop than ours. In ours, the "
        "integral of the 0.2 rad start adds force in the direction of the P term and lengthens the "
        "overshoot. Both controllers act on the pole angle only and leave the cart to drift (8.7 m in "
        "10 s in ours). Our Ki = 0 row is the PD part of the LQR alone; the paper's Ki = 0 row is its "
        "LQR pole-angle control."
    ),
    "tab:ensemble_metric": (
        "All four systems balance on the reference backend, as in the paper. In both, the overshoot falls "
        "from the first link to the last, and the 4-link system rises fastest. Our settling times are "
        "2.3-6.9 s against the paper's 16.7-22.4 s. The paper's multi-link runs must use a tighter band "
        "or longer runs than its 5 s cartpole tables, which we cannot tell from the text. Its PO column, "
        "0.22-0.415, reads as a fraction; the starting angles (0.2, 0.18, ... rad) match ours."
    ),
    "tab:Loihi_metric": (
        "The cartpole and the double pendulum balance on our loihi backend, within a few % of their "
        "reference metrics. The 4-link system falls at 0.7 s, as on the paper's chip. Its command "
        "leaves the ensemble's radius, where the host's on/off spike encoders saturate. "
        "Unlike the paper, our 3-link system balances on the emulator. The paper blames Loihi's "
        "precision; our 8-bit weights and 12-bit decays are enough for it. The paper does not say which "
        "other on-chip effect stopped its 3-link run."
    ),
    "tab:comparisonmet": (
        "All three controllers balance from both signs, as in the paper, on the same plant and with "
        "the paper's Q and R. Ours are much closer to the non-spiking LQR than the paper's: the two "
        "neurons' rise time (0.25 s with 4 dendrites) and overshoot (32 %) are within 2 % of the "
        "non-spiking LQR's on this plant (0.26 s, 32 %), because a membrane_lif neuron with "
        "tau_mem = 100 s is a near-perfect integrator (its rate is J within 0.5 % from 1 Hz up) and "
        "the 10 kHz-per-unit encoding resolves the state finely. As in the paper, 3 dendrites "
        "settle faster than 4 (1.85 s against 3.72 s), since the cart is left free. Our two signs "
        "agree to within 0.1 %: the plant is symmetric and only the two neurons' random initial "
        "voltages differ; the paper's differ by up to 5x (Tr 0.13 against 0.68 s), which its text "
        "does not explain. Our Lu.i loop settles in 0.71 s where the paper's took 14.5 s: the model "
        "reproduces its steps 1-7 (off-chip sign, inputs biased positive, 10 kHz per unit, a 0.5 s "
        "count per 5 ms plant step, 5 % potentiometer mismatch) but its decoding is exact "
        "(force_scale 1), while the paper scaled the output \"via trial and error\" and tuned the "
        "potentiometers by hand; a smaller force_scale slows the loop toward the paper's times. "
        "Its two signs are mirror images to the last bit: the board sees the same sign-corrected "
        "inputs from either side. The paper's PO is printed without a unit (0.05-0.8, a fraction "
        "by its size); ours is a percentage of the initial deviation. The paper's averages of "
        "rise time (4 dendrites: 0.141 from 0.13 and 0.68) and settling time (3 dendrites: 1.77 "
        "from 0.465 and 1.89) are not the means of its own two rows; ours are."
    ),
    "tab:var_models": (
        "All eight controllers balance the same plant from 0.2 rad and bring the cart back toward 0 "
        "(the x table: IAE 12-16 m·s for all but the imitator). The variants and why they differ from "
        "the shipped examples are in `controllers.yaml`'s header. Row by row, against the paper: "
        "**Spiking LQR:** IAE agrees within 3 % (0.200 against 0.206), Ts 5.26 against 5.01 s. Our ISC is "
        "13x lower, for the plant and gain reasons under tab:NengoMetricTable, and our Tr and PO are "
        "defined differently. "
        "**Adaptive LQR**, on the same 1 kg pole (the example's is 1.5 kg): as in the paper it rises "
        "faster than the spiking LQR (Tr 0.39 against 0.55 s; paper 0.60 against 0.81), with a lower "
        "IAE (-22 %; paper -19 %) and ITAE (-27 %; paper -28 %), and overshoots a little more (18.4 "
        "against 18.1 %). Its ISC rises by 19 %, where the paper's falls 5x (43 against 209 N²·s): the "
        "learned correction adds force in the first second (13.2 -> 17.1 N²·s over 0-1 s) and saves "
        "some later (3.2 -> 2.3 N²·s over 1-10 s). "
        "**Spiking PID** (the LQR's gains on the whole state plus Ki = 0.5 on the pole angle's "
        "integral): within 1.3 % of the spiking LQR on IAE and ITAE. In the paper IAE is equal and "
        "ITAE 5 % higher. Beside Kp = 56 N/rad, an integral gain of 0.5 changes little in 10 s. "
        "**Neural imitator**, frozen after its 290 s of PES training and started from 0.2 rad: the "
        "worst spiking row in both. IAE is 3.1x the spiking LQR's (paper 1.7x), ITAE 4.5x (paper 1.7x), "
        "ISC 2.2x (paper 3.7x), Ts 7.4 s (paper 5.7 s), with the largest overshoot (74 %). It learned "
        "from |θ| <= 0.033 rad and starts beyond its θ ensemble's 0.045 rad radius: its command peaks "
        "at 5.4 N where the spiking LQR's reaches 11.6 N, so the pole swings past upright. Its teacher's "
        "stiffer cart gains make the cart travel more (x IAE 25 against 13 m·s). The paper does not say "
        "how its imitator was trained, nor whether its 10 s include the training. Our training run "
        "(last row: 360 s, with metrics over the whole run, mostly the teacher under the pushes) is not "
        "comparable to the other rows. "
        "**Non-spiking LQR:** 6 % lower IAE than the spiking one (0.188 against 0.200), 2 points less "
        "overshoot and half the SSE; in the paper the IAE is 1 % lower. The paper prints Tr = 0.100 s "
        "for its non-spiking LQR, PID and MPC alike, and PO near 0 for LQR and PID, against 0.814 s and "
        "-26.6 % for its spiking LQR. Our two LQRs differ by 3 ms of Tr and 2 points "
        "of PO, so we cannot reproduce that gap. "
        "**PID** (the LQR's x and θ gains plus ki = -0.5 on θ): within 1 % of the LQR; the paper's is "
        "3.5 % worse than its LQR on IAE. "
        "**MPC** (|F| <= 10 N, 20 steps of 10 ms, the LQR's weights and cost-to-go as terminal cost): "
        "the bound clips the command for 40 ms only, and it is within 4 % of the LQR on IAE and Ts: with "
        "the LQR's weights and cost-to-go and an inactive bound, MPC is nearly the LQR. The paper's MPC "
        "settles 3.4x faster than its LQR, with 1.7x its ISC; the paper gives neither its MPC's weights "
        "nor its horizon. "
        "**SMC** (eta 5, boundary layer 0.05, |F| <= 50 N): the fastest of our non-spiking rows (Tr "
        "0.45 s, Ts 4.66 s), IAE 4 % below the LQR, ISC 1.16x the LQR's (paper 3.9x), peak force 8.9 N. "
        "The boundary layer makes it smooth, not bang-bang. The paper's IAE of 9.05e-7 rad·s cannot "
        "come from a 0.2 rad start (see paper_tables/README.md)."
    ),
    "tab:neurocomparisonmet": (
        "Our 10 s rows take 0.01-0.08 s of wall time each, for the whole process, hundreds to about "
        "2000 times faster than real time. The paper's took 15-25 s (0.4-0.67x real time), and 1200 s "
        "for MPC. As in the paper, the spiking rows cost more than the non-spiking ones on a CPU: "
        "about 1.5-6x here. Our most expensive 10 s row is the adaptive LQR (500 neurons, 400 of them in "
        "a 4-D ensemble, and PES); the paper's is the imitator. Our MPC (a warm-started active-set QP over "
        "a 20-step horizon, 1000 solves) costs about what the LQR does; the paper's cost 66x its "
        "LQR's. Our RSS is 10-15 MiB against 317-1562 MiB, and our peak allocation 1.0-5.8 MiB "
        "against 2.1-324 MiB. "
        "Spikes per neuron: ours are 823-855 in 10 s (82-86 Hz) for the LQR, PID and adaptive rows, and "
        "1638 for the imitator. The imitator's four ensembles see states far past their radius (0.2 rad "
        "is 4.4 radii of im_theta, the cart's 4.6 m excursion 23 radii of im_x), which drives their "
        "rates up. The paper's counts, "
        "printed x10^5, are kHz rates again (see tab:sim_perf), and its imitator fires 5x less than its "
        "LQR. Energy is the paper's formula at 65 W, so it follows our wall times. The paper's "
        "energies are 0.20-0.41 W times its wall times. "
        "The training run (last row) simulates 360 s, PES on 400 neurons beside the 400-neuron "
        "teacher, in 1.3-1.8 s."
    ),
}

LABELS = {
    "overshoot_percent": "PO (%)",
    "rise_time": "Tr (s)",
    "settling_time": "Ts (s)",
    "steady_state_error": "SSE",
    "iae": "IAE (rad·s)",
    "itae": "ITAE (rad·s²)",
    "isc": "ISC (N²·s)",
    "simulated_seconds": "sim (s)",
    "wall_seconds": "wall (s)",
    "real_time_factor": "RTF",
    "peak_rss_mib": "RSS (MiB)",
    "peak_allocated_mib": "alloc (MiB)",
    "spikes_per_neuron": "spikes/neuron",
    "cpu_energy_j": "CPU energy (J)",
    "loihi.utilization": "utilization",
    "loihi.cores": "cores",
    "loihi.area_experimental_mm2": "area expt (mm²)",
    "loihi.area_theoretical_mm2": "area theo (mm²)",
    "loihi.energy_per_inference_uj": "energy (µJ/inf)",
}

CONTROL = ["overshoot_percent", "rise_time", "settling_time", "steady_state_error", "iae", "itae", "isc"]
INTERCEPT = ["settling_time", "rise_time", "overshoot_percent", "steady_state_error", "iae", "itae", "isc"]
LINKS = ["rise_time", "overshoot_percent", "settling_time", "steady_state_error"]

LINK_COUNT = {
    "cartpole_spiking_lqr.yaml": 1,
    "double_pendulum_spiking_lqr.yaml": 2,
    "triple_pendulum_spiking_lqr.yaml": 3,
    "four_link_pendulum_spiking_lqr.yaml": 4,
}


def floats(text):
    return tuple(float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text))


def fmt_num(v):
    """3-4 significant digits."""
    if v is None:
        return "—"
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-3:
        m, e = ("%.3e" % v).split("e")
        m = m.rstrip("0").rstrip(".")
        return "%se%d" % (m, int(e))
    s = "%.4g" % v
    if "e" in s:  # 1e4 <= |v| < 1e5: "1.349e+04" -> "1.349e4", as above
        m, e = s.split("e")
        s = "%se%d" % (m, int(e))
    return s


def parse(text):
    text = (text or "").strip()
    if text == "":
        return None
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def short_reason(status):
    s = status.strip()
    m = re.search(r"t = ([-\d.eE+]+) s: link (\d+) fell", s)
    if m:
        return "failed: link %s fell at t = %s s" % (m.group(2), fmt_num(float(m.group(1))))
    s = re.sub(r"^failed:\s*", "", s)
    s = re.sub(r"^\S+\.ya?ml:\d+(:\d+)?:\s*", "", s)   # file:line:col prefix
    s = re.sub(r"^ensembles\[\d+\]:\s*", "", s)
    s = re.sub(r"^ensemble '[^']*':\s*", "", s)
    s = re.sub(r"\s*\([^)]*\)\s*$", "", s)              # trailing explanation
    s = re.sub(r"\d+\.\d{5,}", lambda m: fmt_num(float(m.group())), s)
    if len(s) > 70:
        s = s[:69].rstrip() + "…"
    return "failed: " + s


def md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# ---------------------------------------------------------------- table definitions
# Each table: label, spec (subfolder of OUT_DIR), key columns in the paper CSV, metrics, and
# functions mapping a paper row / a results.csv row to (key tuple, display tuple).

def num_key(col):
    def paper(row):
        v = float(row[col])
        return [((round(v, 6),), (fmt_num(v) if col != "n_neurons" else str(int(v)),), row)]
    return paper


def ours_simple(axis, prefix, metrics, backend=None, key_of=None, show=None):
    def ours(row):
        if backend and row.get("backend") != backend:
            return []
        raw = row[axis]
        key = key_of(raw)
        vals = {m: row.get(prefix + m, "") for m in metrics}
        return [(key, show(key), row, vals)]
    return ours


def range_key(raw):
    f = floats(raw)
    return (round(f[0], 6), round(f[1], 6))


def range_show(key):
    return ("%g to %g" % key,)


def std_key(raw):
    return (round(floats(raw)[-1], 6),)


def paper_text_key(col, key_of):
    def paper(row):
        return [(key_of(row[col]), (row[col],), row)]
    return paper


def links_paper(row):
    return [((int(row["links"]), row["metric"]), (row["links"], row["metric"]), row)]


def links_ours(backend):
    def ours(row):
        if row.get("backend") != backend:
            return []
        n = LINK_COUNT.get(os.path.basename(row["model"]))
        if n is None:  # unknown model: count the thetaN columns that have a value
            n = sum(1 for k, v in row.items() if re.fullmatch(r"theta\d+\.iae", k) and v) or 1
        names = ["theta"] if n == 1 else ["theta%d" % i for i in range(1, n + 1)]
        out = []
        for name in names:
            vals = {m: row.get("%s.%s" % (name, m), "") for m in LINKS}
            out.append(((n, name), (str(n), name), row, vals))
        return out
    return ours


# The controller comparison (controllers.yaml): the paper's (kind, controller) -> our model file.
# The paper's names are lower-cased; tab:neurocomparisonmet writes "Adaptive" for "Adaptive LQR".
CONTROLLERS = [
    ("spiking", "lqr", "cartpole_spiking_lqr.yaml", "LQR"),
    ("spiking", "adaptive lqr", "controllers/adaptive_lqr.yaml", "Adaptive LQR"),
    ("spiking", "pid", "controllers/spiking_pid.yaml", "PID"),
    ("spiking", "neural imitator", "controllers/neural_imitator.yaml", "Neural imitator"),
    ("non-spiking", "lqr", "cartpole_lqr.yaml", "LQR"),
    ("non-spiking", "pid", "controllers/pid.yaml", "PID"),
    ("non-spiking", "mpc", "cartpole_mpc.yaml", "MPC"),
    ("non-spiking", "smc", "cartpole_sliding_mode.yaml", "SMC"),
]
# Rows of ours that the paper does not have: model file -> (kind, controller shown).
CONTROLLERS_OURS_ONLY = {
    "controllers/neural_imitator_training.yaml": ("spiking", "Neural imitator, training run (360 s)"),
}
CONTROLLER_ALIASES = {"adaptive": "adaptive lqr"}
CPU = ["simulated_seconds", "wall_seconds", "real_time_factor", "peak_rss_mib", "peak_allocated_mib",
       "spikes_per_neuron", "cpu_energy_j"]


def controller_model(raw):
    """A results.csv `model` cell (relative to the spec) as the file's path under examples/ or
    examples/paper/, e.g. 'cartpole_lqr.yaml' or 'controllers/pid.yaml'."""
    path = raw.replace("\\", "/")
    while path.startswith("../") or path.startswith("./"):
        path = path.split("/", 1)[1]
    return path


def controllers_paper(row):
    kind = row["kind"].strip().lower()
    name = row["controller"].strip().lower()
    name = CONTROLLER_ALIASES.get(name, name)
    model = next((m for k, n, m, _ in CONTROLLERS if (k, n) == (kind, name)), None)
    if model is None:
        raise SystemExit("paper_tables: no model for controller %r (%s)" % (row["controller"], kind))
    return [((model,), (kind, row["controller"], model), row)]


def controller_show(model):
    """(kind, controller, model) shown for one of our rows."""
    entry = next(((k, label) for k, _, m, label in CONTROLLERS if m == model), None)
    return (entry or CONTROLLERS_OURS_ONLY.get(model, ("?", "?"))) + (model,)


def controllers_ours(prefix, metrics):
    def ours(row):
        model = controller_model(row["model"])
        vals = {m: row.get(prefix + m, "") for m in metrics}
        return [((model,), controller_show(model), row, vals)]
    return ours


FEW_NEURON = {
    "two_neuron/cartpole_4_dendrites.yaml": "2 neurons 4 synapses",
    "two_neuron/cartpole_3_dendrites.yaml": "2 neurons 3 synapses",
    "lui/cartpole_lui.yaml": "Lu.i",
}
FEW_METRICS = ["rise_time", "overshoot_percent", "settling_time", "steady_state_error"]


def few_neuron_key(controller, perturbation):
    return (controller.strip().lower(), perturbation)


def few_neuron_paper(row):
    return [(few_neuron_key(row["controller"], row["perturbation"]), (row["controller"], row["perturbation"]), row)]


def few_neuron_with_averages(ours_csv):
    """Each controller's rows by sign of the initial angle, plus the paper's average row: the
    mean of the two signs' absolute values (its caption's definition)."""
    rows, by_controller = [], {}
    for row in ours_csv:
        controller = FEW_NEURON.get(controller_model(row["model"]), row["model"])
        angle = floats(row.get("nodes.plant.model.initial_angles", ""))
        sign = "positive" if angle and angle[0] > 0 else "negative"
        tagged = dict(row, controller=controller, perturbation=sign)
        rows.append(tagged)
        by_controller.setdefault(controller, []).append(tagged)
    for controller, pair in by_controller.items():
        avg = {"controller": controller, "perturbation": "average",
               "status": "ok" if all(r.get("status", "ok") == "ok" for r in pair) else pair[0].get("status")}
        for m in FEW_METRICS:
            vals = [parse(r.get("theta." + m)) for r in pair]
            ok = len(vals) == 2 and all(v is not None and not math.isnan(v) for v in vals)
            avg["theta." + m] = repr(sum(abs(v) for v in vals) / 2) if ok else ""
        rows.append(avg)
    return rows


def few_neuron_ours(row):
    vals = {m: row.get("theta." + m, "") for m in FEW_METRICS}
    return [(few_neuron_key(row["controller"], row["perturbation"]), (row["controller"], row["perturbation"]), row, vals)]


def cart_table(ours_csv):
    """Ours only: the cart position's metrics of the controller comparison."""
    if ours_csv is None:
        return []
    cols = [("steady_state_error", "x SSE (m)"), ("iae", "x IAE (m·s)"), ("itae", "x ITAE (m·s²)")]
    lines = ["Ours only, the cart position x of the same runs (the paper's table has the pole angle "
             "only). The cart starts at its reference, so x has no initial deviation: its PO, Tr and Ts "
             "are undefined (null) and not shown; its SSE (mean |x| over the last 10 % of the run), "
             "IAE and ITAE measure how far the cart strays.", "",
             "| kind | controller | model (ours) | status ours | " + " | ".join(c for _, c in cols) + " |",
             "|---|---|---|---|" + "--:|" * len(cols)]
    for row in ours_csv:
        st = row.get("status", "ok")
        ok = st == "ok"
        cells = list(controller_show(controller_model(row["model"]))) + ["ok" if ok else short_reason(st)]
        cells += [fmt_num(parse(row.get("x." + m))) if ok else "" for m, _ in cols]
        lines.append("| " + " | ".join(md_cell(c) for c in cells) + " |")
    return lines + [""]


def theta_table(label, spec, key, title, axis, paper, key_of, show, metrics=INTERCEPT):
    """A table of the pole angle's metrics over one swept model value."""
    return dict(label=label, spec=spec, keys=[key], metrics=metrics, title=title, paper=paper,
                ours=ours_simple(axis, "theta.", metrics, key_of=key_of, show=show))


TABLES = [
    dict(label="tab:NengoMetricTable", spec="ensemble_size", keys=["n_neurons"], metrics=CONTROL,
         title="Control metrics vs number of neurons (reference backend)",
         paper=num_key("n_neurons"),
         ours=ours_simple("ensembles.ctrl.n_neurons", "theta.", CONTROL,
                          key_of=lambda r: (round(float(r), 6),), show=lambda k: (str(int(k[0])),))),
    dict(label="tab:sim_perf", spec="ensemble_size", keys=["n_neurons"],
         metrics=["simulated_seconds", "wall_seconds", "real_time_factor", "peak_rss_mib",
                  "peak_allocated_mib", "spikes_per_neuron", "cpu_energy_j"],
         title="CPU performance vs number of neurons (reference backend)",
         paper=num_key("n_neurons"),
         ours=ours_simple("ensembles.ctrl.n_neurons", "",
                          ["simulated_seconds", "wall_seconds", "real_time_factor", "peak_rss_mib",
                           "peak_allocated_mib", "spikes_per_neuron", "cpu_energy_j"],
                          key_of=lambda r: (round(float(r), 6),), show=lambda k: (str(int(k[0])),))),
    dict(label="tab:core_area_metrics", spec="ensemble_size_loihi", keys=["n_neurons"],
         metrics=["loihi.utilization", "loihi.cores", "loihi.area_experimental_mm2",
                  "loihi.area_theoretical_mm2", "loihi.energy_per_inference_uj"],
         title="Loihi cores, utilization (fraction), area and energy vs number of neurons",
         paper=num_key("n_neurons"),
         ours=ours_simple("ensembles.ctrl.n_neurons", "",
                          ["loihi.utilization", "loihi.cores", "loihi.area_experimental_mm2",
                           "loihi.area_theoretical_mm2", "loihi.energy_per_inference_uj"],
                          backend="loihi",
                          key_of=lambda r: (round(float(r), 6),), show=lambda k: (str(int(k[0])),))),
    theta_table("tab:performance_metrics_linspace", "intercepts_linspace", "range",
                "100 neurons, intercepts evenly spaced over a range", "ensembles.ctrl.intercepts",
                paper_text_key("range", range_key), range_key, range_show),
    theta_table("tab:performance_metrics_normal", "intercepts_normal", "std",
                "100 neurons, intercepts drawn from N(0, std)", "ensembles.ctrl.intercepts",
                paper_text_key("std", std_key), std_key, lambda k: ("%g" % k[0],)),
    theta_table("tab:performance_metrics_uniform", "intercepts_uniform", "range",
                "100 neurons, intercepts drawn from U(-r, r)", "ensembles.ctrl.intercepts",
                paper_text_key("range", range_key), range_key, range_show),
    theta_table("tab:performance_metrics_firing", "max_rates", "limits",
                "100 neurons, maximum firing rates drawn from U(low, high) Hz", "ensembles.ctrl.max_rates",
                paper_text_key("limits", range_key), range_key, range_show),
    dict(label="tab:ki_metrics", spec="pid_ki", keys=["ki"], metrics=CONTROL,
         title="Spiking PID on the pole angle, Ki from 0 to 1 (Kp, Kd: each plant's own LQR gains)",
         paper=num_key("ki"),
         ours=ours_simple("connections.ki.transform", "theta.", CONTROL,
                          key_of=lambda r: (round(float(r), 6),), show=lambda k: ("%g" % k[0],))),
    dict(label="tab:ensemble_metric", spec="links", keys=["links", "metric"], metrics=LINKS,
         title="1-4 links on the cart, 100 neurons, reference backend",
         paper=links_paper, ours=links_ours("reference")),
    dict(label="tab:Loihi_metric", spec="links", keys=["links", "metric"], metrics=LINKS,
         title="1-4 links on the cart, 100 neurons, loihi backend",
         paper=links_paper, ours=links_ours("loihi")),
    dict(label="tab:comparisonmet", spec="few_neuron", keys=["controller", "perturbation"],
         metrics=FEW_METRICS,
         title="Two rate-coded LIF neurons (4 and 3 dendrites) and the Lu.i board, from +-0.2 rad",
         paper=few_neuron_paper, ours=few_neuron_ours, augment=few_neuron_with_averages),
    dict(label="tab:var_models", spec="controllers", keys=["kind", "controller", "model (ours)"],
         metrics=CONTROL,
         title="Spiking and non-spiking controllers on one cartpole, pole angle metrics",
         paper=controllers_paper, ours=controllers_ours("theta.", CONTROL), extra=cart_table,
         ours_only_last=True),
    dict(label="tab:neurocomparisonmet", spec="controllers", keys=["kind", "controller", "model (ours)"],
         metrics=CPU,
         title="Spiking and non-spiking controllers on one cartpole, CPU figures",
         paper=controllers_paper, ours=controllers_ours("", CPU), ours_only_last=True),
]

CAVEATS = {
    "tab:NengoMetricTable": "SSE: the paper labels it % (×10⁻⁵); undoing only the scale factor gives "
                            "values the size of our SSE in rad. Our PO is % of the initial deviation.",
    "tab:sim_perf": "Our RTF is simulated time over the run phase's wall time; wall (s) is the whole row "
                    "(build and run). The paper's spikes/neuron is printed ×10⁵.",
    "tab:core_area_metrics": "Utilization is a fraction (the paper's % divided by 100).",
    "tab:performance_metrics_linspace": "The paper's PO and SSE are signed; ours are magnitudes "
                                        "(PO as % of the initial deviation, SSE in rad).",
    "tab:performance_metrics_normal": "The paper's PO and SSE are signed; ours are magnitudes.",
    "tab:performance_metrics_uniform": "The paper's PO and SSE are signed; ours are magnitudes.",
    "tab:performance_metrics_firing": "The paper's PO and SSE are signed; ours are magnitudes.",
    "tab:ki_metrics": "The paper's Kp = 190.61 and Kd = 78.26 are its plant's LQR gains; ours are 56.16 and "
                      "19.14, the LQR gains of our plant (cartpole_spiking_pid.yaml). Its ISC unit is N²·m²·s.",
    "tab:ensemble_metric": "The paper prints one rise time, settling time and SSE per system (repeated "
                           "here on every link); its PO column is labelled % but looks like a fraction.",
    "tab:Loihi_metric": "The paper reports that the 3- and 4-link systems fall on Loihi and gives no "
                        "metrics for them.",
    "tab:comparisonmet": "The paper's PO has no unit (a fraction, by its size); ours is % of the initial "
                         "deviation. Its SSE is signed (\u2248 0 is written 0); ours is the mean |θ| over the "
                         "last 10 % of the run, in rad. Averages are the means of the two signs' absolute values.",
    "tab:var_models": "The paper's PO and SSE are signed; ours are magnitudes (PO as % of the initial "
                      "deviation, SSE in rad). Its ISC unit is N²·m²·s. Every row is 10 s from 0.2 rad, "
                      "except the last, ours only: the imitator's 360 s training run.",
    "tab:neurocomparisonmet": "The paper's row order is kept. Its spikes/neuron is printed ×10⁵. Our wall (s) "
                              "is the whole row (process start, build and run); our RTF is simulated time "
                              "over the run phase's wall time. A non-spiking row has 0 spikes.",
}


def merge_rows(paper_rows, ours_rows, ours_only_last=False):
    """Ordered union of keys: paper order, with ours-only keys inserted after the previous
    key in sweep order (or, with ours_only_last, after all the paper's)."""
    order = [k for k, _, _ in paper_rows]
    shows = {k: s for k, s, _ in paper_rows}
    prev = None
    for k, s, _, _ in ours_rows:
        if k not in order:
            pos = len(order) if ours_only_last else order.index(prev) + 1 if prev in order else 0
            order.insert(pos, k)
            shows[k] = s
        prev = k
    return order, shows


def render_table(t, paper_csv, ours_csv):
    paper_rows = []
    for r in paper_csv:
        paper_rows.extend(t["paper"](r))
    ours_rows = []
    if ours_csv is not None:
        for r in ours_csv:
            ours_rows.extend(t["ours"](r))
    order, shows = merge_rows(paper_rows, ours_rows, t.get("ours_only_last", False))
    pmap = {k: r for k, _, r in paper_rows}
    omap = {}
    for k, _, r, vals in ours_rows:
        omap.setdefault(k, (r, vals))

    paper_status = any((r.get("status") or "ok") != "ok" for _, _, r in paper_rows)
    ours_status = any(r.get("status", "ok") != "ok" for _, _, r, _ in ours_rows)
    header = list(t["keys"])
    if paper_status:
        header.append("status paper")
    if ours_status or paper_status:
        header.append("status ours")
    for m in t["metrics"]:
        header += ["%s paper" % LABELS.get(m, m), "%s ours" % LABELS.get(m, m)]
    lines = ["| " + " | ".join(md_cell(h) for h in header) + " |",
             "|" + "|".join("--:" if not h.startswith("status") and (" paper" in h or " ours" in h) else "---"
                               for h in header) + "|"]
    for k in order:
        p = pmap.get(k)
        o = omap.get(k)
        cells = list(shows[k])
        p_ok = p is not None and (p.get("status") or "ok") == "ok"
        if o is None:
            o_ok, o_status = False, "not run" if ours_csv is not None else "no results"
        else:
            st = o[0].get("status", "ok")
            o_ok, o_status = st == "ok", ("ok" if st == "ok" else short_reason(st))
        if paper_status:
            cells.append("—" if p is None else ("ok" if p_ok else "failed (paper: poles fall)"))
        if ours_status or paper_status:
            cells.append(o_status)
        for m in t["metrics"]:
            cells.append(fmt_num(parse(p.get(m))) if p_ok else "")
            cells.append(fmt_num(parse(o[1].get(m))) if o_ok else "")
        lines.append("| " + " | ".join(md_cell(c) for c in cells) + " |")
    return lines, ours_status


FIGURES = os.path.join(HERE, "figures")


def figure_lines(spec, label, embedded):
    """The figures `nefsim plot` drew for a spec (run_all.sh writes them to figures/<spec>/),
    embedded once per spec: under the first table that uses it."""
    folder = os.path.join(FIGURES, spec)
    if spec in embedded or not os.path.isdir(folder):
        return []
    embedded.add(spec)
    order = {"metrics": 0, "loihi": 1, "cpu": 2}  # control first, as in the tables
    names = sorted((f for f in os.listdir(folder) if f.endswith(".png")),
                   key=lambda f: (order.get(f.split("_", 1)[0], 3), f))
    lines = []
    for name in names:
        lines.append("![%s: %s](figures/%s/%s)" % (label, name[:-4].replace("_", " "), spec, name))
        lines.append("")
    return lines


def read_timing(out_dir):
    path = os.path.join(out_dir, "timing.txt")
    timing = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2:
                    timing[parts[0]] = parts[1]
    return timing


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir", nargs="?", default=os.path.join(REPO, "out", "paper"),
                    help="directory with one subfolder per spec (default: out/paper)")
    ap.add_argument("--output", default=os.path.join(HERE, "RESULTS.md"),
                    help="Markdown file to write (default: examples/paper/RESULTS.md)")
    ap.add_argument("--tables", default=os.path.join(HERE, "paper_tables"),
                    help="directory of the paper's tables as CSV")
    args = ap.parse_args(argv)

    timing = read_timing(args.out_dir)
    jobs = timing.get("jobs", "2")
    shown_dir = os.path.relpath(os.path.abspath(args.out_dir), REPO)
    if shown_dir.startswith(".."):
        shown_dir = os.path.abspath(args.out_dir)
    md = ["# Paper tables reproduced with nefsim", "",
          "Generated by `examples/paper/make_results.py` from the sweep outputs in `%s` and the "
          "paper's tables transcribed in `examples/paper/paper_tables/` (see its README for sources "
          "and scale factors; all numbers are in plain units). Regenerate everything from the "
          "repository root with `NEFSIM=build/bin/nefsim examples/paper/run_all.sh`." % shown_dir, "",
          "**Why the numbers differ.** The trends are comparable; the absolute values often are not, "
          "for three reasons.",
          "",
          "- **The plant.** The paper does not state its cart mass. Our cartpole has a 1 kg cart and a 1 kg, 2 m "
          "pole, with Q = diag(1, 1, 1e4, 1e3) and R = 20. The paper's own PID gains, its plant's LQR "
          "gains for the pole (Kp 190.61, Kd 78.26), are 3.4x ours (56.16, 19.14), so its control "
          "effort (ISC) is about 12x ours.",
          "- **Metric definitions.** Our overshoot is the excursion past the reference as a percentage "
          "of the initial deviation. The paper prints PO negative in some tables and as a fraction in "
          "others. Our SSE is the mean |theta| over the last 10 % of the run; the paper's is signed. "
          "See the README's Control metrics section for ours.",
          "- **Seeds.** Every row here uses seed 0. The paper's Nengo seeds are not given, and with few "
          "neurons the sampled tuning curves decide the outcome (see tab:NengoMetricTable's note).",
          "",
          "Each metric has a *paper* and an *ours* column. A blank cell means the row has no value "
          "on that side (a failed run, or a row that side does not have); `—` means the metric is "
          "undefined for that run (e.g. a settling time when the response never stays in the 5 % band). "
          "Numbers are rounded to 4 significant digits. Our PO is the peak excursion past the "
          "reference as a percentage of the initial deviation and our SSE is the mean |θ| over the "
          "last 10 % of the run, in rad.", ""]
    md.append("## Contents")
    md.append("")
    for t in TABLES:
        anchor = re.sub(r"[^a-z0-9 _-]", "", ("%s: %s" % (t["label"], t["title"])).lower()).replace(" ", "-")
        md.append("- [`%s`](#%s): %s (`%s.yaml`)" % (t["label"], anchor, t["title"], t["spec"]))
    md.append("- [Timing](#timing)")
    md.append("")

    embedded = set()
    for t in TABLES:
        paper_csv = read_csv(os.path.join(args.tables, t["label"].replace(":", "_") + ".csv"))
        res_path = os.path.join(args.out_dir, t["spec"], "results.csv")
        ours_csv = read_csv(res_path) if os.path.exists(res_path) else None
        if ours_csv is not None and "augment" in t:
            ours_csv = t["augment"](ours_csv)
        md.append("## %s: %s" % (t["label"], t["title"]))
        md.append("")
        md.append("Spec: `examples/paper/%s.yaml`. Regenerate (from the repository root):" % t["spec"])
        md.append("")
        md.append("```sh")
        md.append("build/bin/nefsim sweep examples/paper/%s.yaml --jobs %s --out out/paper/%s" %
                  (t["spec"], jobs, t["spec"]))
        md.append("/usr/bin/python3 examples/paper/make_results.py out/paper")
        md.append("```")
        md.append("")
        if ours_csv is None:
            md.append("> **No results:** `%s` is missing; run the sweep above." % res_path)
            md.append("")
        lines, _ = render_table(t, paper_csv, ours_csv)
        md.extend(lines)
        md.append("")
        if "extra" in t:
            md.extend(t["extra"](ours_csv))
        if t["label"] in CAVEATS:
            md.append("*%s*" % CAVEATS[t["label"]])
            md.append("")
        md.extend(figure_lines(t["spec"], t["label"], embedded))
        md.append("<!-- NOTES[%s]: written in NOTES in make_results.py -->" % t["label"])
        md.append("**Notes:** %s" % NOTES.get(t["label"], "(none yet)"))
        md.append("")

    md.append("## Timing")
    md.append("")
    ens = timing.get("ensemble_size")
    paper_wall = None
    try:
        paper_wall = sum(float(r["wall_seconds"]) for r in
                         read_csv(os.path.join(args.tables, "tab_sim_perf.csv")))
    except (OSError, KeyError, ValueError):
        pass
    if ens is not None:
        md.append("The ensemble-size sweep (`examples/paper/ensemble_size.yaml`, 11 rows from 2 to 2048 "
                  "neurons, 10 s simulated each, `--jobs %s`) took **%s s** of wall time, as measured "
                  "by `run_all.sh` around the whole `nefsim sweep` command." % (jobs, fmt_num(float(ens))))
        if paper_wall is not None:
            md.append("For comparison, the paper's wall times for the same 11 runs "
                      "(`tab:sim_perf`) add up to %s s." % fmt_num(paper_wall))
    else:
        md.append("No `timing.txt` in the out directory; run `examples/paper/run_all.sh` to measure "
                  "the ensemble-size sweep.")
    others = [(k, v) for k, v in timing.items() if k not in ("jobs", "ensemble_size")]
    if others:
        md.append("")
        md.append("Other sweeps, wall seconds each (same run):")
        md.append("")
        md.append("| spec | wall (s) |")
        md.append("|---|--:|")
        for k, v in others:
            md.append("| `%s` | %s |" % (k, fmt_num(float(v))))
    md.append("")
    covered = {t["spec"] for t in TABLES}
    extra = sorted(os.path.basename(f)[:-5] for f in os.listdir(HERE)
                   if f.endswith(".yaml") and os.path.basename(f)[:-5] not in covered)
    if extra:
        md.append("Specs in `examples/paper/` that no table in this report uses (their outputs are in "
                  "the out directory): %s." % ", ".join("`%s.yaml`" % e for e in extra))
        md.append("")

    with open(args.output, "w") as f:
        f.write("\n".join(md))
    print("wrote %s" % args.output)


if __name__ == "__main__":
    main(sys.argv[1:])
