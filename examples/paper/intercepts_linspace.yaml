# tab:performance_metrics_linspace: 100 neurons with intercepts evenly spaced over +-r.
model: ../cartpole_spiking_lqr.yaml
axes:
  ensembles.ctrl.intercepts:
    - {linspace: [-1.0, 1.0]}    # as the paper writes it: its last neuron has intercept 1 and never fires, so this row fails
    - {linspace: [-0.99, 0.99]}  # the nearest range every neuron can fire in
    - {linspace: [-0.75, 0.75]}
    - {linspace: [-0.5, 0.5]}
    - {linspace: [-0.25, 0.25]}
    - {linspace: [-0.1, 0.1]}
seeds: [0]
# The first row fails by design (see above): an expected failure.
allow_failures: true
