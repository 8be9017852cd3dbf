#include "learning.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::loihi {
namespace {

constexpr double kErrorScale = 100.0;  // nengo-loihi's pes_error_scale
constexpr double kSevenBits = 127.0;
// The trace increment: 7 integer and 7 fractional bits (nengo-loihi tracing_mag_int_frac).
constexpr double kMagMax = 127.0 + 127.0 / 128.0;

// The float trace's increment: the trace is the rate in Hz (a counted window is one spike
// in 2 dt), so x <- decay2 x + (1 - decay2) / (2 dt) per counted window.
double rate_increment(const LearningSynapse& ls, double dt) {
  return -std::expm1(-2.0 / ls.trace_tau_steps) / (2.0 * dt);
}

// The increment before the chip's 1/128 resolution. With e_int = 100 e, a mantissa moves by
// trace e_int / 1024 per update, which is rate x Hz x e mantissas when the trace is
// Hz x rate x mantissas-per-weight x 1024 / 100.
double exact_increment(const Mapping& m, const LearningSynapse& ls) {
  const DiscreteSynapse& ds = m.pieces[m.block_first_piece[ls.block]].discrete.synapses[ls.synapse];
  const double per_hz =
      ls.rate * (ds.q_per_weight / static_cast<double>(ds.unit)) * 1024.0 / kErrorScale;
  return rate_increment(ls, m.chip.dt) * per_hz;
}

}  // namespace

std::vector<double> pes_trace_increments(const Mapping& m) {
  std::vector<double> out;
  for (const LearningSynapse& ls : m.chip.learning)
    out.push_back(std::floor(exact_increment(m, ls) * 128.0) / 128.0);
  return out;
}

void check_learning(Mapping& m) {
  const std::vector<double> mags = pes_trace_increments(m);
  for (std::size_t k = 0; k < mags.size(); ++k) {
    const LearningSynapse& ls = m.chip.learning[k];
    if (ls.rate == 0.0) continue;  // learning rate 0: learning is off on purpose
    const double exact = exact_increment(m, ls);
    if (mags[k] > kMagMax)
      m.warnings.push_back(ls.label + ": the learning rate needs a trace increment of " +
                           format_number(mags[k]) + ", above the chip's 7-bit " +
                           format_number(kMagMax) +
                           "; it is clipped, so on the loihi "
                           "backend learning runs " +
                           format_number(mags[k] / kMagMax) + "x slower than asked");
    else if (mags[k] == 0.0)
      m.warnings.push_back(
          ls.label +
          ": the learning rate is below the chip's trace resolution (1/128); on the loihi "
          "backend the weights will not change");
    else if (mags[k] < 0.95 * exact)
      m.warnings.push_back(
          ls.label + ": the chip's trace resolution (1/128) lowers the learning rate by " +
          format_number(100.0 * (1.0 - mags[k] / exact)) + " % on the loihi backend (increment " +
          format_number(exact) + " -> " + format_number(mags[k]) + ")");
  }
}

PesLearning::PesLearning(const Mapping& m, const RouteTable& routes, bool integer)
    : integer_(integer), rng_(derive_seed(m.chip.host.seed, "loihi/learning")) {
  const std::vector<double> mags = integer ? pes_trace_increments(m) : std::vector<double>{};
  const double dt = m.chip.dt;
  for (const LearningSynapse& ls : m.chip.learning) {
    Rule r;
    r.label = ls.label;
    r.pre_base = routes.block_base[ls.pre_block];
    r.n_pre = routes.block_base[ls.pre_block + 1] - r.pre_base;
    r.dims = ls.dims;
    r.error_slot = ls.error_slot;
    r.decay2 = std::exp(-2.0 / ls.trace_tau_steps);
    r.rate = ls.rate;
    r.to_decoder = ls.scale / ls.per_spike;
    const std::size_t p = m.block_first_piece[ls.block];
    r.offset = routes.synapse_offset[p][ls.synapse];
    r.mag = rate_increment(ls, dt);
    if (integer_) {
      const DiscreteSynapse& ds = m.pieces[p].discrete.synapses[ls.synapse];
      r.q_per_weight = ds.q_per_weight;
      r.unit = ds.unit;
      r.mag = std::min(mags[rules_.size()], kMagMax);
    }
    r.marked.assign(r.n_pre, 0);
    r.trace.assign(r.n_pre, 0.0);
    r.error.assign(r.dims, 0.0);
    rules_.push_back(std::move(r));
  }
}

void PesLearning::set_errors(const double* errors) {
  for (Rule& r : rules_)
    for (std::size_t k = 0; k < r.dims; ++k) {
      const double e = errors[r.error_slot + k];
      if (!std::isfinite(e))
        throw SimulationError("the PES error of " + r.label + " (dimension " + std::to_string(k) +
                              ") is not finite");
      if (!integer_) {
        r.error[k] = e;
        continue;
      }
      const double q = std::round(kErrorScale * e);
      if (std::abs(q) > kSevenBits) ++error_clips_;
      r.error[k] = std::clamp(q, -kSevenBits, kSevenBits);
    }
}

