# Adaptive spiking LQR: the flagship controller (cartpole_spiking_lqr.yaml) on a plant whose pole
# is 50 % heavier than the one its gains were designed on, plus an ensemble that learns a
# correction online with PES.
#
# `design` is the nominal plant, used only to compute the gains. It is never driven and rests
# exactly upright, so simulating it changes nothing. `plant` is the real one: pole mass 1.5 kg.
#
# `adapt` represents the state error (the state, since the setpoint is 0), scaled into its unit
# ball. Its learned connection adds a force u_a to the cart. The learned connection starts at
# zero ({zero: 1}). Its error is minus the LQR command, scaled by 1/10 (feedback-error
# learning): PES moves u_a towards whatever the LQR is still asking for, so u_a grows to supply
# the part of the command the mismatched gains lack.
#
# The comparison is this file with learning_rate 0, which is the plain spiking LQR (u_a stays 0).
# Seed 0, 10 s, theta IAE, fixed -> adaptive:
#   reference    0.228 -> 0.164  (the nominal plant with the fixed controller: 0.200)
#   loihi_float  0.224 -> 0.163
#   loihi        0.225 -> 0.167  (7-bit traces, 8-bit weights, errors in steps of 0.01)
# tests/unit/test_learning.cpp runs the comparison over 3 s on reference and loihi.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: design
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}], gravity: 9.81}
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.5, length: 2.0}], gravity: 9.81,
            initial_angles: [0.2]}
  - {name: force, size_in: 1}  # the LQR command plus the learned correction, the cart's input
ensembles:
  - {name: ctrl, n_neurons: 100, dimensions: 1, radius: 15}
  - {name: adapt, n_neurons: 400, dimensions: 4}
connections:
  - {pre: plant, post: ctrl, transform: {lqr: {plant: design, Q: [1, 1, 1.0e4, 1.0e3], R: 20}}}
  - {pre: ctrl, post: force, synapse: 0.005}
  - {pre: force, post: plant, synapse: null}
  # x, x_dot, theta, theta_dot over the ranges of this run: about 2 m, 1.3 m/s, 0.2 rad, 0.3 rad/s.
  - {pre: plant, post: adapt, transform: [0.25, 0.4, 2.5, 1.6]}
  - {name: correction, pre: adapt, post: force, function: {zero: 1},
     learning_rule: {pes: {learning_rate: 1.0e-3}}}
  # The error is -u / 10 and the rate 10x, which learns exactly as (-u, 1e-4) does. It keeps
  # the error within the +-1.27 a Loihi chip can receive, so the file runs unchanged there.
  - {pre: ctrl, post: correction.learning_rule, transform: -0.1}
probes:
  - {name: state, target: plant}
  - {name: force, target: force}
  - {name: lqr_command, target: ctrl, synapse: 0.005}
  - {name: correction_weights, target: correction, sample_every: 0.1}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
