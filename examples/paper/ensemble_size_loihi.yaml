# tab:core_area_metrics: the same ensembles on the loihi backend (cores, utilization, areas,
# energy per inference), with the control metrics the chip's emulator gives.
model: ../cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.n_neurons: [2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048]
seeds: [0]
backends: [loihi]
paper_tables: [paper_tables/tab_core_area_metrics.csv]
# The 2-neuron row's pole falls (as in the paper): an expected failure.
allow_failures: true
