#pragma once
// What the neuron types share: argument checks for their constructors, gain_bias and
// make_group, so every type reports a bad value the same way (a ValidationError naming the type
// or neuron), and the compaction of a step's outputs into NeuronGroup::step's active list.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/neuron_types.hpp"

namespace nefsim::neuron_support {

inline void require(bool ok, const char* type, const char* attr, const char* what, double value) {
  if (!ok)
    throw ValidationError(type, attr,
                          std::string("must be ") + what + " (got " + format_number(value) + ")");
}

inline void check_lif_params(const char* type, double tau_rc, double tau_ref, double amplitude) {
  require(std::isfinite(tau_rc) && tau_rc > 0, type, "tau_rc", "> 0", tau_rc);
  require(std::isfinite(tau_ref) && tau_ref >= 0, type, "tau_ref", ">= 0", tau_ref);
  require(std::isfinite(amplitude) && amplitude > 0, type, "amplitude", "> 0", amplitude);
}

inline void check_group_args(std::size_t n, double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw ValidationError("simulator", "dt", "must be > 0 (got " + format_number(dt) + ")");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw Error("a population of " + std::to_string(n) +
                " neurons is too large (at most 2^32 - 1)");
}

inline void check_sizes(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts) {
  if (max_rates.size() != intercepts.size())
    throw ValidationError("neuron", "intercepts",
                          "has " + std::to_string(intercepts.size()) + " values for " +
                              std::to_string(max_rates.size()) + " max rates");
}

inline std::string neuron_prefix(Eigen::Index i) { return "neuron " + std::to_string(i) + ": "; }

/// State variable `name` of n neurons: its values in `initial` (checked by make_group), else n
/// values of default_value(), called in neuron order (a default drawn from the group's rng is
/// drawn only when no values are given).
template <class Default>
std::vector<double> initial_or(const NeuronState& initial, const std::string& name, std::size_t n,
                               Default default_value) {
  if (const auto it = initial.find(name); it != initial.end()) return it->second;
  std::vector<double> values(n);
  for (auto& v : values) v = default_value();
  return values;
}

// The checks shared by every type's gain_bias, before its own formula.
inline void check_tuning(Eigen::Index i, double max_rate, double intercept) {
  if (!(std::isfinite(max_rate) && max_rate > 0))
    throw ValidationError(
        "neuron", "max_rates",
        neuron_prefix(i) + "max rate " + format_number(max_rate) + " Hz must be finite and > 0");
  if (!(std::isfinite(intercept) && intercept < 1))
    throw ValidationError(
        "neuron", "intercepts",
        neuron_prefix(i) + "intercept " + format_number(intercept) +
            " must be finite and < 1 (the neuron must fire somewhere below x = 1)");
}

inline void check_gain(Eigen::Index i, double gain, double bias, double max_rate,
                       double intercept) {
  if (!(std::isfinite(gain) && gain > 0 && std::isfinite(bias)))
    throw ValidationError("neuron", "max_rates",
                          neuron_prefix(i) + "max rate " + format_number(max_rate) +
                              " Hz and intercept " + format_number(intercept) + " give gain " +
                              format_number(gain) + " and bias " + format_number(bias) +
                              ", but the gain must be finite and > 0");
}

// Calls output(i) for i < n in order and writes the non-zero results to active/value in
// ascending order, branch-free; returns how many.
template <class OutputFn>
std::size_t compact_outputs(std::size_t n, std::uint32_t* active, double* value, OutputFn output) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = output(i);
    active[k] = static_cast<std::uint32_t>(i);
    value[k] = r;
    k += (r != 0);
  }
  return k;
}

/// gain_bias's frame, shared by every type: the sizes checked, gain and bias sized, each
/// neuron's max rate and intercept checked, then fill(i, max_rate, intercept, gain_i, bias_i).
template <class Fill>
void fill_gain_bias(const Eigen::VectorXd& max_rates, const Eigen::VectorXd& intercepts,
                    Eigen::VectorXd& gain, Eigen::VectorXd& bias, Fill fill) {
  check_sizes(max_rates, intercepts);
  gain.resize(max_rates.size());
  bias.resize(max_rates.size());
  for (Eigen::Index i = 0; i < max_rates.size(); ++i) {
    check_tuning(i, max_rates[i], intercepts[i]);
    fill(i, max_rates[i], intercepts[i], gain[i], bias[i]);
  }
}

/// A rate type's neurons: each step's outputs are the rates of the step's currents. Type is a
/// final class, so its rate() is called directly, not through the vtable.
template <class Type>
class RateGroup final : public NeuronGroup {
 public:
  RateGroup(const Type& type, std::size_t n) : type_(type), n_(n) {}
  std::size_t step(const double* J, std::uint32_t* active, double* value) override {
    return compact_outputs(n_, active, value, [&](std::size_t i) { return type_.rate(J[i]); });
  }
  const double* voltage() const override { return nullptr; }
  std::size_t size() const override { return n_; }

 private:
  Type type_;
  std::size_t n_;
};

}  // namespace nefsim::neuron_support
