#pragma once
// Synapse filters as Nengo's: Lowpass, Alpha, a general LinearFilter(num, den) and the FIR
// Triangle, and their discrete form for a step dt. Continuous filters are discretised by
// zero-order hold with the leading delay removed, as Nengo does: y[k] depends on x[k]. The
// simulator adds Nengo's one-step "update" delay itself, by reading a filtered value in the
// step after it was computed; so every synapse but none (even Lowpass(0), which does not
// filter) delays its input by one step, as every Nengo synapse does and synapse=None does not.

#include <cstddef>
#include <string>
#include <vector>

namespace nefsim {

/// A synapse description: none, Lowpass(tau), Alpha(tau), LinearFilter(num, den, analog) or
/// Triangle(t).
struct Synapse {
  enum class Kind { none, lowpass, alpha, linear_filter, triangle };
  Kind kind = Kind::none;
  /// Lowpass' and Alpha's time constant, or Triangle's length t, in seconds.
  double tau = 0.0;
  /// LinearFilter's transfer function, highest power first: in s when analog, else in z.
  std::vector<double> num, den;
  bool analog = true;

  static Synapse none() { return {}; }
  /// Throws ValidationError("synapse", "tau", ...) unless tau >= 0 and finite. tau = 0 does
  /// not filter but, unlike none, still delays by one step (as in Nengo).
  static Synapse lowpass(double tau);
  static Synapse alpha(double tau);
  /// A transfer function num(s)/den(s), discretised by zero-order hold at the simulator's dt
  /// (analog), or num(z)/den(z) as given (not analog). Throws ValidationError("synapse",
  /// "num" or "den", ...) unless den is non-empty with a non-zero leading coefficient, num is
  /// non-empty and no longer than den (a proper filter), and every coefficient is finite.
  static Synapse linear_filter(std::vector<double> num, std::vector<double> den,
                               bool analog = true);
  /// Nengo's triangular FIR filter, round(t / dt) + 1 taps; t = 0 passes its input through
  /// (with the one-step delay). Throws ValidationError("synapse", "t", ...) unless t >= 0 and
  /// finite.
  static Synapse triangle(double t);
  bool is_none() const { return kind == Kind::none; }
  /// "none", "Lowpass(0.005)", "Alpha(0.01)", "LinearFilter([1], [0.005, 1])",
  /// "LinearFilter([0.1], [1, -0.9], analog=False)", "Triangle(0.01)".
  std::string describe() const;
  bool operator==(const Synapse&) const = default;
};

/// y[k] = sum_{i=1}^{na} a[i-1] y[k-i] + sum_{j=0}^{nb-1} b[j] x[k-j], na = a.size(),
/// nb = b.size(); the default (no a, b = {1}) is y = x. Note the sign of a: y[k] = a[0] y[k-1]
/// + ..., that is a discrete denominator 1 - a[0] z^-1 - a[1] z^-2 - ...
struct DiscreteFilter {
  std::vector<double> a;
  std::vector<double> b{1.0};
  /// The number of past values the filter keeps: max(na, nb - 1).
  std::size_t order() const;
  bool operator==(const DiscreteFilter&) const = default;
};

/// The discrete form of a synapse for step dt:
///   none, Lowpass(0), Alpha(0), Triangle with one tap: y = x.
///   Lowpass: a = exp(-dt/tau); y[k] = a y[k-1] + (1 - a) x[k].
///   Alpha:   1/(tau s + 1)^2 -> a = {2e, -e^2}, b = {1 - e - r e, e (r - 1 + e)} with
///            e = exp(-r), r = dt/tau, which has unit DC gain.
///   LinearFilter: zero-order hold of the state-space form (analog), as Nengo's
///            cont2discrete; then, as Nengo's steppers, when the filter has no direct
///            feedthrough (num shorter than den) the numerator's leading zero is dropped, so
///            that y[k] depends on x[k] rather than only on x[k-1].
///   Triangle: the FIR taps (n, n-1, ..., 1) / (n (n + 1) / 2), n = round(t/dt) + 1.
/// The filter runs in this direct form, whose rounding grows as its poles exp(-dt/tau) near 1,
/// roughly as eps / (dt/tau)^order: against Nengo's state-space stepping, a third-order filter
/// of 2 and 5 ms (Lowpass(0.002) after Alpha(0.005)) agrees within 1e-14 relative at dt = 1e-3,
/// 1.4e-11 at 1e-4 and 5e-9 at 1e-5.
/// Throws ValidationError("simulator", "dt", ...) unless dt > 0, and ValidationError
/// ("synapse", ...) when the discrete filter would have non-finite coefficients or an
/// unreasonable number of taps.
DiscreteFilter discretize(const Synapse& synapse, double dt);

/// The state of one filter applied elementwise to a vector of n signals.
class FilterState {
 public:
  FilterState(const DiscreteFilter& filter, std::size_t n);
  /// Advances by one step with input x[0..n); the output is written to y[0..n), which may be
  /// x itself. Allocation-free.
  void step(const double* x, double* y);
  std::size_t size() const { return n_; }

 private:
  enum class Mode { gain, first_order, second_order, general };
  Mode mode_ = Mode::gain;
  std::size_t n_ = 0;
  // gain: y = b0 x. first_order: y = a1 y1 + b0 x. second_order: y = a1 y1 + a2 y2 + b0 x
  // + b1 x1.
  double a1_ = 0, a2_ = 0, b0_ = 1, b1_ = 0;
  std::vector<double> y1_, y2_, x1_;
  // general: the past inputs and outputs, rows of n, in a ring of rows_ rows whose row head_
  // holds lag 1; acc_ is the output being summed.
  DiscreteFilter f_;
  std::size_t rows_ = 0, head_ = 0;
  std::vector<double> xs_, ys_, acc_;
};

}  // namespace nefsim
