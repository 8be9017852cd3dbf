"""The Nengo 4.0.0 figures in test_rates_to_spikes.cpp (RatesToSpikes.RegularTanhIsNengos):
nengo.RegularSpiking(nengo.Tanh(tau_ref=0.0025)) stepped as Nengo's builder steps it (the base's
step turns the currents into rates, RegularSpiking.step turns those into spikes) for 200 steps
of 1 ms from the given voltages. The test does not run this; rerun it after a change to the
case and paste its output into the test:

  PYTHONPATH=/work/shared/third_party/nengo /usr/bin/python3 tests/unit/rates_to_spikes_nengo.py
"""

import numpy as np

import nengo

DT, STEPS = 0.001, 200
V0 = np.array([0.1, 0.5, 0.9, 0.0, 0.75])


def current(k):
    # Step k (from 1): four constant currents, one of them negative, and one that varies.
    return np.array([-1.5, -0.2, 0.3, 2.0, 1.5 * np.sin(2 * np.pi * 5 * k * DT)])


neuron_type = nengo.RegularSpiking(nengo.Tanh(tau_ref=0.0025), amplitude=0.5)
voltage = V0.copy()
rate = np.zeros(5)
output = np.zeros(5)
counts = [[] for _ in V0]
for k in range(1, STEPS + 1):
    neuron_type.base_type.step(DT, current(k), rate)
    neuron_type.step(DT, rate, output, voltage)
    for i, o in enumerate(output):
        counts[i].append(int(round(o * DT / neuron_type.amplitude)))

print("nengo", nengo.__version__)
for c in counts:
    print('"' + "".join("-" if n < 0 else str(n) for n in c) + '",')
print("voltage", [repr(float(v)) for v in voltage])