double PesLearning::stochastic_round(double x) {
  const double a = std::abs(x), f = std::floor(a);
  const double y = f + (a - f > rng_.uniform() ? 1.0 : 0.0);
  return x < 0 ? -y : y;
}

void PesLearning::mark_and_trace(std::uint64_t t, const std::vector<std::uint32_t>& delivered) {
  for (Rule& r : rules_) {
    // `delivered` is ascending: the pre block's spikes are one contiguous run of it.
    auto it = std::lower_bound(delivered.begin(), delivered.end(),
                               static_cast<std::uint32_t>(r.pre_base));
    for (; it != delivered.end() && *it < r.pre_base + r.n_pre; ++it)
      r.marked[*it - r.pre_base] = 1;
    if (t % 2 != 0) continue;
    for (std::size_t j = 0; j < r.n_pre; ++j) {
      double x = r.decay2 * r.trace[j] + (r.marked[j] ? r.mag : 0.0);
      if (integer_) {
        x = stochastic_round(x);
        if (x > kSevenBits) ++trace_clips_, x = kSevenBits;
      }
      r.trace[j] = x;
      r.marked[j] = 0;
    }
  }
}

void PesLearning::step(std::uint64_t t, const std::vector<std::uint32_t>& delivered, double* pool) {
  mark_and_trace(t, delivered);
  if (t % 4 != 0) return;
  for (Rule& r : rules_) {
    const std::size_t width = 2 * r.dims;
    for (std::size_t j = 0; j < r.n_pre; ++j) {
      const double a = r.rate * r.trace[j];
      if (a == 0.0) continue;
      double* w = pool + r.offset + j * width;
      for (std::size_t k = 0; k < r.dims; ++k) {
        w[2 * k] -= a * r.error[k];
        w[2 * k + 1] += a * r.error[k];
      }
    }
  }
}

void PesLearning::step(std::uint64_t t, const std::vector<std::uint32_t>& delivered,
                       std::int32_t* pool) {
  mark_and_trace(t, delivered);
  if (t % 4 != 0) return;
  for (Rule& r : rules_) {
    const std::size_t width = 2 * r.dims;
    for (std::size_t j = 0; j < r.n_pre; ++j) {
      std::int32_t* w = pool + r.offset + j * width;
      for (std::size_t k = 0; k < r.dims; ++k) {
        // The chip's product trace |e| 2^-7, shifted right by its 2 overflow bits; the sign is
        // applied after, as the hardware does with its two learning profiles (nengo-loihi
        // writes |e| into the post trace), so on and off move by equal and opposite steps.
        // A zero product leaves the mantissas as they are and draws no random numbers.
        const double step = std::floor(r.trace[j] * std::abs(r.error[k]) / 4.0) / 256.0;
        if (step == 0.0) continue;
        const double on_step = r.error[k] > 0 ? -step : step;
        for (const auto& [c, delta] : {std::pair{2 * k, on_step}, std::pair{2 * k + 1, -on_step}}) {
          const std::int32_t mantissa = w[c] / r.unit;  // a whole multiple of the unit
          const double moved = static_cast<double>(mantissa) + delta;
          double next = stochastic_round(moved);
          if (std::abs(next) > kSevenBits)
            ++weight_clips_, next = std::clamp(next, -kSevenBits, kSevenBits);
          w[c] = static_cast<std::int32_t>(next) * static_cast<std::int32_t>(r.unit);
        }
      }
    }
  }
}

// L is (on - off) / 2 of each pair: the readout's value is scale (v_on - v_off), and the
// integer emulator's stochastic rounding lets the two drift apart a little.
void PesLearning::learned(std::size_t k, const double* pool, double* out) const {
  const Rule& r = rules_[k];
  for (std::size_t d = 0; d < r.dims; ++d)
    for (std::size_t j = 0; j < r.n_pre; ++j) {
      const double* w = pool + r.offset + j * 2 * r.dims + 2 * d;
      out[d * r.n_pre + j] = 0.5 * (w[0] - w[1]) * r.to_decoder;
    }
}

void PesLearning::learned(std::size_t k, const std::int32_t* pool, double* out) const {
  const Rule& r = rules_[k];
  for (std::size_t d = 0; d < r.dims; ++d)
    for (std::size_t j = 0; j < r.n_pre; ++j) {
      const std::int32_t* w = pool + r.offset + j * 2 * r.dims + 2 * d;
      out[d * r.n_pre + j] = 0.5 * (static_cast<double>(w[0]) - static_cast<double>(w[1])) /
                             r.q_per_weight * r.to_decoder;
    }
}

}  // namespace nefsim::loihi
