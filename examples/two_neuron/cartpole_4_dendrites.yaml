# The paper's smallest controller (its MATLAB experiment 1): two rate-coded LIF neurons with
# four dendrites each (x, x_dot, theta, theta_dot) balance the pole and hold the cart, on the
# cartpole of the open-source code the paper used (Brunton et al.): pole mass 1 kg (a point
# mass on a massless rod), cart mass 5 kg, rod length 2 m, g 10 m/s^2, cart damping 1 N s/m.
# Angles are from upright (the MATLAB code's theta = pi), so the run starts 0.2 rad off it.
#
# Gains: LQR with the paper's Q = diag(1, 1, 10, 10), R = 1e-4 on this plant's linearization,
#   K = [-100, -210.94, -1763.79, -833.75],  u = -K x.
# Inputs: a spike encoder rate-codes each state value at 10 kHz per unit (the paper's Lu.i
#   scale), one signed spike train per dendrite.
# Neurons: membrane_lif, the paper's C dV/dt = -g_leak (V - V_leak) + I_syn with C = 1 and
#   g_leak = 0.01 (tau_mem = 100 s), threshold 1, reset 0; gain 1 and bias 0, so a dendrite's
#   weight is the charge one input spike delivers. Neuron 0 has weights -0.1 K and fires for
#   u > 0, neuron 1 has +0.1 K and fires for u < 0; no synapse is the paper's summing junction.
#   Nearly a perfect integrator, each fires at 0.1 x 10 kHz x |u| = 1000 |u| Hz.
# Output: the two spike trains, filtered by a 10 ms Lowpass and scaled by +-1/1000 N per Hz,
#   are the force (the passthrough node `force`).
# Both signs of the perturbation: this file starts at +0.2 rad; run the other with
#   --set 'nodes.plant.model.initial_angles=[-0.2]' (examples/paper/two_neuron.yaml runs both).
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 5.0, cart_damping: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 10.0, initial_angles: [0.2]}
  - name: dendrites
    model: {type: spike_encoder, size: 4, rate: 10000}
  - {name: force, size_in: 1}
ensembles:
  - name: ctrl
    n_neurons: 2
    dimensions: 1
    neuron: {type: membrane_lif, c_mem: 1.0, g_leak: 0.01, v_leak: 0.0, v_th: 1.0, v_reset: 0.0, v_min: 0.0}
    gain: [1, 1]
    bias: [0, 0]
connections:
  - {pre: plant, post: dendrites, synapse: null}
  - pre: dendrites
    post: ctrl.neurons
    transform: [[10.0, 21.094492, 176.379352, 83.374957],
                [-10.0, -21.094492, -176.379352, -83.374957]]
    synapse: null
  - {pre: ctrl.neurons, post: force, transform: [[0.001, -0.001]], synapse: 0.01}
  - {pre: force, post: plant}
probes:
  - {name: state, target: plant}
  - {name: force, target: force}
  - {name: spikes, target: ctrl.neurons, attr: spikes}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
