# tab:comparisonmet: the paper's few-neuron controllers on Brunton et al.'s cartpole (pole 1 kg
# on a 2 m rod, cart 5 kg, g 10, cart damping 1 N s/m), from +0.2 and -0.2 rad: two rate-coded
# LIF neurons with 4 dendrites (x, x_dot, theta, theta_dot) and with 3 (no x), and the Lu.i
# single-neuron board loop (3 inputs, off-chip sign, 0.5 s count per 5 ms plant step, 5 %
# potentiometer mismatch). Each model's own duration: 10 s for the two neurons, 20 s for Lu.i.
# make_results.py adds the paper's average row: the mean of the two signs' absolute values.
model:
  - ../two_neuron/cartpole_4_dendrites.yaml
  - ../two_neuron/cartpole_3_dendrites.yaml
  - ../lui/cartpole_lui.yaml
axes:
  nodes.plant.model.initial_angles: [[0.2], [-0.2]]
seeds: [0]
backends: [reference]
