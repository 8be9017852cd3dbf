// Control metrics: a hand-computed five-sample response, first-order decays against the closed
// forms of their integrals and crossing times, an underdamped response against its overshoot
// formula and root-found crossings, and the errors for each kind of bad input.

#include <cmath>
#include <functional>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/control_metrics.hpp"

namespace nefsim::models {
namespace {

using Samples = std::vector<double>;

using test::error_of;

// A response that starts at its reference (a cart regulated to where it starts) has no initial
// deviation to measure rise, overshoot and settling against; the integral metrics remain, here
// against the trapezoid rule by hand.
TEST(ControlMetrics, AResponseStartingAtItsReferenceHasOnlyTheIntegralMetrics) {
  const Samples t{0, 1, 2, 3}, y{0, 0.5, -0.5, 0}, u{1, 2, 0, 0};
  const ControlMetrics m = control_metrics(t, y, u, {.reference = 0, .steady_fraction = 0.5});
  EXPECT_FALSE(m.rise_time);
  EXPECT_FALSE(m.overshoot_percent);
  EXPECT_FALSE(m.settling_time);
  EXPECT_DOUBLE_EQ(m.iae, 0.25 + 0.5 + 0.25);                           // |e|: 0, .5, .5, 0
  EXPECT_DOUBLE_EQ(m.itae, 0.5 * 0.5 + 0.5 * (0.5 + 1.0) + 0.5 * 1.0);  // t |e|: 0, .5, 1, 0
  EXPECT_DOUBLE_EQ(*m.isc, 0.5 * (1 + 4) + 0.5 * 4 + 0);
  EXPECT_DOUBLE_EQ(m.steady_state_error, 0.25);  // t >= 1.5: |e| .5 and 0
}

TEST(ControlMetrics, FiveSamplesByHand) {
  const Samples t{0, 1, 2, 3, 4}, y{1, 0.5, -0.2, 0.04, 0.01};
  const ControlMetrics m =
      control_metrics(t, y, {}, {.reference = 0, .band = 0.1, .steady_fraction = 0.5});
  // p = 1 - e: 0, 0.5, 1.2, 0.96, 0.99. p = 0.1 at 0.1 / 0.5 = 0.2; p = 0.9 at 1 + 0.4 / 0.7.
  ASSERT_TRUE(m.rise_time);
  EXPECT_NEAR(*m.rise_time, 1 + 0.4 / 0.7 - 0.2, 1e-15);
  EXPECT_NEAR(*m.overshoot_percent, 20, 1e-13);
  // The last sample out of |e| <= 0.1 is t = 2 (e = -0.2); the line to (3, 0.04) enters the band
  // at e = -0.1, after 0.1 of its rise of 0.24.
  ASSERT_TRUE(m.settling_time);
  EXPECT_NEAR(*m.settling_time, 2 + 0.1 / 0.24, 1e-15);
  EXPECT_NEAR(m.steady_state_error, (0.2 + 0.04 + 0.01) / 3, 1e-15);  // t >= 4 - 0.5 * 4
  EXPECT_NEAR(m.iae, 0.75 + 0.35 + 0.12 + 0.025, 1e-15);  // |e| = 1, 0.5, 0.2, 0.04, 0.01
  // t |e| = 0, 0.5, 0.4, 0.12, 0.04
  EXPECT_NEAR(m.itae, 0.25 + 0.45 + 0.26 + 0.08, 1e-15);
  EXPECT_FALSE(m.isc);
}

TEST(ControlMetrics, AResponseThatNeverArrivesHasNoRiseOrSettlingTime) {
  const Samples t{0, 1, 2, 3}, y{1, 0.8, 0.5, 0.3};
  const ControlMetrics m = control_metrics(t, y, {}, {});
  EXPECT_FALSE(m.rise_time);
  EXPECT_FALSE(m.settling_time);
  EXPECT_EQ(m.overshoot_percent, 0.0);
  EXPECT_NEAR(m.steady_state_error, 0.3, 1e-15);  // only the last sample is in the final 10 %
}

struct Decay {
  double e0, reference;
};
void PrintTo(const Decay& d, std::ostream* os) { *os << "e0 " << d.e0 << ", r " << d.reference; }

class ControlMetricsFirstOrder : public ::testing::TestWithParam<Decay> {};

// y = r + e0 exp(-(t - t0) / tau) on [t0, T], sampled every 1e-4 s, with u = 3 (y - r).
// The run starts at t0 > 0 so that the times are absolute, as in a probe file.
TEST_P(ControlMetricsFirstOrder, MatchClosedForms) {
  const auto [e0, r] = GetParam();
  const double tau = 0.2, t0 = 0.25, D = 2.0, dt = 1e-4, T = t0 + D;
  const auto n = static_cast<std::size_t>(std::lround(D / dt)) + 1;
  Samples t(n), y(n), u(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = t0 + static_cast<double>(i) * dt;
    const double e = e0 * std::exp(-(t[i] - t0) / tau);
    y[i] = r + e;
    u[i] = 3 * e;
  }
  const MetricOptions options{.reference = r, .band = 0.05, .steady_fraction = 0.1};
  const ControlMetrics m = control_metrics(t, y, u, options);
  const double a = std::abs(e0), decayed = std::exp(-D / tau);
  // Linear interpolation puts crossings O(dt^2 / tau) ~ 1e-8 s off and the trapezoid rule is
  // O((dt / tau)^2) ~ 1e-7 relative; the nearest sample would be up to dt = 1e-4 s off.

  ASSERT_TRUE(m.rise_time);
  EXPECT_NEAR(*m.rise_time, tau * std::log(9.0), 3e-8);  // from e = 0.9 e0 to e = 0.1 e0
  EXPECT_EQ(m.overshoot_percent, 0.0);
  ASSERT_TRUE(m.settling_time);
  EXPECT_NEAR(*m.settling_time, t0 + tau * std::log(20.0), 3e-8);  // e = 0.05 e0
  const double iae = a * tau * (1 - decayed);
  EXPECT_NEAR(m.iae, iae, 1e-6 * iae);
  // integral over [t0, T] of t |e0| exp(-(t - t0) / tau) dt
  const double itae = a * (t0 * tau * (1 - decayed) + tau * tau * (1 - decayed * (1 + D / tau)));
  EXPECT_NEAR(m.itae, itae, 1e-6 * itae);
  // The mean of |e| over the window [T - 0.1 D, T]; the sample mean differs from the integral's
  // by O(dt / window) = 5e-4 relative at most.
  const double window = 0.1 * D;
  const double sse = a * tau * (std::exp(-(D - window) / tau) - decayed) / window;
  EXPECT_NEAR(m.steady_state_error, sse, 5e-4 * sse);
  ASSERT_TRUE(m.isc);
  const double isc = 9 * e0 * e0 * tau / 2 * (1 - decayed * decayed);
  EXPECT_NEAR(*m.isc, isc, 1e-6 * isc);
  EXPECT_GT(T, *m.settling_time);
}

INSTANTIATE_TEST_SUITE_P(ControlMetrics, ControlMetricsFirstOrder,
                         ::testing::Values(Decay{1.5, 0.0}, Decay{-2.0, 1.5}));

TEST(ControlMetrics, UnderdampedSecondOrderMatchesItsFormulaAndRootFinds) {
  const double zeta = 0.3, omega = 4, e0 = 1.2, r = -0.4;
  const double root = std::sqrt(1 - zeta * zeta), wd = omega * root;
  const auto e_of = [&](double t) {
    return e0 * std::exp(-zeta * omega * t) * (std::cos(wd * t) + zeta / root * std::sin(wd * t));
  };
  const double dt = 1e-4;
  const std::size_t n = 100001;  // 10 s
  Samples t(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i) * dt;
    y[i] = r + e_of(t[i]);
  }
  const ControlMetrics m = control_metrics(t, y, {}, {.reference = r});
  EXPECT_NEAR(*m.overshoot_percent, 100 * std::exp(-std::numbers::pi * zeta / root), 1e-5);

