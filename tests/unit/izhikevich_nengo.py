"""The Nengo 4.0.0 figures in test_izhikevich.cpp, printed by Nengo itself: nengo.Izhikevich's
step for 300 steps of 1 ms from given voltages and recoveries (spikes per step and the final
state), its rates (settled_firingrate), gain_bias (NeuronType's numerical inversion) and
max_rates_intercepts, for the default (regular spiking) and a chattering parameter set. The test
does not run this; rerun it after a change to the case and paste its output into the test:

  PYTHONPATH=/work/shared/third_party/nengo /usr/bin/python3 tests/unit/izhikevich_nengo.py
"""

import numpy as np

import nengo

DT, STEPS = 0.001, 300
V0 = np.array([0.3, -70.0, -65.0, 10.0, 0.9])
U0 = np.array([0.0, -14.0, 2.0, 0.0, -3.0])
J = np.array([-50.0, 5.0, 10.0, 25.0, 3.0])

for label, neuron_type in [
    ("default", nengo.Izhikevich()),
    ("chattering", nengo.Izhikevich(reset_voltage=-50, reset_recovery=2, tau_recovery=0.03)),
]:
    print(label)
    voltage, recovery, output = V0.copy(), U0.copy(), np.zeros(5)
    spikes = [[] for _ in V0]
    for _ in range(STEPS):
        neuron_type.step(DT, J, output, voltage, recovery)
        for i, o in enumerate(output):
            spikes[i].append("1" if o > 0 else "0")
    for s in spikes:
        print('"' + "".join(s) + '",')
    print("voltage", [repr(float(v)) for v in voltage])
    print("recovery", [repr(float(u)) for u in recovery])
    rates_J = np.array([-40.0, 0.0, 3.7, 5.0, 12.5, 40.0])
    print("rates", [repr(float(r)) for r in neuron_type.rates(rates_J, 1.0, 0.0)[:, 0]])
    gain, bias = neuron_type.gain_bias(np.array([150.0, 250.0, 330.0]),
                                       np.array([-0.5, 0.1, 0.6]))
    print("gain", [repr(float(g)) for g in gain])
    print("bias", [repr(float(b)) for b in bias])
    max_rates, intercepts = neuron_type.max_rates_intercepts(np.array([10.0, 4.0]),
                                                             np.array([2.0, -1.0]))
    print("max_rates", [repr(float(r)) for r in max_rates])
    print("intercepts", [repr(float(c)) for c in intercepts])
