seed: 1
dt: 0.001
duration: 10.0
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 1.0}}}
ensembles:
  - name: a
    n_neurons: 100
    dimensions: 1
    neuron: {type: lif, tau_rc: 0.02, tau_ref: 0.002}
    max_rates: {uniform: [200, 400]}
    intercepts: {uniform: [-1, 1]}
  - {name: b, n_neurons: 100, dimensions: 1}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: b, synapse: 0.005}
probes:
  - {name: stim, target: stim}
  - {name: b, target: b, synapse: 0.01}
  - {name: a_spikes, target: a.neurons, attr: spikes}
