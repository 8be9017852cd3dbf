# tab:var_models and tab:neurocomparisonmet: the paper's comparison of controllers on one
# cartpole (1 kg cart, 1 kg pole of 2 m, g = 9.81, theta0 = 0.2 rad), four spiking and four
# non-spiking, each controlling both the cart position and the pole angle, 10 s from rest,
# seed 0, reference backend: the seven control metrics and the CPU figures of each run.
#
# The shipped examples are used unchanged where they fit; controllers/ holds the variants, each
# with a header saying how and why it differs from the example it comes from:
#  - controllers/adaptive_lqr.yaml: the example's pole is 1.5 kg (a model error to adapt to);
#    here it is the flagship's 1 kg, as in every other row.
#  - controllers/spiking_pid.yaml and controllers/pid.yaml: the examples hold the pole angle only
#    and let the cart drift; here P and D are the LQR's gains on the whole state, plus an
#    integral of theta with the same Ki = 0.5 in both.
#  - controllers/neural_imitator.yaml: the imitator after its 290 s of PES training
#    (controllers/neural_imitator_training.yaml), frozen and started from 0.2 rad like the others.
#    The metrics have no time window, so a 10 s run of the trained network is the only way to
#    measure it after training; controllers/make_neural_imitator.py writes it from the training run.
#  - the last row, controllers/neural_imitator_training.yaml, is that training run itself
#    (360 s: teacher and pushes, learning, then the imitator alone), for the CPU cost of
#    learning. Its control metrics cover the whole run, mostly the teacher's.
#
# `metrics` is set here for every row, so all rows have the same definitions: theta (the pole
# angle, as in the paper's table) and x (the cart). The cart starts at its reference, so x has no
# initial deviation: its rise time, overshoot and settling time are null and its IAE, ITAE, SSE
# and ISC measure how far the cart strays while the pole is caught.
model:
  - ../cartpole_spiking_lqr.yaml
  - controllers/adaptive_lqr.yaml
  - controllers/spiking_pid.yaml
  - controllers/neural_imitator.yaml
  - ../cartpole_lqr.yaml
  - controllers/pid.yaml
  - ../cartpole_mpc.yaml
  - ../cartpole_sliding_mode.yaml
  - controllers/neural_imitator_training.yaml
axes:
  metrics:
    - [{name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05},
       {name: x, type: control, signal: state, index: 0, control: force, reference: 0.0, band: 0.05}]
seeds: [0]
backends: [reference]
