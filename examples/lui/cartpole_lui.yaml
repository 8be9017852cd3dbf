# The paper's hardware loop in simulation: one Lu.i neuron with three synaptic inputs
# (x_dot, theta, theta_dot) balances the pole of Brunton et al.'s cartpole (pole 1 kg on a 2 m
# massless rod, cart 5 kg, g 10 m/s^2, cart damping 1 N s/m), started 0.2 rad from upright.
# The board model (models/devices/lui_board.hpp) follows the paper's steps 1-7:
#   1. potentiometers in proportion to the LQR gains of Q = diag(1, 1, 10, 10), R = 1e-4,
#      without the x column (K = [-210.94, -1763.79, -833.75]), the largest at 1;
#   2. the plant stepped every 5 ms (dt and period) with the force held;
#   3. the force from the board's spike count over 0.5 s of board time per step;
#   4. inputs biased positive (2 state units each) and scaled to 10 kHz per unit;
#   5. the sign of o = K z computed off-chip and multiplied into the inputs;
#   7. the count, less the known bias term, signed and negated, is the force.
# weight_mismatch 0.05 draws each potentiometer 5 % off its setting (the paper tuned them by
# hand "within the limits of human error"), and charge_noise adds the circuit's noise. The
# cart position is not fed back, so the cart drifts, as in the paper's Lu.i run.
# The node's second output is the board's output spike rate (Hz).
seed: 0
dt: 0.005
duration: 20.0
nodes:
  - name: plant
    model: {type: cart_pendulum, cart_mass: 5.0, cart_damping: 1.0, links: [{mass: 1.0, length: 2.0}],
            gravity: 10.0, initial_angles: [0.2]}
  - name: lui
    model: {type: lui_board, plant: plant, Q: [1, 1, 10, 10], R: 1.0e-4, states: [1, 2, 3],
            input_rate: 10000, input_bias: 2.0, window: 0.5, period: 0.005,
            tau_syn: 0.001, tau_mem: 100, weight_mismatch: 0.05, charge_noise: 1.0, seed: 1}
connections:
  - {pre: plant, post: lui, synapse: null}
  - {pre: "lui[0]", post: plant, synapse: null}
probes:
  - {name: state, target: plant}
  - {name: force, target: "lui[0]"}
  - {name: board_rate, target: "lui[1]"}
metrics:
  - {name: theta, type: control, signal: state, index: 2, control: force, reference: 0.0, band: 0.05}
