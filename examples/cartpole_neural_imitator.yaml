# Neural imitator: spiking ensembles learn online, with PES, to reproduce a teacher's command
# from the plant state. Then the teacher is switched off and the imitator balances the pole alone.
#
# Timeline (gate nodes switch each path):
#   0-290 s    the teacher (a spiking LQR, 400 neurons) balances the cart. Three exploration
#              forces push it, so that the states the imitator learns from span every
#              direction. The imitator learns: error = u_imitator - u_teacher.
#   290-300 s  learning stops and the weights are frozen. The teacher still drives, so the
#              imitator's frozen error can be read off the probes.
#   300-360 s  the teacher and the pushes are off. The imitator drives the cart alone.
#
# Seeds 0-3: the frozen error over 290-300 s is 0.46-0.57 N RMS, against a command of
# 1.6 N RMS. While learning (280-290 s) it is 0.28 N, mostly the teacher's own spike noise.
# After the switch, |theta| stays below 0.014 rad and |x| below 0.31 m until the end.
# tests/unit/test_learning.cpp checks this run.
#
# The choices that make it work (each was needed in our runs):
#  - The imitator is one 1-D ensemble per state variable, so its output is a sum of one learned
#    function per state, as the teacher's -K x is. A single 4-D ensemble of 400 neurons fits
#    the training data as well, but falls 14 s after the switch. Its extra freedom fits the
#    training states' correlations and gets the cart mode wrong.
#  - A slow push (0.05 Hz) excites the cart mode, which the faster pushes leave nearly
#    unexcited. Without it, the imitator's cart gains come out with the wrong sign and the
#    cart runs away after the switch.
#  - Each state is scaled so that its RMS during training is about 0.4 of the ensemble's
#    radius. Otherwise small states are encoded by tiny rate changes.
#  - learning_rate 3e-5. At 1e-4 and above, PES tracks the teacher from moment to moment
#    (time constant below 1 s) instead of learning the map, and the frozen weights fail.
#  - The teacher's Q weights the cart 100 times more than the flagship's. Its cart gains
#    (2.2 N/m, 5.7 N s/m) then stand above its own spike noise. With the flagship's 0.22 N/m,
#    the imitator keeps the pole up but the cart drifts about 3 m in 20 s.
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
  - {pre: teacher_on, post: plant, synapse: null}
  - {pre: push_slow, post: exploration, synapse: null}
  - {pre: push_mid, post: exploration, synapse: null}
  - {pre: push_fast, post: exploration, synapse: null}
  - {pre: exploration, post: plant, synapse: null}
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
  - {pre: imitator_on, post: plant, synapse: null}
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
  - {name: theta_weights, target: from_theta, sample_every: 1.0}