  // p = 1 - e / e0 rises monotonically on [0, pi / wd], where de/dt ~ -sin(wd t) < 0: bisect
  // there for p = level.
  const auto reach = [&](double level) {
    double lo = 0, hi = std::numbers::pi / wd;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (1 - e_of(mid) / e0 < level ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  ASSERT_TRUE(m.rise_time);
  EXPECT_NEAR(*m.rise_time, reach(0.9) - reach(0.1), 1e-7);
  // The amplitude of cos + zeta / root sin is 1 / root, so |e| <= e0 exp(-zeta omega t) / root
  // and the response stays in the 5 % band after t_bound. Step back from there to the last time
  // |e| leaves the band, then bisect for the crossing.
  const double limit = 0.05 * e0, t_bound = std::log(1 / (0.05 * root)) / (zeta * omega);
  double out = t_bound;
  while (std::abs(e_of(out)) <= limit) out -= 1e-3;
  double in = out + 1e-3;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (out + in);
    (std::abs(e_of(mid)) > limit ? out : in) = mid;
  }
  ASSERT_TRUE(m.settling_time);
  EXPECT_NEAR(*m.settling_time, in, 1e-7);
}

TEST(ControlMetrics, BadInputsAreNamed) {
  const Samples t{0, 1, 2}, y{1, 0.5, 0.1}, u{1, 2, 3};
  const auto expect = [](const std::function<void()>& f, const std::string& part) {
    const std::string message = error_of(f);
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  expect([&] { control_metrics(Samples{0}, Samples{1}, {}, {}); }, "at least 2 samples (got 1)");
  expect([&] { control_metrics(t, Samples{1, 0.5}, {}, {}); }, "y has 2 samples for 3 times");
  expect([&] { control_metrics(t, y, Samples{1}, {}); }, "u has 1 samples for 3 times");
  expect(
      [&] {
        control_metrics(Samples{0, 1, 1}, y, {}, {});
      },
      "t must be strictly increasing (t[2] = 1 after t[1] = 1)");
  expect(
      [&] {
        control_metrics(Samples{0, 2, 1}, y, {}, {});
      },
      "t must be strictly increasing (t[2] = 1 after t[1] = 2)");
  expect([&] { control_metrics(Samples{0, NAN, 2}, y, {}, {}); }, "t[1] is not finite");
  expect([&] { control_metrics(t, Samples{1, 0.5, INFINITY}, {}, {}); }, "y[2] is not finite");
  expect([&] { control_metrics(t, y, Samples{NAN, 0, 0}, {}); }, "u[0] is not finite");
  expect([&] { control_metrics(t, y, u, {.reference = NAN}); }, "reference is not finite");
  for (const double band : {0.0, 1.0, -0.1, static_cast<double>(NAN)})
    expect([&] { control_metrics(t, y, u, {.band = band}); }, "band must be in (0, 1)");
  for (const double f : {0.0, 1.5, static_cast<double>(NAN)})
    expect([&] { control_metrics(t, y, u, {.steady_fraction = f}); },
           "steady_fraction must be in (0, 1]");
  // The whole run as the window is allowed: the mean of |e| over every sample.
  EXPECT_NEAR(control_metrics(t, y, u, {.steady_fraction = 1}).steady_state_error,
              (1 + 0.5 + 0.1) / 3, 1e-15);
}

}  // namespace
}  // namespace nefsim::models
