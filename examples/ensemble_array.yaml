# An ensemble array (docs/model-files.md, Ensemble arrays; Nengo's EnsembleArray): a
# 4-dimensional value represented by four 1-D ensembles of 50 neurons, in through ea.input and
# out through ea.output, each ensemble reading and writing its own slice. The output settles at
# the input, to within the decoders' error, which the test checks.
seed: 1
dt: 0.001
duration: 1.0
nodes:
  - {name: stim, output: [0.5, -0.3, 0.8, 0.1]}
ensembles:
  - name: ea
    ensemble_array: {n_ensembles: 4, n_neurons: 50, dimensions: 1}
    max_rates: {uniform: [100, 200]}
connections:
  - {pre: stim, post: ea.input}
probes:
  - {name: out, target: ea.output, synapse: 0.01}
  - {name: spikes_0, target: ea.0.neurons}
