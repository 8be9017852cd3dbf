# The neural imitator's training run, for the controller comparison (examples/paper/controllers.yaml,
# the paper's tab:var_models and tab:neurocomparisonmet), and the source of the learned weights
# of controllers/neural_imitator.yaml.
#
# Derived from examples/cartpole_neural_imitator.yaml; the network and its timeline are the
# example's (teacher and exploration pushes 0-300 s, learning 0-290 s, the imitator alone
# 300-360 s). Two additions, neither of which changes the run:
#  - a passthrough node `force`, the sum of everything that pushes the cart (teacher, pushes,
#    imitator), so that the comparison's metrics have a control probe for ISC;
#  - a weights probe on each of the four learned connections (w_x, w_x_dot, w_theta,
#    w_theta_dot), read by controllers/make_neural_imitator.py.
# The control metrics of this run cover all 360 s, mostly the teacher under the pushes: the
# metric machinery has no time window. The comparison's imitator row is therefore the frozen
# imitator of controllers/neural_imitator.yaml, started from the same 0.2 rad as every other
# row; this row is kept for the CPU cost of learning.
#
# The example's header explains the design: one 1-D ensemble per state, three exploration
# pushes (one slow), learning rate 3e-5, and a teacher whose Q weights the cart 100 times more
# than the flagship's (Q = [100, 100, 1e4, 1e3], R = 20).
seed: 0
dt: 0.001
duration: 360.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, length: 2.0}], gravity: 9.81,
            initial_angles: [0.2]}
  - {name: push_slow, output: {sine: {frequency: 0.05, amplitude: 1.0}}}
  - {name: push_mid, output: {sine: {frequency: 0.37, amplitude: 1.0}}}
  - {name: push_fast, output: {sine: {frequency: 1.13, amplitude: 1.0}}}
  - {name: exploration, model: {type: gate, close_at: 300}}
  - {name: teacher_on, model: {type: gate, close_at: 300}}
  - {name: imitator_on, model: {type: gate, open_at: 300}}
  - {name: learning_on, model: {type: gate, close_at: 290}}
  - {name: u_imitator, size_in: 1}
  - {name: force, size_in: 1}  # everything that pushes the cart
ensembles:
  - {name: teacher, n_neurons: 400, dimensions: 1, radius: 15}
  - {name: im_x, n_neurons: 100, dimensions: 1}
  - {name: im_x_dot, n_neurons: 100, dimensions: 1}
  - {name: im_theta, n_neurons: 100, dimensions: 1}
  - {name: im_theta_dot, n_neurons: 100, dimensions: 1}
connections:
  # The teacher: u = -K x, and the exploration forces, while their gates are open.
  - {pre: plant, post: teacher, transform: {lqr: {plant: plant, Q: [100, 100, 1.0e4, 1.0e3], R: 20}}}
  - {pre: teacher, post: teacher_on}
  - {pre: teacher_on, post: force, synapse: null}
  - {pre: push_slow, post: exploration, synapse: null}
  - {pre: push_mid, post: exploration, synapse: null}
  - {pre: push_fast, post: exploration, synapse: null}
  - {pre: exploration, post: force, synapse: null}
  # The imitator: each state into its own ensemble, each ensemble's learned share into u_imitator.
  - {pre: "plant[0]", post: im_x, transform: 5}
  - {pre: "plant[1]", post: im_x_dot, transform: 2.3}
  - {pre: "plant[2]", post: im_theta, transform: 22}
  - {pre: "plant[3]", post: im_theta_dot, transform: 7}
  - {name: from_x, pre: im_x, post: u_imitator, function: zero, learning_rule: {pes: {learning_rate: 3.0e-5}}}
  - {name: from_x_dot, pre: im_x_dot, post: u_imitator, function: zero, learning_rule: {pes: {learning_rate: 3.0e-5}}}
  - {name: from_theta, pre: im_theta, post: u_imitator, function: zero, learning_rule: {pes: {learning_rate: 3.0e-5}}}
  - {name: from_theta_dot, pre: im_theta_dot, post: u_imitator, function: zero,
     learning_rule: {pes: {learning_rate: 3.0e-5}}}
  - {pre: u_imitator, post: imitator_on, synapse: null}
  - {pre: imitator_on, post: force, synapse: null}
  - {pre: force, post: plant, synapse: null}
  # The error, u_imitator - u_teacher, while learning is on; every share learns from it.
  - {pre: u_imitator, post: learning_on, synapse: null}
  - {pre: teacher, post: learning_on, transform: -1}
  - {pre: learning_on, post: from_x.learning_rule, synapse: null}
  - {pre: learning_on, post: from_x_dot.learning_rule, synapse: null}
  - {pre: learning_on, post: from_theta.learning_rule, synapse: null}
  - {pre: learning_on, post: from_theta_dot.learning_rule, synapse: null}
probes:
  - {name: state, target: plant, sample_every: 0.01}
  - {name: u_teacher, target: teacher, synapse: 0.005, sample_every: 0.01}
  - {name: u_imitator, target: u_imitator, sample_every: 0.01}
  - {name: error, target: learning_on, sample_every: 0.01}
  - {name: force, target: force, sample_every: 0.01}
  - {name: w_x, target: from_x, sample_every: 10.0}
  - {name: w_x_dot, target: from_x_dot, sample_every: 10.0}
  - {name: w_theta, target: from_theta, sample_every: 10.0}
  - {name: w_theta_dot, target: from_theta_dot, sample_every: 10.0}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
