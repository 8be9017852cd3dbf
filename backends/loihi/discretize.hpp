#pragma once
// Discretization (loihi.md §1d, after nengo-loihi builder/discretize.py): each piece of a
// block gets integer decays, refractory delay, threshold, biases and weights. The float
// model of chip_model.hpp maps onto the chip's integer update (emulator.hpp) as
//   V = v_scale v,  U = u_gain v_gain v_scale u,  B = v_gain v_scale b,
//   Q per spike = u_gain v_gain v_scale w,
// where u_gain and v_gain are the charge one unit of input delivers through the integer
// decay chains (1 / the chain's sum) and v_gain is dt for a non-leaky compartment.

#include <cstdint>
#include <string>
#include <vector>

#include "chip_model.hpp"

namespace nefsim::loihi {

// Field widths and limits (loihi.md §1d).
constexpr int kDecayMax = 4095;  // 12-bit decays
constexpr int kRefractDelayMax = 63;
constexpr std::int64_t kVthMantissaMax = 131071;  // 17 bits, stored x 2^6
constexpr std::int64_t kBiasMantissaMax = 4095;   // 12 bits + sign
constexpr int kBiasExponentMax = 7;
constexpr std::int32_t kVmax = (1 << 23) - 1;
constexpr int kWeightMantissaMax = 127;  // 8 bits mixed sign: shift 1
constexpr int kWeightShift = 1;
constexpr int kWeightExponentMin = -6;

/// Stored current decay for a synapse time constant: round(4095 (1 - exp(-dt/tau)) - 1), with
/// tau 0 giving 4094 (the chip adds 1). E.g. tau 5 ms at dt 1 ms -> 741. Throws BuildError
/// naming `what` when the decay is below the 12-bit resolution.
int current_decay(double tau_s, double dt, const std::string& what);
/// Stored voltage decay for tau_rc: round(4095 (1 - exp(-dt/tau_rc))); 20 ms -> 200.
int voltage_decay(double tau_rc, double dt, const std::string& what);
/// round(tau_ref / dt) + 1 steps (v held at 0 for the steps after a spike but the last);
/// 2 ms at 1 ms -> 3. At most 63.
int refract_delay(double tau_ref, double dt, const std::string& what);
/// The charge a unit impulse leaves over its integer decay chain x <- floor(x (4096 - offset -
/// decay) / 4096), from x0 = 2^21 with an expected rounding loss of 0.494 per step; about
/// 4096 / (decay + offset).
double decay_sum(int decay, int offset);

struct DiscreteSynapse {
  int weight_exp = 0;
  std::vector<std::int32_t> weights;  // rows x count, row-major: the integers added into q
  double rmse = 0.0;                  // of the weights the chip applies, in float units
  double max_abs = 0.0;               // the largest float weight, for relative figures
  std::size_t zeroed = 0;             // non-zero weights that round to zero
  double q_per_weight = 1.0;          // q per unit float weight (the piece's u_gain v_gain v_scale)
  std::int32_t unit = 1;              // q per mantissa unit: 2^(shift + weight_exp + 6)
};

/// One piece of a block: compartments [first, first + count).
struct Piece {
  std::size_t block = 0, first = 0, count = 0;
  std::size_t index = 0, of = 1;  // piece index/of within its block
};

struct DiscretePiece {
  int decay_u = 0, decay_v = 0, refract_delay = 1;
  std::int32_t vth = 0, vmin = 0, vmax = kVmax;
  std::vector<std::int32_t> bias;         // per compartment, mantissa x 2^exponent
  int bias_exp = 0;                       // the largest bias exponent used
  double v_scale = 1.0;                   // integer V per unit of float v
  int weight_exp = 0;                     // the block's exponent (0 down to -7)
  std::vector<DiscreteSynapse> synapses;  // one per block synapse, this piece's columns
};

DiscretePiece discretize_piece(const Block& block, const Piece& piece, double dt);

}  // namespace nefsim::loihi
