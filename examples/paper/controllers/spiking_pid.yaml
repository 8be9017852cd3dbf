# Spiking PID on the cart position and the pole angle, for the controller comparison
# (examples/paper/controllers.yaml, the paper's tab:var_models and tab:neurocomparisonmet).
#
# Derived from examples/cartpole_spiking_pid.yaml, which controls the pole angle only and lets
# the cart drift (8 m in 10 s). The paper's comparison controls both, so here the proportional
# and derivative terms act on the whole state: they are the flagship's LQR gains,
# u = 0.2236 x + 1.310 x_dot + 56.16 theta + 19.14 theta_dot (K = [-0.2236, -1.310, -56.16, -19.14],
# u = -K x; the example keeps only the last two). The integral term is the example's: a
# 100-neuron NEF integrator of theta, added with Ki = 0.5 (the middle of the paper's Ki study).
# So this is the spiking LQR (cartpole_spiking_lqr.yaml) plus an integral on the pole angle:
# with `--set connections.ki.transform=0` it runs as the flagship does (the same neurons, since
# the ensemble keeps its name and the network seed).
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
  - {name: pd, pre: plant, post: ctrl, transform: [[0.2236, 1.310, 56.16, 19.14]]}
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
