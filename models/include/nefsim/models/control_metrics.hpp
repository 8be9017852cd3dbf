#pragma once
// The paper's seven control metrics of a regulated response y(t) toward a reference r, and of
// its control signal u(t). README "Control metrics" gives the exact definitions.

#include <optional>
#include <span>

namespace nefsim::models {

struct MetricOptions {
  double reference = 0.0;
  /// Settling band as a fraction of the initial deviation |y(t0) - r| (0.02 or 0.05).
  double band = 0.05;
  /// Steady-state error: the mean |y - r| over this final fraction of the run.
  double steady_fraction = 0.1;
};

// The three step-response metrics are relative to the initial deviation, so they are none for a
// response that starts at its reference (a cart regulated to where it starts); the four
// integral ones are defined for every response.
struct ControlMetrics {
  std::optional<double> rise_time;  // s; none when the response never crosses 10 % of the deviation
  std::optional<double> overshoot_percent;  // peak excursion past r, % of the initial deviation
  std::optional<double> settling_time;      // s from t0; none when it never stays in the band
  double steady_state_error = 0.0;
  double iae = 0.0, itae = 0.0;
  std::optional<double> isc;  // only with a control signal
};

/// t ascending, y and u the same length as t (u may be empty). Throws nefsim::Error on
/// mismatched lengths, fewer than two samples or a non-finite value.
ControlMetrics control_metrics(std::span<const double> t, std::span<const double> y,
                               std::span<const double> u, const MetricOptions& options);

}  // namespace nefsim::models
