#!/usr/bin/python3
"""Brian2's CUBA benchmark (its examples/CUBA.py) in Brian2's cpp_standalone mode against
nefsim's examples/cuba.yaml, side by side in this one script:

    PYTHONPATH=build/python /usr/bin/python3 bench/cuba_vs_brian2.py [--rounds 5] [--seeds 10]
    PYTHONPATH=build/python /usr/bin/python3 bench/cuba_vs_brian2.py --seeds 0   # speed only
    PYTHONPATH=build/python /usr/bin/python3 bench/cuba_vs_brian2.py --nefsim-only

Speed (seed 1, --rounds runs of each, alternately; medians):
  Brian2: the compile step (code generation and a compile from scratch, once) and the loop
          time of each run (results/last_run_info.txt: Network::run's own timing, without
          the synapse creation before it and without the compile);
  nefsim: the run report's run_seconds (the simulation loop; the build, which samples the
          synapses, is build_seconds and is not counted), and the build apart.
Statistics (seeds 1 .. --seeds in both; Brian2 recompiles only main.cpp per seed), from every
spike of the 4,000 neurons over the whole 1 s:
  rate: spikes / (4000 x 1 s);
  CV:   std / mean of a neuron's inter-spike intervals (numpy's std, ddof 0), averaged over
        the neurons with at least 3 spikes (2 intervals, the fewest a spread is defined by).
        In 1 s at ~5.6 Hz most neurons have a handful of intervals, and a CV from a few
        intervals cut off by the window is biased low (~0.5 here for irregular firing);
  CV pooled: std / mean of all the intervals of all the neurons with at least 2 spikes
        together, near 1 for irregular (Poisson-like) firing, though it also counts the
        spread of rates between neurons;
  Fano: var / mean (ddof 0) of a neuron's spike counts in the ten 100 ms bins of the run,
        averaged over the neurons that fired (Poisson firing gives 1).
Each figure is printed as the mean and the seed-to-seed standard deviation (ddof 1) over the
seeds, for both simulators, and the difference of the means in units of their combined
standard error, so "agree" means |z| < 3.
"""
import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CUBA = os.path.join(ROOT, "examples", "cuba.yaml")
N, N_E, DURATION = 4000, 3200, 1.0


def brian_build(directory, seed):
    """In a child process: Brian2's CUBA.py, generated and compiled into `directory`."""
    from brian2 import (NeuronGroup, SpikeMonitor, Synapses, device, mV, ms, run, second,
                        set_device)
    from brian2 import seed as brian_seed

    set_device("cpp_standalone", directory=directory, build_on_run=False)
    brian_seed(seed)
    taum, taue, taui = 20 * ms, 5 * ms, 10 * ms
    Vt, Vr, El = -50 * mV, -60 * mV, -49 * mV
    eqs = """
    dv/dt  = (ge+gi-(v-El))/taum : volt (unless refractory)
    dge/dt = -ge/taue : volt
    dgi/dt = -gi/taui : volt
    """
    P = NeuronGroup(N, eqs, threshold="v>Vt", reset="v = Vr", refractory=5 * ms, method="exact")
    P.v = "Vr + rand() * (Vt - Vr)"
    P.ge = 0 * mV
    P.gi = 0 * mV
    we = (60 * 0.27 / 10) * mV
    wi = (-20 * 4.5 / 10) * mV
    Ce = Synapses(P, P, on_pre="ge += we")
    Ci = Synapses(P, P, on_pre="gi += wi")
    Ce.connect("i<3200", p=0.02)
    Ci.connect("i>=3200", p=0.02)
    s_mon = SpikeMonitor(P)
    run(DURATION * second)
    device.build(directory=directory, compile=True, run=False)
    files = {k: device.get_array_filename(s_mon.variables[k]) for k in ("i", "t")}
    with open(os.path.join(directory, "spike_files.json"), "w") as f:
        json.dump(files, f)


