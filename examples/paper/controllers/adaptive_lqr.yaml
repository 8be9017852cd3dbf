# Adaptive spiking LQR on the flagship's cartpole, for the controller comparison
# (examples/paper/controllers.yaml, the paper's tab:var_models and tab:neurocomparisonmet).
#
# Derived from examples/cartpole_adaptive_lqr.yaml. The one change: the pole weighs 1 kg, as in
# every other row of the comparison, instead of the example's 1.5 kg, so the gains are designed
# on the plant itself (the example's separate `design` node is not needed and is dropped).
# Everything else is the example's: the spiking LQR (100 neurons, radius 15) plus a 400-neuron
# 4-D ensemble of the state whose PES-learned connection adds a force correction, with minus
# the LQR command (scaled by 1/10, rate x10) as its error (feedback-error learning). On the
# nominal plant there is no model error to learn; the correction still learns whatever the LQR
# keeps asking for, which is what the paper's row compares (faster convergence, more overshoot).
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}], gravity: 9.81,
            initial_angles: [0.2]}
  - {name: force, size_in: 1}  # the LQR command plus the learned correction, the cart's input
ensembles:
  - {name: ctrl, n_neurons: 100, dimensions: 1, radius: 15}
  - {name: adapt, n_neurons: 400, dimensions: 4}
connections:
  - {pre: plant, post: ctrl, transform: {lqr: {plant: plant, Q: [1, 1, 1.0e4, 1.0e3], R: 20}}}
  - {pre: ctrl, post: force, synapse: 0.005}
  - {pre: force, post: plant, synapse: null}
  - {pre: plant, post: adapt, transform: [0.25, 0.4, 2.5, 1.6]}
  - {name: correction, pre: adapt, post: force, function: {zero: 1},
     learning_rule: {pes: {learning_rate: 1.0e-3}}}
  - {pre: ctrl, post: correction.learning_rule, transform: -0.1}
probes:
  - {name: state, target: plant}
  - {name: force, target: force}
  - {name: lqr_command, target: ctrl, synapse: 0.005}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
