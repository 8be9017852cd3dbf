# The cartpole under sliding-mode control: the sliding surface s = C x is designed on the
# plant's linearization (models/src/sliding_mode.cpp explains how), the control drives s to 0 at
# rate eta and holds it there, with a boundary layer against chattering.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
  - name: smc
    model: {type: sliding_mode, plant: plant, Q: [1, 1, 1.0e4, 1.0e3], eta: 5.0, boundary_layer: 0.05,
            force_limit: 50}
# Both connections are unfiltered (synapse: null): the controller reads the state of the step's
# start and its command is held over the step, the paper's non-spiking baseline u = f(x). The
# default 5 ms synapse would put two low-pass filters in the loop.
connections:
  - {pre: plant, post: smc, synapse: null}
  - {pre: smc, post: plant, synapse: null}
probes:
  - {name: state, target: plant}
  - {name: force, target: smc}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
