// An ensemble's numbers: encoders (unit length), gain and bias (from max rates and intercepts
// through its neuron type, or given), the encoders scaled by gain / radius, and eval points.

#include <cmath>

#include "build/steps.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::frontend::builder {
namespace {

// Gains and biases given by the user (Nengo's Ensemble.gain and .bias); the max rates and
// intercepts they imply are recorded for reports and the chip mapper.
void explicit_gain_bias(const Ensemble& e, BuiltEnsemble& b, const std::string& where) {
  if (!e.gain() || !e.bias())
    throw BuildError(where + (e.gain() ? "gain" : "bias") + " is set but " +
                     (e.gain() ? "bias" : "gain") + " is not; give both or neither");
  if (e.tuning_set())
    throw BuildError(where +
                     "gain and bias replace max_rates and intercepts; set one pair, not both");
  const std::size_t n = b.n_neurons;
  Rng gain_rng = stream(b.seed, "gain");
  b.gain = sample_or_explain(*e.gain(), n, 1, gain_rng, where, "gain").col(0);
  Rng bias_rng = stream(b.seed, "bias");
  b.bias = sample_or_explain(*e.bias(), n, 1, bias_rng, where, "bias").col(0);
  for (std::size_t i = 0; i < n; ++i) {
    const double g = b.gain[static_cast<Eigen::Index>(i)], c = b.bias[static_cast<Eigen::Index>(i)];
    if (!(std::isfinite(g) && g > 0))
      throw BuildError(where + "gain: neuron " + std::to_string(i) +
                       ": must be finite and > 0 (got " + format_number(g) + ")");
    if (!std::isfinite(c))
      throw BuildError(where + "bias: neuron " + std::to_string(i) + ": must be finite (got " +
                       format_number(c) + ")");
  }
  e.neuron()->max_rates_intercepts(b.gain, b.bias, b.max_rates, b.intercepts);
}

// Max rates and intercepts sampled, gain and bias from the neuron type.
void sampled_gain_bias(const Ensemble& e, BuiltEnsemble& b, const std::string& where) {
  const std::size_t n = b.n_neurons;
  Rng icpt_rng = stream(b.seed, "intercepts");
  b.intercepts = sample_or_explain(*e.intercepts(), n, 1, icpt_rng, where, "intercepts").col(0);
  Rng rate_rng = stream(b.seed, "max_rates");
  b.max_rates = sample_or_explain(*e.max_rates(), n, 1, rate_rng, where, "max_rates").col(0);
  try {
    e.neuron()->gain_bias(b.max_rates, b.intercepts, b.gain, b.bias);
  } catch (const ValidationError& err) {
    throw BuildError(where + err.attr() + ": " + err.message());
  }
}

BuiltEnsemble build_ensemble(const Ensemble& e, std::uint64_t network_seed) {
  BuiltEnsemble b;
  b.name = e.name();
  b.n_neurons = e.n_neurons();
  b.dimensions = e.dimensions();
  b.radius = e.radius();
  b.neuron = e.neuron();
  b.seed = e.seed().value_or(derive_seed(network_seed, "ensemble/" + e.name()));
  const std::string where = ensemble_where(e);
  const std::size_t n = b.n_neurons, d = b.dimensions;

  Rng enc_rng = stream(b.seed, "encoders");
  b.encoders = sample_or_explain(*e.encoders(), n, d, enc_rng, where, "encoders");
  for (std::size_t i = 0; i < n; ++i) {
    const double norm = b.encoders.row(i).norm();
    if (!(norm > 0) || !std::isfinite(norm))
      throw BuildError(where + "encoder " + std::to_string(i) + " has zero or non-finite length");
    b.encoders.row(i) /= norm;
  }
  if (e.gain() || e.bias()) explicit_gain_bias(e, b, where);
  else sampled_gain_bias(e, b, where);
  require_finite(b.gain, where + "gain");
  require_finite(b.bias, where + "bias");
  b.scaled_encoders = b.encoders.array().colwise() * (b.gain.array() / b.radius);
  require_finite(b.scaled_encoders, where + "encoders scaled by gain / radius (radius " +
                                        format_number(b.radius) + ")");

  for (const auto& [variable, dist] : e.initial_state()) {
    Rng state_rng(derive_seed(b.seed, "initial_state/" + variable));
    const std::string attr = "initial_state." + variable;
    const Eigen::VectorXd values =
        sample_or_explain(*dist, n, 1, state_rng, where, attr.c_str()).col(0);
    b.initial_state[variable].assign(values.begin(), values.end());
  }
  try {
    b.neuron->check_initial_state(n, b.initial_state);
  } catch (const ValidationError& err) {
    throw BuildError(where + "initial_state: " + err.message());
  }

  Rng eval_rng = stream(b.seed, "eval_points");
  // Explicit eval points are as many as are given (as Nengo's), unless n_eval_points says.
  const auto* given = dynamic_cast<const Samples*>(e.eval_points().get());
  const std::size_t m = given && !e.n_eval_points_set()
                            ? static_cast<std::size_t>(given->values().rows())
                            : e.n_eval_points();
  b.eval_points = sample_or_explain(*e.eval_points(), m, d, eval_rng, where, "eval_points");
  // Sampled eval points live in the unit ball and are scaled to the radius; explicit ones are
  // already in represented units (as in Nengo).
  if (!dynamic_cast<const Samples*>(e.eval_points().get())) b.eval_points *= b.radius;
  require_finite(b.eval_points, where + "eval_points (radius " + format_number(b.radius) + ")");
  return b;
}

}  // namespace

void build_ensembles(BuildContext& ctx) {
  for (const Ensemble& e : ctx.net.ensembles())
    ctx.model.ensembles.push_back(build_ensemble(e, ctx.net.seed()));
}

}  // namespace nefsim::frontend::builder
