# tab:performance_metrics_firing: 100 neurons with maximum rates drawn from U(low, high) Hz.
model: ../cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.max_rates:
    - {uniform: [200, 400]}
    - {uniform: [250, 400]}
    - {uniform: [300, 400]}
    - {uniform: [350, 400]}
    - {uniform: [400, 400]}
    - {uniform: [200, 300]}
    - {uniform: [250, 300]}
    - {uniform: [300, 300]}
    - {uniform: [200, 200]}
seeds: [0]
