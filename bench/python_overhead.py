#!/usr/bin/python3
"""The per-step cost of a Python-callable node, against the same network with a C++ constant
node in its place, in one process (medians of ROUNDS runs; this machine is noisy).

    PYTHONPATH=build/python bench/python_overhead.py [ROUNDS]
"""
import nefsim  # noqa: I001  (before numpy: nefsim's OpenBLAS kernels)

import statistics
import sys
import time

STEPS = 20000


def network(python):
    net = nefsim.Network(seed=0)
    if python:
        stim = net.node("stim", output=lambda t: 0.5)
    else:
        stim = net.node("stim", output=[0.5])
    a = net.ensemble("a", 100, 1)
    net.connect(stim, a)
    net.probe("a", a, synapse=0.01)
    return net


def seconds_per_step(python):
    sim = nefsim.Simulator(network(python))
    start = time.perf_counter()
    sim.run_steps(STEPS)
    return (time.perf_counter() - start) / STEPS


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    native, python = [], []
    for _ in range(rounds):  # interleaved, so that drift hits both alike
        native.append(seconds_per_step(False))
        python.append(seconds_per_step(True))
    n, p = statistics.median(native), statistics.median(python)
    print(f"100-neuron ensemble fed by a constant node: {n * 1e6:.2f} us/step (median of {rounds})")
    print(f"the same fed by a Python function f(t):    {p * 1e6:.2f} us/step")
    print(f"a Python-callable node costs {(p - n) * 1e6:.2f} us/step")
    # A bare Python call of the same function, for what a call costs by itself.
    f = lambda t: 0.5  # noqa: E731
    start = time.perf_counter()
    for i in range(STEPS):
        f(i * 0.001)
    print(f"a bare Python call of it:                  {(time.perf_counter() - start) / STEPS * 1e6:.2f} us")


if __name__ == "__main__":
    main()
