#include "nefsim/core/rates_to_spikes.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "neuron_support.hpp"

namespace nefsim {
namespace {

using namespace neuron_support;

const char* conversion_name(SpikeConversion c) {
  switch (c) {
    case SpikeConversion::regular: return "regular_spiking";
    case SpikeConversion::stochastic: return "stochastic_spiking";
    case SpikeConversion::poisson: return "poisson_spiking";
  }
  return "";
}

double sign(double x) { return static_cast<double>((x > 0) - (x < 0)); }

// A Poisson draw with mean lam >= 0, by numpy's two methods (its legacy random_poisson): the
// product of uniforms below 10, Hoermann's PTRS rejection from 10. The count is a double, so
// that an absurd mean cannot overflow an integer.
double poisson(Rng& rng, double lam) {
  if (!(lam > 0)) return 0.0;
  if (lam < 10) {
    const double enlam = std::exp(-lam);
    double k = 0, prod = 1.0;
    while (true) {
      prod *= rng.uniform();
      if (!(prod > enlam)) return k;
      k += 1;
    }
  }
  const double slam = std::sqrt(lam), loglam = std::log(lam);
  const double b = 0.931 + 2.53 * slam;
  const double a = -0.059 + 0.02483 * b;
  const double invalpha = 1.1239 + 1.1328 / (b - 3.4);
  const double vr = 0.9277 - 3.6224 / (b - 2);
  while (true) {
    const double u = rng.uniform() - 0.5, v = rng.uniform();
    const double us = 0.5 - std::abs(u);
    const double k = std::floor((2 * a / us + b) * u + lam + 0.43);
    if (us >= 0.07 && v <= vr) return k;
    if (k < 0 || (us < 0.013 && v > us)) continue;
    if (std::log(v) + std::log(invalpha) - std::log(a / (us * us) + b) <=
        -lam + k * loglam - std::lgamma(k + 1))
      return k;
  }
}

// The base's group steps on the currents; its outputs, scattered into a dense rate vector
// (zero between steps), become each neuron's spikes.
class RatesToSpikesGroup final : public NeuronGroup {
 public:
  RatesToSpikesGroup(SpikeConversion conversion, std::unique_ptr<NeuronGroup> base, double dt,
                     double amplitude, Rng& rng, const NeuronState& initial)
      : conversion_(conversion),
        base_(std::move(base)),
        dt_(dt),
        spike_(amplitude / dt),
        rate_(base_->size(), 0.0),
        base_active_(base_->size()),
        base_value_(base_->size()),
        v_(conversion == SpikeConversion::regular
               ? initial_or(initial, "voltage", base_->size(), [&] { return rng.uniform(); })
               : std::vector<double>{}),
        rng_(rng.next_u64()) {}

  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    const std::size_t n = rate_.size();
    const std::size_t k = base_->step(J, base_active_.data(), base_value_.data());
    for (std::size_t f = 0; f < k; ++f) rate_[base_active_[f]] = base_value_[f];
    std::size_t out = 0;
    switch (conversion_) {
      case SpikeConversion::regular:
        // Every neuron, as Nengo's: a given voltage of 1 or more spikes even at rate 0.
        out = compact_outputs(n, active, value, [&](std::size_t i) {
          const double v = v_[i] + dt_ * rate_[i];
          const double spikes = std::floor(v);
          v_[i] = v - spikes;
          return spike_ * spikes;
        });
        break;
      case SpikeConversion::stochastic:
        out = compact_outputs(n, active, value, [&](std::size_t i) {
          const double r = rate_[i];
          double whole;
          const double frac = std::modf(dt_ * std::abs(r), &whole);
          // A draw only where it can matter (frac > 0): the same distribution as Nengo's
          // draw for every neuron, fewer draws.
          const double spikes = whole + (frac > 0 && rng_.uniform() < frac ? 1.0 : 0.0);
          return spike_ * spikes * sign(r);
        });
        break;
      case SpikeConversion::poisson:
        out = compact_outputs(n, active, value, [&](std::size_t i) {
          const double r = rate_[i];
          return spike_ * poisson(rng_, std::abs(r) * dt_) * sign(r);
        });
        break;
    }
    for (std::size_t f = 0; f < k; ++f) rate_[base_active_[f]] = 0.0;
    return out;
  }

  const double* voltage() const override { return v_.empty() ? base_->voltage() : v_.data(); }
  std::size_t size() const override { return rate_.size(); }

 private:
  SpikeConversion conversion_;
  std::unique_ptr<NeuronGroup> base_;
  double dt_, spike_;
  std::vector<double> rate_;  // the base's outputs this step, dense
  std::vector<std::uint32_t> base_active_;
  std::vector<double> base_value_;
  std::vector<double> v_;  // regular_spiking's voltage
  Rng rng_;                // the stochastic and Poisson draws
};

}  // namespace

RatesToSpikes::RatesToSpikes(SpikeConversion conversion, NeuronTypePtr base, double amplitude)
    : conversion_(conversion), base_(std::move(base)), amplitude_(amplitude) {
  const char* type = conversion_name(conversion);
  if (!base_) throw ValidationError(type, "base", "needs a base rate type (e.g. lif_rate or tanh)");
  // Nengo only warns; a spiking base's spikes would be taken for rates, which is never meant.
  if (base_->spiking())
    throw ValidationError(type, "base",
                          "'" + base_->name() +
                              "' is a spiking type; the base must be a rate type (e.g. lif_rate, "
                              "rectified_linear, sigmoid, tanh, adaptive_lif_rate)");
  require(std::isfinite(amplitude) && amplitude > 0, type, "amplitude", "> 0", amplitude);
}

std::string RatesToSpikes::name() const { return conversion_name(conversion_); }

std::vector<std::string> RatesToSpikes::state_names() const {
  std::vector<std::string> names = base_->state_names();
  if (conversion_ == SpikeConversion::regular) names.insert(names.begin(), "voltage");
  return names;
}

std::unique_ptr<NeuronGroup> RatesToSpikes::new_group(std::size_t n, double dt, Rng& rng,
                                                      const NeuronState& initial) const {
  NeuronState base_initial = initial;
  if (conversion_ == SpikeConversion::regular) base_initial.erase("voltage");
  return std::make_unique<RatesToSpikesGroup>(
      conversion_, base_->make_group(n, dt, rng, base_initial), dt, amplitude_, rng, initial);
}

}  // namespace nefsim
