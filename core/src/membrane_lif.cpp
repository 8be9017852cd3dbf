#include "nefsim/core/membrane_lif.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "neuron_support.hpp"

namespace nefsim {
namespace {

using namespace neuron_support;

constexpr const char* kType = "membrane_lif";

// Each step integrates the membrane equation exactly for the step's constant current: the
// time to threshold, then whole reset-refractory-rise cycles, then the rest of the step. A
// neuron may fire several times in one step, so the count over a run equals rate(J) x time to
// within one spike at any input (the paper's inputs reach 10 kHz per unit of state).
class MembraneLifGroup final : public NeuronGroup {
 public:
  MembraneLifGroup(const MembraneLif& type, std::size_t n, double dt, Rng& rng,
                   const NeuronState& initial)
      : dt_(dt),
        tau_(type.tau_mem()),
        inv_g_(1.0 / type.g_leak()),
        v_leak_(type.v_leak()),
        v_th_(type.v_th()),
        v_reset_(type.v_reset()),
        v_min_(type.v_min()),
        tau_ref_(type.tau_ref()),
        spike_(type.amplitude() / dt),
        em1_dt_(std::expm1(-dt / type.tau_mem())),
        v_(initial_or(initial, "voltage", n,
                      [&] { return v_reset_ + (v_th_ - v_reset_) * rng.uniform(); })),
        rt_(initial_or(initial, "refractory_time", n, [] { return 0.0; })),
        slow_((n + 7) / 8 * 8, 0) {}  // whole words of flags, the padding never set

  // First every neuron whose whole step ends clearly below threshold, the common case, in one
  // pass without a logarithm or a branch, which vectorizes: its end voltage is the one
  // advance's no-spike branch computes, and the margin (far above the rounding of either test)
  // keeps the decision advance's time to threshold would make. Then the others (refractory,
  // reaching threshold, a non-finite current or voltage) one by one through advance, in order.
  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    const std::size_t n = v_.size();
    double* v = v_.data();
    const double* rt = rt_.data();
    std::uint8_t* slow = slow_.data();
    // Locals, so that the stores to v cannot be taken to change them.
    const double v_leak = v_leak_, inv_g = inv_g_, em1 = em1_dt_, v_th = v_th_, v_min = v_min_;
    const double range = v_th_ - v_reset_, largest = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < n; ++i) {
      const double vi = v[i], Ji = J[i];
      const double v_inf = v_leak + Ji * inv_g;
      const double next = vi - (v_inf - vi) * em1;
      // & rather than &&: no branches, so the loop vectorizes.
      const bool fast = static_cast<int>(next < v_th - 1e-9 * (std::abs(v_inf - vi) + range)) &
                        static_cast<int>(!(rt[i] > 0)) & static_cast<int>(std::abs(Ji) <= largest);
      v[i] = fast ? std::max(next, v_min) : vi;
      slow[i] = fast ? 0 : 1;
    }
    // The few slow neurons (a refractory one is slow too), found 8 flags at a time: a word of
    // zeros is skipped whole, and each set flag of the others is found by its lowest bit.
    static_assert(std::endian::native == std::endian::little, "flag i is byte i % 8 of its word");
    std::size_t k = 0;
    for (std::size_t base = 0; base < n; base += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, slow + base, sizeof word);
      while (word != 0) {
        const std::size_t i = base + static_cast<std::size_t>(std::countr_zero(word)) / 8;
        word &= word - 1;
        const double r = spike_ * advance(v[i], rt_[i], J[i]);
        active[k] = static_cast<std::uint32_t>(i);
        value[k] = r;
        k += (r != 0);
      }
    }
    return k;
  }

  const double* voltage() const override { return v_.data(); }
  std::size_t size() const override { return v_.size(); }

 private:
  // One neuron over one step; returns its number of spikes. v < V_th holds between steps.
  double advance(double& v, double& refractory, double J) const {
    double free = dt_;
    if (refractory > 0) {
      if (refractory >= dt_) {
        refractory -= dt_;
        return 0;
      }
      free = dt_ - refractory;
      refractory = 0;
    }
    // A non-finite current silences the neuron and leaves its voltage NaN from then on (Nengo's
    // LIF propagates a NaN the same way), rather than firing without bound or by accident.
    if (!std::isfinite(J) || std::isnan(v)) {
      v = std::numeric_limits<double>::quiet_NaN();
      return 0;
    }
    const double v_inf = v_leak_ + J * inv_g_;
    const double above = v_inf - v_th_;
    if (above > 0) {
      const double t_hit = std::max(0.0, tau_ * std::log1p((v_th_ - v) / above));
      if (t_hit <= free) {
        double left = free - t_hit;
        const double period = tau_ref_ + tau_ * std::log1p((v_th_ - v_reset_) / above);
        const double more = std::floor(left / period);
        left -= more * period;
        if (left < tau_ref_) {
          refractory = tau_ref_ - left;
          v = v_reset_;
        } else {
          v = v_reset_ - (v_inf - v_reset_) * std::expm1(-(left - tau_ref_) / tau_);
          v = std::min(v, std::nextafter(v_th_, v_reset_));  // rounding must not leave v at V_th
        }
        return 1 + more;
      }
    }
    v = std::max(v - (v_inf - v) * (free == dt_ ? em1_dt_ : std::expm1(-free / tau_)), v_min_);
    return 0;
  }

  double dt_, tau_, inv_g_, v_leak_, v_th_, v_reset_, v_min_, tau_ref_, spike_, em1_dt_;
  std::vector<double> v_, rt_;
  std::vector<std::uint8_t> slow_;  // 1: this step's neuron left to advance
};

}  // namespace

