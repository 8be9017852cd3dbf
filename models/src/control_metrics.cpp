// The control metrics exactly as README "Control metrics" defines them, so every number can be
// recomputed by hand from a probe file: e = y - r, e0 = e at the first sample, progress
// p = 1 - e / e0, crossings interpolated linearly between samples, integrals by the trapezoid rule.

#include "nefsim/models/control_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::models {
namespace {

[[noreturn]] void fail(const std::string& message) { throw Error("control metrics: " + message); }

void require_finite(std::span<const double> v, const char* name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      fail(std::string(name) + "[" + std::to_string(i) + "] is not finite (" + format_number(v[i]) +
           ")");
}

void validate(std::span<const double> t, std::span<const double> y, std::span<const double> u,
              const MetricOptions& options) {
  if (t.size() < 2) fail("needs at least 2 samples (got " + std::to_string(t.size()) + ")");
  if (y.size() != t.size())
    fail("y has " + std::to_string(y.size()) + " samples for " + std::to_string(t.size()) +
         " times");
  if (!u.empty() && u.size() != t.size())
    fail("u has " + std::to_string(u.size()) + " samples for " + std::to_string(t.size()) +
         " times (pass none for no control signal)");
  if (!(options.band > 0 && options.band < 1))
    fail("band must be in (0, 1) (got " + format_number(options.band) + ")");
  if (!(options.steady_fraction > 0 && options.steady_fraction <= 1))
    fail("steady_fraction must be in (0, 1] (got " + format_number(options.steady_fraction) + ")");
  if (!std::isfinite(options.reference))
    fail("the reference is not finite (" + format_number(options.reference) + ")");
  require_finite(t, "t");
  require_finite(y, "y");
  require_finite(u, "u");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      fail("t must be strictly increasing (t[" + std::to_string(i) + "] = " + format_number(t[i]) +
           " after t[" + std::to_string(i - 1) + "] = " + format_number(t[i - 1]) + ")");
}

// The time at which the line through (t0, v0) and (t1, v1) takes the value level.
double crossing(double t0, double v0, double t1, double v1, double level) {
  return t0 + (level - v0) / (v1 - v0) * (t1 - t0);
}

// The first time the progress p reaches level, interpolated; none if it never does. p[0] = 0 is
// below every level asked for, so a reaching sample always has a predecessor below the level.
std::optional<double> first_reach(std::span<const double> t, const std::vector<double>& p,
                                  double level) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (p[i] >= level) return crossing(t[i - 1], p[i - 1], t[i], p[i], level);
  return std::nullopt;
}

// The trapezoid rule for the integral of f(i) over the samples.
template <class F>
double trapezoid(std::span<const double> t, F f) {
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) sum += 0.5 * (f(i - 1) + f(i)) * (t[i] - t[i - 1]);
  return sum;
}

// Rise time, overshoot and settling time: each relative to the initial deviation e0 != 0.
void step_response_metrics(std::span<const double> t, const std::vector<double>& e,
                           const MetricOptions& options, ControlMetrics& m) {
  const std::size_t n = t.size();
  const double e0 = e[0], deviation = std::abs(e0);
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = 1 - e[i] / e0;
  if (const auto t90 = first_reach(t, p, 0.9)) m.rise_time = *t90 - *first_reach(t, p, 0.1);

  // -s e is how far the response is past the reference (s = sign(e0)), so the largest of it is
  // the peak excursion; 0 when the response never crosses.
  double past = 0.0;
  for (const double ei : e) past = std::max(past, -std::copysign(1.0, e0) * ei);
  m.overshoot_percent = 100 * past / deviation;

  // The first sample is out of the band (|e0| > band |e0| since band < 1), except when a
  // subnormal e0 rounds band |e0| up to |e0|; the walk stops there either way.
  const double limit = options.band * deviation;
  std::size_t last_out = n - 1;
  while (last_out > 0 && std::abs(e[last_out]) <= limit) --last_out;
  if (last_out + 1 < n)
    m.settling_time = crossing(t[last_out], e[last_out], t[last_out + 1], e[last_out + 1],
                               std::copysign(limit, e[last_out]));
}

}  // namespace

ControlMetrics control_metrics(std::span<const double> t, std::span<const double> y,
                               std::span<const double> u, const MetricOptions& options) {
  validate(t, y, u, options);
  const std::size_t n = t.size();
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = y[i] - options.reference;

  ControlMetrics m;
  if (e[0] != 0) step_response_metrics(t, e, options, m);

  // The window t >= t_last - f (t_last - t_first), written from t_first so that f = 1 takes
  // exactly every sample; the last sample counts even if rounding puts it outside.
  const double from = t[0] + (1 - options.steady_fraction) * (t[n - 1] - t[0]);
  double sum = std::abs(e[n - 1]);
  std::size_t count = 1;
  for (std::size_t i = n - 1; i-- > 0 && t[i] >= from;) {
    sum += std::abs(e[i]);
    ++count;
  }
  m.steady_state_error = sum / static_cast<double>(count);

  m.iae = trapezoid(t, [&](std::size_t i) { return std::abs(e[i]); });
  m.itae = trapezoid(t, [&](std::size_t i) { return t[i] * std::abs(e[i]); });
  if (!u.empty()) m.isc = trapezoid(t, [&](std::size_t i) { return u[i] * u[i]; });
  return m;
}

}  // namespace nefsim::models
