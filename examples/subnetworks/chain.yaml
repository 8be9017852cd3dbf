# Two copies of one subnetwork file in series (docs/model-files.md, Subnetworks): a sine passes
# through left.a and then right.a, the second copy resized. Each copy's ensemble is seeded by its
# qualified name, so the two draw different neurons. The output is the sine through the three
# lowpass synapses on its way (5 ms, 5 ms and the probe's 10 ms), which the test checks.
seed: 1
dt: 0.001
duration: 2.0
networks:
  - {name: left, file: channel.yaml}
  - {name: right, file: channel.yaml, set: {ensembles.a.n_neurons: 200}}
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 0.8}}}
connections:
  - {pre: stim, post: left.in, synapse: 0.005}
  - {pre: left.a, post: right.in, synapse: 0.005}
probes:
  - {name: stim, target: stim}
  - {name: out, target: right.a, synapse: 0.01}
