# tab:ki_metrics: spiking PID on the pole angle with Kp and Kd the LQR gains of our plant
# (56.16 and 19.14; the paper's 190.61 and 78.26 belong to its plant), Ki from 0 to 1.
model: ../cartpole_spiking_pid.yaml
axes:
  connections.ki.transform: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
seeds: [0]
paper_tables: [{file: paper_tables/tab_ki_metrics.csv, key: ki}]
