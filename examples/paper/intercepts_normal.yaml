# tab:performance_metrics_normal: 100 neurons with intercepts drawn from N(0, std).
model: ../cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.intercepts:
    - {gaussian: [0, 0.0]}
    - {gaussian: [0, 0.1]}
    - {gaussian: [0, 0.2]}
    - {gaussian: [0, 0.3]}
    - {gaussian: [0, 0.4]}
seeds: [0]
