#pragma once
// The Lu.i educational neuron board (Kirchhoff-Institute for Physics, Heidelberg) as the paper
// used it: one analog LIF neuron with three synaptic inputs, each a potentiometer weight and a
// sign switch, driven by regular input spike trains and read out by counting its spikes.
//
// LuiBoard is the hardware alone. The membrane is the paper's
//   C dV/dt = -g_leak (V - V_leak) + I_syn,  I_syn = sum_i s_i w_i (spikes_i * kernel),
// in units where C = 1 and V_th - V_reset = 1 (so a weight is the charge one input spike
// delivers, in thresholds), with the synaptic kernel a unit-area exponential of tau_syn (a
// summing junction at tau_syn = 0) and the membrane held at or above V_reset, so a negative
// synaptic current never fires it. Weight mismatch and charge noise model the hand-tuned
// potentiometers and the analog circuit.
//
// lui_board_node_type() is the paper's control loop around it (its steps 1-7): the plant is
// stepped every `period` of simulated time with the force held; for each step the board runs
// for `window` of its own time (0.5 s: two inferences per second of wall-clock time in the
// paper) on the state scaled to spike rates (10 kHz per unit); the sign of the command is
// computed off-chip, the inputs are multiplied by it and biased positive, and the count is
// decoded, signed and scaled into the force.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "nefsim/core/neuron_types.hpp"
#include "nefsim/core/node_model_registry.hpp"
#include "nefsim/core/rng.hpp"

namespace nefsim::models {

struct LuiBoardParams {
  std::array<double, 3> weights{1.0, 1.0, 1.0};  // potentiometer settings, >= 0
  std::array<int, 3> signs{1, 1, 1};             // sign switches, +1 or -1
  double tau_syn = 0.001;                        // s, synaptic time constant (0: summing junction)
  double tau_mem = 100.0;                        // s, membrane time constant C / g_leak
  double v_leak = 0.0;                           // leak reversal, in thresholds above V_reset
  double dt = 1e-4;                              // s, the board's integration step
  double weight_mismatch = 0.0;  // relative standard deviation of each weight, drawn once
  double charge_noise = 0.0;     // thresholds per sqrt(s): white noise current on the membrane
  std::uint64_t seed = 0;        // for the mismatch and the noise
  /// Throws ValidationError("lui_board", field, ...) on a bad value.
  void validate() const;
};

class LuiBoard {
 public:
  explicit LuiBoard(const LuiBoardParams& p);
  /// Runs the board for `duration` seconds with regular input trains at `rates` (Hz, >= 0)
  /// and returns its output spikes. The membrane, synapse and input phases carry over from
  /// one call to the next, as on the hardware. Allocation-free.
  std::uint64_t run(const std::array<double, 3>& rates, double duration);
  /// The weights as built, mismatch included.
  const std::array<double, 3>& actual_weights() const { return weights_; }

 private:
  LuiBoardParams p_;
  std::array<double, 3> weights_{}, phase_{};
  double current_ = 0.0, decay_ = 0.0, noise_scale_ = 0.0;
  Rng rng_;
  std::unique_ptr<NeuronGroup> neuron_;
};

NodeModelType lui_board_node_type();

}  // namespace nefsim::models
