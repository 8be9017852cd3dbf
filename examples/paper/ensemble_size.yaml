# tab:NengoMetricTable and tab:sim_perf: the flagship spiking-LQR cartpole with 2 to 2048
# neurons, 10 s each, on the reference backend (control metrics and CPU figures).
model: ../cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.n_neurons: [2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048]
seeds: [0]
backends: [reference]
paper_tables: [paper_tables/tab_NengoMetricTable.csv, paper_tables/tab_sim_perf.csv]
# The 2-neuron row's pole falls (as in the paper): an expected failure.
allow_failures: true
