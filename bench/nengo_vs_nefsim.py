#!/usr/bin/python3
"""Nengo's communication channel (100 + 100 LIF, 10 s, its input a WhiteSignal), built and run
by nengo.Simulator and by nefsim.nengo.Simulator, alternately, ROUNDS times; prints the medians
and their ratios. Needs Nengo on PYTHONPATH:

    PYTHONPATH=build/python:../shared/third_party/nengo bench/nengo_vs_nefsim.py [ROUNDS]

The WhiteSignal is stepped by its own make_step, a Python call a step, on both simulators;
nefsim runs everything else in C++.
"""
import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import statistics
import sys
import time

import nengo

import nefsim.nengo


def channel():
    with nengo.Network(seed=0) as net:
        stim = nengo.Node(nengo.processes.WhiteSignal(period=10, high=5, rms=0.5))
        a = nengo.Ensemble(100, 1)
        b = nengo.Ensemble(100, 1)
        nengo.Connection(stim, a)
        nengo.Connection(a, b)
        nengo.Probe(b, synapse=0.01)
    return net


def measure(Simulator, **kw):
    net = channel()
    start = time.perf_counter()
    sim = Simulator(net, **kw)
    built = time.perf_counter()
    sim.run(10.0)
    done = time.perf_counter()
    sim.close()
    return built - start, done - built


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    nengo_times, nefsim_times = [], []
    for _ in range(rounds):
        nengo_times.append(measure(nengo.Simulator, progress_bar=False))
        nefsim_times.append(measure(nefsim.nengo.Simulator))
    for i, what in enumerate(("build", "run 10 s")):
        n = statistics.median(t[i] for t in nengo_times)
        f = statistics.median(t[i] for t in nefsim_times)
        print(f"{what:9s} nengo.Simulator {n:8.4f} s   nefsim.nengo {f:8.4f} s   ratio {n / f:6.1f}x")


if __name__ == "__main__":
    main()
