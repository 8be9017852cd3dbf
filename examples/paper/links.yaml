# tab:ensemble_metric and tab:Loihi_metric: 1 to 4 links on the cart, 100 neurons, on the
# reference backend and on the loihi backend.
model:
  - ../cartpole_spiking_lqr.yaml
  - ../double_pendulum_spiking_lqr.yaml
  - ../triple_pendulum_spiking_lqr.yaml
  - ../four_link_pendulum_spiking_lqr.yaml
seeds: [0]
backends: [reference, loihi]
# The four-link row on the loihi backend fails (its poles fall, as the paper's do): an expected failure.
allow_failures: true
