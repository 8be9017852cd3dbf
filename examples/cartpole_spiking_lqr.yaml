# The flagship example: the cartpole balanced by LQR computed by 100 spiking LIF neurons.
# The connection into the ensemble applies -K (designed on the plant's linearization), so the
# ensemble represents the command u = -K x and its decoded, filtered value drives the cart.
# The radius (15 N) covers the largest command of the run: the non-spiking LQR
# (cartpole_lqr.yaml) peaks at |u| = 11 N from the initial 0.2 rad; the rest is margin for the
# spiking command, which overshoots a little (11.6 N here).
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
ensembles:
  - {name: ctrl, n_neurons: 100, dimensions: 1, radius: 15}
connections:
  - {pre: plant, post: ctrl, transform: {lqr: {plant: plant, Q: [1, 1, 1.0e4, 1.0e3], R: 20}}}
  - {pre: ctrl, post: plant, synapse: 0.005}
probes:
  - {name: state, target: plant}
  - {name: force, target: ctrl, synapse: 0.005}
  - {name: ctrl_spikes, target: ctrl.neurons, attr: spikes}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
