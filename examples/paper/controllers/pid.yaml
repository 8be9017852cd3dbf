# Non-spiking PID on the cart position and the pole angle, for the controller comparison
# (examples/paper/controllers.yaml, the paper's tab:var_models and tab:neurocomparisonmet).
#
# Derived from examples/cartpole_pid.yaml, which has one PID on the pole angle (kp, kd the LQR's
# theta gains, ki = -10) and lets the cart drift (4 m in 10 s). The paper's comparison controls
# both, so here a second PID acts on the cart position with the LQR's x gains (kp = -0.2236,
# kd = -1.310, no integral), and the two commands add up at the cart. The angle PID's ki is
# -0.5 instead of -10, so that the spiking and the non-spiking PID of this comparison have the
# same gains, as the two LQRs do (controllers/spiking_pid.yaml has Ki = 0.5). With ki = -10 it
# also balances (theta IAE 0.169 against 0.187 at -0.5, 22.9 % overshoot against 16.3 %, 10 s).
# Signs: e = setpoint - y, so the gains are the LQR's K (u = -K x) as printed. Both derivatives
# use the measured rates (rate_index), as the LQR does. Every connection is unfiltered
# (synapse: null), as in the other non-spiking controllers: u = f(x) of the step's start, held
# over the step.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 9.81, initial_angles: [0.2]}
  - name: pid_theta
    model: {type: pid, size_in: 4, index: 2, rate_index: 3, kp: -56.16, ki: -0.5, kd: -19.14}
  - name: pid_x
    model: {type: pid, size_in: 4, index: 0, rate_index: 1, kp: -0.2236, kd: -1.310}
  - {name: force, size_in: 1}  # the sum of the two commands
connections:
  - {pre: plant, post: pid_theta, synapse: null}
  - {pre: plant, post: pid_x, synapse: null}
  - {pre: pid_theta, post: force, synapse: null}
  - {pre: pid_x, post: force, synapse: null}
  - {pre: force, post: plant, synapse: null}
probes:
  - {name: state, target: plant}
  - {name: force, target: force}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
