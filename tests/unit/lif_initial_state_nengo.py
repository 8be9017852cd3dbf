"""The Nengo 4.0.0 figures in test_neuron_types.cpp (Lif.InitialStateIsNengos): the state
nengo.LIF(initial_state={"refractory_time": Uniform(-0.001, 0.004)}).make_state(8,
rng=RandomState(7)) draws (voltages U(0, 1) and refractory times, some of which end within the
first step), then nengo.LIF().step from it for 60 steps of 1 ms at constant currents: the spikes
of each step and the final voltages. The test does not run this; rerun it after a change to the
case and paste its output into the test:

  PYTHONPATH=/work/shared/third_party/nengo /usr/bin/python3 tests/unit/lif_initial_state_nengo.py
"""

import numpy as np

import nengo

DT, STEPS = 0.001, 60
J = np.array([1.5, 3.0, 12.0, 6.0, 0.5, 20.0, 2.2, 40.0])

drawn = nengo.LIF(initial_state={"refractory_time": nengo.dists.Uniform(-0.001, 0.004)})
state = drawn.make_state(len(J), rng=np.random.RandomState(7))
print("nengo", nengo.__version__)
print("voltage", [repr(float(v)) for v in state["voltage"]])
print("refractory_time", [repr(float(r)) for r in state["refractory_time"]])
lif = nengo.LIF()
output = np.zeros(len(J))
spikes = [[] for _ in J]
for _ in range(STEPS):
    lif.step(DT, J, output, state["voltage"], state["refractory_time"])
    for i, o in enumerate(output):
        spikes[i].append("1" if o > 0 else "0")
for s in spikes:
    print('"' + "".join(s) + '",')
print("final voltage", [repr(float(v)) for v in state["voltage"]])
