# The cartpole's pole angle held by PID (the paper's comparison of controllers). The error is
# e = setpoint - theta, so with theta positive toward +x the gains are negative: kp and kd are the
# LQR gains on theta and theta_dot of cartpole_lqr.yaml, ki is added. PID on the angle alone
# does not regulate the cart's position, which drifts.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
  - name: pid
    model: {type: pid, size_in: 4, index: 2, rate_index: 3, kp: -56.16, ki: -10.0, kd: -19.14}
# Both connections are unfiltered (synapse: null): the controller reads the state of the step's
# start and its command is held over the step, the paper's non-spiking baseline u = f(x). The
# default 5 ms synapse would put two low-pass filters in the loop.
connections:
  - {pre: plant, post: pid, synapse: null}
  - {pre: pid, post: plant, synapse: null}
probes:
  - {name: state, target: plant}
  - {name: force, target: pid}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