def compile_brian(directory, seed):
    t0 = time.perf_counter()
    subprocess.run([sys.executable, os.path.abspath(__file__), "--brian-build", directory,
                    str(seed)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def run_brian(directory):
    """One run of the compiled binary: (loop seconds, spike neuron indices, spike times)."""
    subprocess.run(["./main"], cwd=directory, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(directory, "results", "last_run_info.txt")) as f:
        loop = float(f.read().split()[0])
    with open(os.path.join(directory, "spike_files.json")) as f:
        files = json.load(f)
    i = np.fromfile(os.path.join(directory, files["i"]), dtype=np.int32)
    t = np.fromfile(os.path.join(directory, files["t"]), dtype=np.float64)
    return loop, i, t


def run_nefsim(seed):
    """(run seconds, build seconds, spike neuron indices, spike times) of examples/cuba.yaml."""
    report = nefsim.run(nefsim.load(CUBA), seed=seed)
    if not report.ok:
        raise RuntimeError(report.status)
    summary = report.summary
    spikes = report.probe("spikes")  # steps x neurons, dense
    step, neuron = np.nonzero(spikes)
    del spikes
    t = report.probe_times("spikes")[step]
    return summary["run_seconds"], summary["build_seconds"], neuron.astype(np.int32), t


def statistics_of(i, t):
    order = np.lexsort((t, i))
    i, t = i[order], t[order]
    counts = np.bincount(i, minlength=N)
    rate = len(i) / (N * DURATION)
    starts = np.concatenate(([0], np.cumsum(counts)))
    cvs, pooled = [], []
    for n in np.nonzero(counts >= 2)[0]:
        isi = np.diff(t[starts[n]:starts[n + 1]])
        pooled.append(isi)
        if len(isi) >= 2:
            cvs.append(isi.std() / isi.mean())
    pooled = np.concatenate(pooled)
    bins = np.minimum((t / 0.1).astype(int), 9)
    binned = np.zeros((N, 10))
    np.add.at(binned, (i, bins), 1)
    fired = counts > 0
    fano = (binned[fired].var(axis=1) / binned[fired].mean(axis=1)).mean()
    return {"spikes": len(i), "rate": rate, "cv": float(np.mean(cvs)),
            "cv_pooled": float(pooled.std() / pooled.mean()), "fano": float(fano)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--dir", default="/tmp/cuba_brian2")
    ap.add_argument("--nefsim-only", action="store_true",
                    help="only nefsim's median run time (to measure a change to the engine)")
    args = ap.parse_args()
    if args.nefsim_only:
        runs = [run_nefsim(1) for _ in range(args.rounds)]
        print(f"nefsim run {statistics.median(r[0] for r in runs):.4f} s "
              f"(median of {args.rounds}; {len(runs[0][2])} spikes)")
        return

    shutil.rmtree(args.dir, ignore_errors=True)
    compile_seconds = compile_brian(args.dir, 1)
    brian_loop, nef_run, nef_build = [], [], []
    for _ in range(args.rounds):
        loop, i_b, _t = run_brian(args.dir)
        brian_loop.append(loop)
        run_s, build_s, i_n, _t = run_nefsim(1)
        nef_run.append(run_s)
        nef_build.append(build_s)
    b, n = statistics.median(brian_loop), statistics.median(nef_run)
    print(f"speed, seed 1, medians of {args.rounds} runs:")
    print(f"  Brian2 cpp_standalone: loop {b:.4f} s ({len(i_b)} spikes); "
          f"code generation + compile {compile_seconds:.1f} s (once)")
    print(f"  nefsim reference:      run  {n:.4f} s ({len(i_n)} spikes); "
          f"build {statistics.median(nef_build):.4f} s")
    print(f"  Brian2 loop / nefsim run: {b / n:.2f}")

    if args.seeds < 2:  # the speed alone
        return
    rows = {"Brian2": [], "nefsim": []}
    for s in range(1, args.seeds + 1):
        if s > 1:
            compile_brian(args.dir, s)
        _, i_b, t_b = run_brian(args.dir)
        rows["Brian2"].append(statistics_of(i_b, t_b))
        _, _, i_n, t_n = run_nefsim(s)
        rows["nefsim"].append(statistics_of(i_n, t_n))
        print(f"  seed {s}: Brian2 {rows['Brian2'][-1]}  nefsim {rows['nefsim'][-1]}")
    print(f"statistics over seeds 1..{args.seeds}: mean +- seed-to-seed std (z of the means)")
    for key in ("spikes", "rate", "cv", "cv_pooled", "fano"):
        line = f"  {key:6s}"
        ms = {}
        for sim, r in rows.items():
            v = [x[key] for x in r]
            ms[sim] = (statistics.mean(v), statistics.stdev(v))
            line += f"  {sim} {ms[sim][0]:10.4f} +- {ms[sim][1]:8.4f}"
        se = np.hypot(ms["Brian2"][1], ms["nefsim"][1]) / np.sqrt(args.seeds)
        line += f"  z {(ms['nefsim'][0] - ms['Brian2'][0]) / se:+.2f}"
        print(line)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--brian-build":
        brian_build(sys.argv[2], int(sys.argv[3]))
    else:
        main()