MembraneLif::MembraneLif(double c_mem, double g_leak, double v_leak, double v_th, double v_reset,
                         double v_min, double tau_ref, double amplitude)
    : c_mem_(c_mem),
      g_leak_(g_leak),
      v_leak_(v_leak),
      v_th_(v_th),
      v_reset_(v_reset),
      v_min_(v_min),
      tau_ref_(tau_ref),
      amplitude_(amplitude) {
  require(std::isfinite(c_mem) && c_mem > 0, kType, "c_mem", "> 0", c_mem);
  require(std::isfinite(g_leak) && g_leak > 0, kType, "g_leak",
          "> 0 (a long tau_mem is a small g_leak)", g_leak);
  require(std::isfinite(v_leak), kType, "v_leak", "finite", v_leak);
  require(std::isfinite(v_reset), kType, "v_reset", "finite", v_reset);
  if (!(std::isfinite(v_th) && v_th > v_reset))
    throw ValidationError(
        kType, "v_th",
        "must be above v_reset = " + format_number(v_reset) + " (got " + format_number(v_th) + ")");
  if (!(std::isfinite(v_min) && v_min <= v_reset))
    throw ValidationError(kType, "v_min",
                          "must be at or below v_reset = " + format_number(v_reset) + " (got " +
                              format_number(v_min) + ")");
  require(std::isfinite(tau_ref) && tau_ref >= 0, kType, "tau_ref", ">= 0", tau_ref);
  require(std::isfinite(amplitude) && amplitude > 0, kType, "amplitude", "> 0", amplitude);
}

std::map<std::string, double> MembraneLif::params() const {
  return {{"c_mem", c_mem_},     {"g_leak", g_leak_},      {"v_leak", v_leak_},
          {"v_th", v_th_},       {"v_reset", v_reset_},    {"v_min", v_min_},
          {"tau_ref", tau_ref_}, {"amplitude", amplitude_}};
}

double MembraneLif::rate(double J) const {
  const double above = v_leak_ + J / g_leak_ - v_th_;
  if (!(above > 0)) return 0.0;
  return amplitude_ / (tau_ref_ + tau_mem() * std::log1p((v_th_ - v_reset_) / above));
}

// The current J_1 that fires at max_rate r solves r = 1 / (tau_ref + tau ln((V_inf - V_reset) /
// (V_inf - V_th))) for V_inf: with a = exp(-(1/r - tau_ref) / tau), V_inf - V_th =
// a (V_th - V_reset) / (1 - a). The intercept c fires from the threshold current J_th, so the
// line J = gain x + bias passes through (c, J_th) and (1, J_1).
void MembraneLif::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                            Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  const double j_th = threshold_current();
  fill_gain_bias(max_rates, intercepts, gain, bias,
                 [&](Eigen::Index i, double r, double c, double& g, double& b) {
                   const double rise = 1.0 / r - tau_ref_;
                   if (!(rise > 0))
                     throw ValidationError(
                         "neuron", "max_rates",
                         neuron_prefix(i) + "max rate " + format_number(r) +
                             " Hz needs a period above tau_ref = " + format_number(tau_ref_) +
                             " s; lower the max rate or tau_ref");
                   const double one_minus_a = -std::expm1(-rise / tau_mem());
                   const double above = (1 - one_minus_a) * (v_th_ - v_reset_) / one_minus_a;
                   const double j_1 = g_leak_ * (v_th_ + above - v_leak_);
                   g = (j_1 - j_th) / (1 - c);
                   b = j_th - g * c;
                   check_gain(i, g, b, r, c);
                 });
}

std::unique_ptr<NeuronGroup> MembraneLif::new_group(std::size_t n, double dt, Rng& rng,
                                                    const NeuronState& initial) const {
  return std::make_unique<MembraneLifGroup>(*this, n, dt, rng, initial);
}

}  // namespace nefsim
