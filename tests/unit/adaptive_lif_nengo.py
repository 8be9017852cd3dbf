"""The Nengo 4.0.0 figures in test_adaptive_lif.cpp (AdaptiveLif.MatchesNengo): four AdaptiveLIF
neurons driven straight through their .neurons (gain 1, bias 0, no synapse) for 1000 steps of
1 ms, from the initial voltages nefsim's Rng(21) draws. The test does not run this; rerun it
after a change to the case and paste its output into the test:

  T=../shared/third_party
  PYTHONPATH=$T/nengo /usr/bin/python3 tests/unit/adaptive_lif_nengo.py
"""

import numpy as np

import nengo

DT, STEPS = 0.001, 1000
V0 = [0.03096186157725811, 0.80672273583405907, 0.68168062192447298, 0.31989908605576267]


def current(t):
    # Three constant currents and one that varies; Nengo's step k (from 1) reads t = k dt.
    return [1.5, 3.0, 12.0, 6.0 + 5.0 * np.sin(2 * np.pi * 3 * t)]


with nengo.Network() as net:
    stim = nengo.Node(current)
    neuron_type = nengo.AdaptiveLIF(tau_n=0.1, inc_n=0.05, initial_state={"voltage": np.array(V0)})
    ens = nengo.Ensemble(4, 1, neuron_type=neuron_type, gain=np.ones(4), bias=np.zeros(4))
    nengo.Connection(stim, ens.neurons, synapse=None)
    spikes = nengo.Probe(ens.neurons, "output")
    voltage = nengo.Probe(ens.neurons, "voltage")
    adaptation = nengo.Probe(ens.neurons, "adaptation")

with nengo.Simulator(net, dt=DT, progress_bar=False) as sim:
    sim.run_steps(STEPS)

print("nengo", nengo.__version__)
print("spikes", [int(c) for c in (sim.data[spikes] > 0).sum(axis=0)])
print("voltage", [repr(float(v)) for v in sim.data[voltage][-1]])
print("adaptation", [repr(float(n)) for n in sim.data[adaptation][-1]])
print("adaptation at step 500", [repr(float(n)) for n in sim.data[adaptation][499]])
