# Spiking PID on the pole angle: 100 LIF neurons represent the command
#   u = Kp theta + Kd theta_dot + Ki integral(theta) dt,
# with Kp and Kd the LQR gains of this plant for theta and theta_dot (cartpole_spiking_lqr.yaml's
# K = [-0.224, -1.31, -56.16, -19.14], u = -K x), so Ki = 0 is the LQR's pole-angle part alone.
# The integral is a neural integrator: 100 neurons whose recurrent connection (transform 1)
# and input (transform tau) share one Lowpass(tau), the NEF's standard integrator.
# Only the pole angle is controlled: without the cart terms the cart drifts.
# examples/paper/pid_ki.yaml sweeps Ki from 0 to 1 (the paper's tab:ki_metrics).
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}], gravity: 9.81, initial_angles: [0.2]}
ensembles:
  - {name: ctrl, n_neurons: 100, dimensions: 1, radius: 15}
  - {name: integral, n_neurons: 100, dimensions: 1, radius: 0.3}
connections:
  - {name: pd, pre: "plant[2:4]", post: ctrl, transform: [[56.16, 19.14]]}
  - {name: integrate, pre: "plant[2]", post: integral, transform: 0.1, synapse: 0.1}
  - {name: recurrent, pre: integral, post: integral, synapse: 0.1}
  - {name: ki, pre: integral, post: ctrl, transform: 0.5}
  - {pre: ctrl, post: plant, synapse: 0.005}
probes:
  - {name: state, target: plant}
  - {name: force, target: ctrl, synapse: 0.005}
  - {name: integral, target: integral, synapse: 0.01}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
