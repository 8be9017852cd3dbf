# tab:performance_metrics_uniform: 100 neurons with intercepts drawn from U(-r, r).
model: ../cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.intercepts:
    - {uniform: [-1.0, 1.0]}
    - {uniform: [-0.75, 0.75]}
    - {uniform: [-0.5, 0.5]}
    - {uniform: [-0.25, 0.25]}
    - {uniform: [-0.1, 0.1]}
seeds: [0]
