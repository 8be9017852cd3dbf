#!/usr/bin/python3
"""nefsim.nengo.Simulator against nengo.Simulator, and a Nengo network against nefsim's own
model file, each pair measured alternately ROUNDS times in this one script; prints medians
and their ratios. Needs Nengo on PYTHONPATH:

    PYTHONPATH=build/python:../shared/third_party/nengo bench/nengo_vs_nefsim.py [ROUNDS]

1. Nengo's communication channel (100 + 100 LIF, 10 s, its input a WhiteSignal), built and
   run by both simulators. nefsim.nengo steps the WhiteSignal through its period once at
   build and replays it in C++, so no Python runs per step.
2. The decoders of a 2048-neuron ensemble (Nengo's defaults, 1-D): the build of both, with
   Nengo's decoder cache off.
3. The flagship spiking-LQR cartpole (examples/cartpole_spiking_lqr.yaml, 10 s) as a
   nengo.Network whose plant is nefsim's cart_pendulum (examples/nengo/
   cartpole_spiking_lqr.py, with nefsim.nengo.NodeModel), built and run by
   nefsim.nengo.Simulator, against the model file built and run by the library
   ``nefsim run`` calls.
"""
import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import os
import statistics
import sys
import time

import nengo

import nefsim.nengo

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")
FLAGSHIP = os.path.join(EXAMPLES, "cartpole_spiking_lqr.yaml")
sys.path.insert(0, os.path.join(EXAMPLES, "nengo"))
import cartpole_spiking_lqr  # noqa: E402  (the flagship as a nengo.Network)


def channel():
    with nengo.Network(seed=0) as net:
        stim = nengo.Node(nengo.processes.WhiteSignal(period=10, high=5, rms=0.5))
        a = nengo.Ensemble(100, 1)
        b = nengo.Ensemble(100, 1)
        nengo.Connection(stim, a)
        nengo.Connection(a, b)
        nengo.Probe(b, synapse=0.01)
    return net


def big_ensemble():
    with nengo.Network(seed=0) as net:
        a = nengo.Ensemble(2048, 1)
        nengo.Connection(a, nengo.Node(size_in=1))
    return net


def timed(make_sim, seconds):
    start = time.perf_counter()
    sim = make_sim()
    built = time.perf_counter()
    if seconds:
        sim.run(seconds)
    done = time.perf_counter()
    sim.close()
    return built - start, done - built


def compare(title, a_name, a, b_name, b, rounds, seconds, parts=("build", "run")):
    times = {a_name: [], b_name: []}
    for _ in range(rounds):
        times[a_name].append(timed(a, seconds))
        times[b_name].append(timed(b, seconds))
    print(title)
    rows = [(i, what) for i, what in enumerate(parts)] + [(None, "total")]
    for i, what in rows:
        def med(name):
            return statistics.median(sum(t) if i is None else t[i] for t in times[name])
        ta, tb = med(a_name), med(b_name)
        print(f"  {what:6s} {a_name} {ta:8.4f} s   {b_name} {tb:8.4f} s   ratio {ta / tb:6.1f}x")


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    # Nengo's decoder cache would serve every round after the first from disk; nefsim solves
    # each time (its own store is off unless asked for), so both solve.
    nengo.rc["decoder_cache"]["enabled"] = "False"
    quiet = dict(progress_bar=False)
    compare("1. communication channel, 10 s", "nengo.Simulator",
            lambda: nengo.Simulator(channel(), **quiet), "nefsim.nengo",
            lambda: nefsim.nengo.Simulator(channel(), **quiet), rounds, 10.0)
    compare("2. decoders of a 2048-neuron ensemble (build)", "nengo.Simulator",
            lambda: nengo.Simulator(big_ensemble(), **quiet), "nefsim.nengo",
            lambda: nefsim.nengo.Simulator(big_ensemble(), **quiet), rounds, 0.0, ("build",))
    compare("3. flagship cartpole, 10 s", "nefsim.nengo (nengo.Network)",
            lambda: nefsim.nengo.Simulator(cartpole_spiking_lqr.network(), **quiet), "nefsim (model file)",
            lambda: nefsim.Simulator(nefsim.load(FLAGSHIP)), rounds, 10.0)


if __name__ == "__main__":
    main()
