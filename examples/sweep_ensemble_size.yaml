model: cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.n_neurons: [2, 16, 128]
seeds: [0]
