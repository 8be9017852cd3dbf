# A communication channel as a part to include (chain.yaml includes it twice): a passthrough
# input feeding an ensemble that represents it. Run alone, it passes a constant.
seed: 1
dt: 0.001
duration: 1.0
nodes:
  - {name: in, size_in: 1}
ensembles:
  - {name: a, n_neurons: 100, dimensions: 1}
connections:
  - {pre: in, post: a, synapse: null}
probes:
  - {name: a, target: a, synapse: 0.01}
