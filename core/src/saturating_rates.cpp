#include "nefsim/core/saturating_rates.hpp"

#include <cmath>

#include "neuron_support.hpp"

namespace nefsim {
namespace {

using namespace neuron_support;

// Nengo's gain and bias for a curve through its middle at the intercept and max_rate at x = 1:
// inverse(max_rate) is the current at which the curve reaches it, and bias_of(j, gain,
// intercept) Nengo's bias, written as each type's Nengo writes it (the same bits).
template <class Inverse, class Bias>
void saturating_gain_bias(const char* type, double tau_ref, const Eigen::VectorXd& max_rates,
                          const Eigen::VectorXd& intercepts, Eigen::VectorXd& gain,
                          Eigen::VectorXd& bias, Inverse inverse, Bias bias_of) {
  fill_gain_bias(
      max_rates, intercepts, gain, bias,
      [&](Eigen::Index i, double r, double c, double& g, double& b) {
        if (!(r < 1.0 / tau_ref))
          throw ValidationError(
              "neuron", "max_rates",
              neuron_prefix(i) + "max rate " + format_number(r) + " Hz of a " + type +
                  " must be below 1 / tau_ref = " + format_number(1.0 / tau_ref) + " Hz");
        const double j = inverse(r);
        g = j / (1.0 - c);
        b = bias_of(j, g, c);
        // Finite, but of either sign: below half of 1 / tau_ref a Sigmoid's gain is
        // negative, as in Nengo.
        if (!std::isfinite(g) || !std::isfinite(b))
          throw ValidationError("neuron", "max_rates",
                                neuron_prefix(i) + "max rate " + format_number(r) +
                                    " Hz and intercept " + format_number(c) + " give gain " +
                                    format_number(g) + " and bias " + format_number(b));
      });
}

}  // namespace

Sigmoid::Sigmoid(double tau_ref) : tau_ref_(tau_ref) {
  require(std::isfinite(tau_ref) && tau_ref > 0, "sigmoid", "tau_ref", "> 0", tau_ref);
}

double Sigmoid::rate(double J) const { return (1.0 / tau_ref_) / (1.0 + std::exp(-J)); }

void Sigmoid::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                        Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  saturating_gain_bias(
      "sigmoid", tau_ref_, max_rates, intercepts, gain, bias,
      [&](double r) { return -std::log((1.0 / tau_ref_) / r - 1.0); },
      [](double j, double g, double) { return j - g; });
}

std::unique_ptr<NeuronGroup> Sigmoid::new_group(std::size_t n, double, Rng&,
                                                const NeuronState&) const {
  return std::make_unique<RateGroup<Sigmoid>>(*this, n);
}

Tanh::Tanh(double tau_ref) : tau_ref_(tau_ref) {
  require(std::isfinite(tau_ref) && tau_ref > 0, "tanh", "tau_ref", "> 0", tau_ref);
}

double Tanh::rate(double J) const { return (1.0 / tau_ref_) * std::tanh(J); }

void Tanh::gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                     Eigen::VectorXd& gain, Eigen::VectorXd& bias) const {
  saturating_gain_bias(
      "tanh", tau_ref_, max_rates, intercepts, gain, bias,
      [&](double r) { return std::atanh(r * tau_ref_); },
      [](double, double g, double c) { return -g * c; });
}

std::unique_ptr<NeuronGroup> Tanh::new_group(std::size_t n, double, Rng&,
                                             const NeuronState&) const {
  return std::make_unique<RateGroup<Tanh>>(*this, n);
}

}  // namespace nefsim
