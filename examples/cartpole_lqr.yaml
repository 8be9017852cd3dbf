# The cartpole balanced by a non-spiking LQR: the plant's state feeds the controller, whose
# force drives the cart. K is designed on the plant's own linearization about upright.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
  - name: lqr
    model: {type: lqr, plant: plant, Q: [1, 1, 1.0e4, 1.0e3], R: 20}
# Both connections are unfiltered (synapse: null): the controller reads the state of the step's
# start and its command is held over the step, the paper's non-spiking baseline u = f(x). The
# default 5 ms synapse would put two low-pass filters in the loop.
connections:
  - {pre: plant, post: lqr, synapse: null}
  - {pre: lqr, post: plant, synapse: null}
probes:
  - {name: state, target: plant}
  - {name: force, target: lqr}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
