# A seed for fuzz_model_file: a model and "#set" lines, which the target applies as --set.
#set ensembles.a.n_neurons=16
#set ensembles.a.intercepts={uniform: [-0.5, 0.5]}
#set connections.1.synapse=0.01
#set nodes.stim.output.sine.frequency=2
#set probes.b.synapse=null
seed: 1
dt: 0.001
duration: 1.0
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 1.0}}}
ensembles:
  - {name: a, n_neurons: 100, dimensions: 1, max_rates: {uniform: [200, 400]}}
  - {name: b, n_neurons: 100, dimensions: 2, eval_points: {uniform: [-1, 1]}}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: 'b[0]', synapse: 0.005, function: square}
  - {pre: b, post: b, transform: [[0.5, 0], [0, 0.5]], solver: {lstsq_l2: {reg: 0.1}}}
probes:
  - {name: b, target: 'b[0:2]', synapse: 0.01}
  - {name: s, target: a.neurons, attr: spikes}
