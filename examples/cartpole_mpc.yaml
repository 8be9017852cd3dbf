# The cartpole under linear MPC with the LQR's weights: re-planned every 10 ms over a 20-step
# (0.2 s) horizon with the LQR cost-to-go as terminal cost, and the force bounded to +-10 N,
# below the 11 N the unconstrained LQR asks for at the start (cartpole_lqr.yaml).
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
  - name: mpc
    model: {type: mpc, plant: plant, Q: [1, 1, 1.0e4, 1.0e3], R: 20, horizon: 20, sample_time: 0.01,
            force_limit: 10}
# Both connections are unfiltered (synapse: null): the controller reads the state of the step's
# start and its command is held over the step, the paper's non-spiking baseline u = f(x). The
# default 5 ms synapse would put two low-pass filters in the loop.
connections:
  - {pre: plant, post: mpc, synapse: null}
  - {pre: mpc, post: plant, synapse: null}
probes:
  - {name: state, target: plant}
  - {name: force, target: mpc}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
