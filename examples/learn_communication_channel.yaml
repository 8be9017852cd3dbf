# PES learns a communication channel from zero decoders (issue 5's model, as written, with probes).
# `learned` starts at zero. Its error is post - stim, and PES drives it towards zero.
# Seed 0: the error's RMS falls from 0.57 (the sine itself) to about 0.05 within 8 s.
# The weights probe shows the decoders moving.
# tests/unit/test_learning.cpp and bench/bench_engine.cpp (BM_PesChannel) run this file.
seed: 0
dt: 0.001
duration: 10.0
nodes:
  - {name: stim, output: {sine: {frequency: 0.5, amplitude: 0.8}}}
  - {name: error, size_in: 1}
ensembles:
  - {name: pre, n_neurons: 100, dimensions: 1}
  - {name: post, n_neurons: 100, dimensions: 1}
connections:
  - {pre: stim, post: pre}
  - {name: learned, pre: pre, post: post, function: zero, learning_rule: {pes: {learning_rate: 1.0e-4}}}
  - {pre: post, post: error}
  - {pre: stim, post: error, transform: -1}
  - {pre: error, post: learned.learning_rule}
probes:
  - {name: error, target: error}
  - {name: weights, target: learned, sample_every: 0.1}
