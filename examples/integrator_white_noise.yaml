# A NEF integrator (Nengo's: a recurrent connection with synapse tau and transform 1, the input
# through transform tau) fed with white noise of std 0.3: dx/dt = u, so x is a random walk whose
# variance grows as 0.3^2 t (0.18 after 2 s). tests/unit/test_processes.cpp checks that growth
# over many such integrators; here one runs, and its neurons get a little noise of their own.
seed: 1
dt: 0.001
duration: 2.0
nodes:
  - {name: u, output: {white_noise: {std: 0.3}}}
ensembles:
  - name: x
    n_neurons: 200
    dimensions: 1
    # Nengo's Ensemble.noise: added to each neuron's input current every step.
    noise: {white_noise: {std: 0.002}}
connections:
  - {pre: u, post: x, transform: 0.1, synapse: 0.1}
  - {pre: x, post: x, synapse: 0.1}
probes:
  - {name: u, target: u}
  - {name: x, target: x, synapse: 0.01}
  - {name: x_current, target: "x.neurons[0:5]", attr: current}
