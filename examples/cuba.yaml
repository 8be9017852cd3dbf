# Brian2's CUBA benchmark (Brian2's examples/CUBA.py, after Vogels & Abbott 2005, J. Neurosci.
# 25:10786): 4,000 current-based leaky integrate-and-fire neurons, 3,200 excitatory and 800
# inhibitory, each pair connected with probability 0.02, firing irregularly at ~5.6 Hz with no
# external input (the initial voltages start it). Units are SI: volts and seconds.
#
# Brian2 writes, with v, ge, gi in volts:
#   dv/dt = (ge + gi - (v - El)) / taum  (unless refractory),  dge/dt = -ge/taue,  dgi/dt = -gi/taui
#   threshold v > Vt, reset v = Vr, refractory 5 ms, on_pre ge += we (i < 3200) or gi += wi,
#   taum 20 ms, taue 5 ms, taui 10 ms, Vt -50 mV, Vr -60 mV, El -49 mV, v(0) ~ U(Vr, Vt),
#   we = 60 x 0.27 / 10 mV = 1.62 mV, wi = -20 x 4.5 / 10 mV = -9 mV, dt 0.1 ms, 1 s.
#
# Neurons: membrane_lif, C dV/dt = -g_leak (V - V_leak) + I, is Brian's equation with C = taum,
# g_leak = 1 and I = ge + gi; V_leak = El, V_th = Vt, V_reset = Vr, tau_ref 5 ms (V held at Vr,
# as Brian's "unless refractory"), and v_min far below anything inhibition reaches (Brian has no
# lower rail). Its default initial voltage is Brian's U(Vr, Vt). Gain 1 and bias 0, so the input
# of each neuron is the raw current: a connection into .neurons is scaled by the gain.
#
# Synapses: ge and gi are the outputs of the E and I connections' Lowpass(taue) and
# Lowpass(taui). A spike in nefsim is amplitude / dt = 1 / dt in one step; the discretised,
# unit-area Lowpass (y[k] = a y[k-1] + (1 - a) x[k], a = exp(-dt / tau)) turns it into
# y = w (1 - a) / dt a^k, k >= 0, whose charge (sum of y dt) is w. Brian's exact integration
# gives ge(t) = we exp(-t / taue) after the spike, whose average over step k is
# we (1 - a) (taue / dt) a^k, and it is that average, not the value at the step's start, that
# charges Brian's membrane over the step (its exact solution integrates ge(t) through the step;
# nefsim's membrane_lif holds the step's input constant). So w = we taue makes nefsim's input
# equal Brian's ge averaged over every step, and the charge per spike equal (we taue):
#   w_e = 1.62 mV x 5 ms = 8.1e-6 V s,   w_i = -9 mV x 10 ms = -9e-5 V s.
# (Matching the jump instead, w (1 - a) / dt = we, gives w = we dt / (1 - a) = 8.18e-6, 1%
# more charge per spike than Brian's.)
#
# Connectivity: Brian's Ce.connect('i<3200', p=0.02) and Ci.connect('i>=3200', p=0.02) pair
# every presynaptic neuron of the slice with every neuron, itself included (Brian's connect
# allows i == j unless told not to): random_sparse from the sliced neurons, allow_self true.
#
# Brian2 2.5 (seed 1) fires about 22,500 spikes in the 1 s, 5.6 Hz a neuron; bench/
# cuba_vs_brian2.py runs both over 10 seeds and compares rates, CVs and Fano factors
# (bench/README.md has the figures).
seed: 1
dt: 0.0001
duration: 1.0
ensembles:
  - name: P
    n_neurons: 4000
    dimensions: 1
    neuron: {type: membrane_lif, c_mem: 0.02, g_leak: 1.0, v_leak: -0.049, v_th: -0.050,
             v_reset: -0.060, v_min: -1.0, tau_ref: 0.005}
    gain: 1
    bias: 0
connections:
  - name: excitatory
    pre: "P.neurons[0:3200]"
    post: P.neurons
    transform: {random_sparse: {p: 0.02, weight: 8.1e-6, allow_self: true}}
    synapse: {lowpass: 0.005}
  - name: inhibitory
    pre: "P.neurons[3200:4000]"
    post: P.neurons
    transform: {random_sparse: {p: 0.02, weight: -9.0e-5, allow_self: true}}
    synapse: {lowpass: 0.010}
probes:
  - {name: spikes, target: P.neurons, attr: spikes}
