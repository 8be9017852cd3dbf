# The paper's double pendulum on a cart (DPC): 2 links of bob mass 0.5 kg and length 1.0 m (tab:expcontrol),
# initial angles 0.2, 0.18 rad, and a 1 kg cart (the paper does not state the cart mass).
# LQR weights as in the paper: Q = 1 on x and x_dot, 1e4 on each angle, 1e3 on each angular
# velocity; R = 20.
seed: 0
dt: 0.001
duration: 20.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 0.5, length: 1.0}, {mass: 0.5, length: 1.0}],
            gravity: 9.81, initial_angles: [0.2, 0.18]}
  - name: lqr
    model: {type: lqr, plant: plant, Q: [1, 1, 1.0e4, 1.0e3, 1.0e4, 1.0e3], R: 20}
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
  - {name: theta1, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
  - {name: theta2, type: control, signal: state, index: 4, control: force, reference: 0.0, band: 0.05}
