# The paper's MATLAB experiment 2: two rate-coded LIF neurons with three dendrites each
# (x_dot, theta, theta_dot) balance the pole; the cart position is not fed back, so the cart
# is free to drift (the paper's configuration for the 3-input Lu.i board). Everything else is
# cartpole_4_dendrites.yaml's: Brunton et al.'s cartpole (pole 1 kg on a 2 m massless rod, cart
# 5 kg, g 10 m/s^2, cart damping 1 N s/m), the LQR gains of Q = diag(1, 1, 10, 10), R = 1e-4
# without the x column (K = [-210.94, -1763.79, -833.75] on x_dot, theta, theta_dot), 10 kHz
# per unit input spike trains, membrane_lif neurons with tau_mem 100 s, weights -+0.1 K, and a
# 10 ms output filter at 1/1000 N per Hz. Starts at +0.2 rad; the other sign with
# --set 'nodes.plant.model.initial_angles=[-0.2]'.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 5.0, cart_damping: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 10.0, initial_angles: [0.2]}
  - name: dendrites
    model: {type: spike_encoder, size: 3, rate: 10000}
  - {name: force, size_in: 1}
ensembles:
  - name: ctrl
    n_neurons: 2
    dimensions: 1
    neuron: {type: membrane_lif, c_mem: 1.0, g_leak: 0.01, v_leak: 0.0, v_th: 1.0, v_reset: 0.0, v_min: 0.0}
    gain: [1, 1]
    bias: [0, 0]
connections:
  - {pre: "plant[1:4]", post: dendrites, synapse: null}
  - pre: dendrites
    post: ctrl.neurons
    transform: [[21.094492, 176.379352, 83.374957],
                [-21.094492, -176.379352, -83.374957]]
    synapse: null
  - {pre: ctrl.neurons, post: force, transform: [[0.001, -0.001]], synapse: 0.01}
  - {pre: force, post: plant}
probes:
  - {name: state, target: plant}
  - {name: force, target: force}
  - {name: spikes, target: ctrl.neurons, attr: spikes}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
