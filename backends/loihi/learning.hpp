#pragma once
// PES on the chip's learning synapses (ChipModel::learning), run by both emulators between
// spike delivery and the compartment update, in the order of nengo-loihi's emulator
// (emulator/interface.py: inject_current, update_input, update_traces, update_weights, then
// the compartments), so a weight changed at step t first acts at step t + 1:
//   - every step, the pre neurons whose spikes were delivered are marked (one per neuron
//     per 2-step window, as the chip's trace counts at most one);
//   - every 2 steps (t even) each pre neuron's trace decays by exp(-2 / tau) and grows by
//     `mag` if it was marked, so that its mean is the neuron's rate in Hz times a scale;
//   - every 4 steps (t % 4 == 0) the on weight of pre neuron j, dimension k moves by
//     -rate trace_j e_k and the off weight by +rate trace_j e_k, with the error e of this
//     step (no average over the epoch, as on the chip).
// Expected change per 4 steps: -4 (learning_rate dt / n) e a_j in decoder units, Nengo's PES
// over four steps. (nengo-loihi's own rate is off by radius / amplitude^2; this one is not.)
//
// The integer emulator quantizes as the chip does: the error is round(100 e) clipped to
// +-127 (nengo-loihi's pes_error_scale); the trace is a 7-bit integer (stochastic rounding,
// clipped at 127) whose increment (7.7 fixed point) carries the whole learning rate; a
// weight's 8-bit mantissa m becomes clip(sround(m -+ floor(trace |e_int| / 4) / 256), +-127),
// the chip's learning-rate 2^-7 product with 2 overflow bits (nengo-loihi discretize.py), its
// sign applied after the product as the hardware's two learning profiles do. The error is
// rounded to nearest, the product and the increment floored, and the trace and the weights
// rounded stochastically from a stream seeded by the model seed, so a run is repeatable. The
// float emulator keeps the same schedule with exact error, trace and weights.

#include <cstdint>
#include <string>
#include <vector>

#include "nefsim/core/rng.hpp"
#include "routes.hpp"

namespace nefsim::loihi {

/// The integer trace increment per counted spike of each learning synapse, in the chip's
/// 7.7 fixed point (before clipping to 127 + 127/128): it carries the whole learning rate.
std::vector<double> pes_trace_increments(const Mapping& m);
/// The mapping pass for learning: warns where the chip cannot represent a learning rate.
void check_learning(Mapping& m);

class PesLearning {
 public:
  /// `integer` picks the chip's quantization.
  PesLearning(const Mapping& m, const RouteTable& routes, bool integer);
  bool empty() const { return rules_.empty(); }
  /// This step's errors, ChipModel::error_in_size values in error-slot order.
  void set_errors(const double* errors);
  /// Step 2 of chip step t (from 1): traces, then weights. `delivered` are the compartments
  /// whose spikes this step delivered (those of step t - 1).
  void step(std::uint64_t t, const std::vector<std::uint32_t>& delivered, std::int32_t* pool);
  void step(std::uint64_t t, const std::vector<std::uint32_t>& delivered, double* pool);
  /// Learning synapse k's matrix L (dims x pre neurons, row-major), in decoder units: half
  /// the difference of each on/off weight pair.
  void learned(std::size_t k, const std::int32_t* pool, double* out) const;
  void learned(std::size_t k, const double* pool, double* out) const;
  /// Times a trace or an error hit its 7-bit limit (integer emulator).
  std::uint64_t trace_clips() const { return trace_clips_; }
  std::uint64_t error_clips() const { return error_clips_; }
  /// Times a learned weight hit the 8-bit mantissa's limit (integer emulator).
  std::uint64_t weight_clips() const { return weight_clips_; }

 private:
  struct Rule {
    std::string label;
    std::size_t pre_base, n_pre, dims, error_slot;
    double decay2, mag;  // trace: x <- decay2 x + mag per marked window
    double rate;         // float: weight per (Hz x error) every 4 steps
    double to_decoder;   // decoder per float weight: scale / per_spike
    // The readout block is one piece (map_model refuses to split a learning block): its
    // weights at pool[offset + j * 2 dims + c], j the pre neuron, c = 2k (on) or 2k + 1 (off).
    std::size_t offset;
    double q_per_weight = 1.0;  // integer: q per float weight
    std::int64_t unit = 1;      // integer: q per mantissa unit
    std::vector<std::uint8_t> marked;
    std::vector<double> trace;
    std::vector<double> error;  // float error, or the integer error (as a double)
  };

  void mark_and_trace(std::uint64_t t, const std::vector<std::uint32_t>& delivered);
  double stochastic_round(double x);

  bool integer_;
  std::vector<Rule> rules_;
  Rng rng_;
  std::uint64_t trace_clips_ = 0, error_clips_ = 0, weight_clips_ = 0;
};

}  // namespace nefsim::loihi
