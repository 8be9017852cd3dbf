, n_neurons: 100, dimensions: 1, max_rates: {uniform: [200, 400]}}
  - {name: b, n_neurons: 100, dimensions: 2, eval_points: {uniform: [-1, 1]}}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: 'b[0]', synapse: 0.005, function: square}
  - {pre: b, post: b, transform: [[0.5, 0], [0, 0.5]], solver: {lstsq_l2: {reg: 0.1}}}
probes:
  - {name: b, target: 'b[0:2]', synapse: 0.01}
  - {name: s, target: a.neurons, attr: spikes}
