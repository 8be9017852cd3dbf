#pragma once
// Synapse filters (Nengo's Lowpass and Alpha) and their discrete form by zero-order hold
// with the leading delay removed, as Nengo does: y[k] depends on x[k]. The simulator adds
// Nengo's one-step "update" delay itself, by reading a filtered value in the step after it
// was computed.

#include <cstddef>
#include <string>
#include <vector>

namespace nefsim {

/// A synapse description: none, Lowpass(tau) or Alpha(tau), tau in seconds (> 0).
struct Synapse {
  enum class Kind { none, lowpass, alpha };
  Kind kind = Kind::none;
  double tau = 0.0;

  static Synapse none() { return {}; }
  /// Throws ValidationError("synapse", "tau", ...) unless tau > 0 and finite.
  static Synapse lowpass(double tau);
  static Synapse alpha(double tau);
  bool is_none() const { return kind == Kind::none; }
  /// "none", "Lowpass(0.005)", "Alpha(0.01)".
  std::string describe() const;
  bool operator==(const Synapse&) const = default;
};

/// y[k] = a1 y[k-1] + a2 y[k-2] + b0 x[k] + b1 x[k-1]; order 0 means y = x.
struct DiscreteFilter {
  int order = 0;
  double a1 = 0, a2 = 0, b0 = 1, b1 = 0;
};

/// Zero-order-hold discretisation of a synapse for step dt.
///   Lowpass: a = exp(-dt/tau); y[k] = a y[k-1] + (1 - a) x[k].
///   Alpha:   1/(tau s + 1)^2 -> a1 = 2a, a2 = -a^2, b0 = 1 - a - (dt/tau) a,
///            b1 = a (dt/tau - 1 + a), which has unit DC gain.
DiscreteFilter discretize(const Synapse& synapse, double dt);

/// The state of one filter applied elementwise to a vector of n signals.
class FilterState {
 public:
  FilterState(const DiscreteFilter& filter, std::size_t n);
  /// Advances by one step with input x[0..n); the output is written to y[0..n).
  /// Allocation-free.
  void step(const double* x, double* y);
  std::size_t size() const { return y1_.size(); }

 private:
  DiscreteFilter f_;
  std::vector<double> y1_, y2_, x1_;
};

}  // namespace nefsim
