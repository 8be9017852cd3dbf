// Synapses: the ZOH coefficients against their exponential formulas, and the discrete step
// responses against the continuous ones sampled at the step ends.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/synapse.hpp"

using namespace nefsim;

namespace {

// Output after each of `steps` steps of a unit step input applied from the first step.
std::vector<double> step_response(const Synapse& syn, double dt, int steps) {
  FilterState state(discretize(syn, dt), 1);
  std::vector<double> y(steps);
  const double one = 1.0;
  for (int k = 0; k < steps; ++k) state.step(&one, &y[k]);
  return y;
}

}  // namespace

TEST(Synapse, LowpassCoefficients) {
  const DiscreteFilter f = discretize(Synapse::lowpass(0.005), 0.001);
  EXPECT_EQ(f.order, 1);
  EXPECT_NEAR(f.a1, std::exp(-0.2), 1e-15);
  EXPECT_NEAR(f.b0, 1 - std::exp(-0.2), 1e-15);
  EXPECT_EQ(f.a2, 0.0);
  EXPECT_EQ(f.b1, 0.0);
  EXPECT_NEAR(f.b0 / (1 - f.a1), 1.0, 1e-14);  // DC gain
}

TEST(Synapse, AlphaCoefficients) {
  const double tau = 0.01, dt = 0.001, a = std::exp(-dt / tau), r = dt / tau;
  const DiscreteFilter f = discretize(Synapse::alpha(tau), dt);
  EXPECT_EQ(f.order, 2);
  EXPECT_NEAR(f.a1, 2 * a, 1e-15);
  EXPECT_NEAR(f.a2, -a * a, 1e-15);
  EXPECT_NEAR(f.b0, 1 - a - r * a, 1e-15);
  EXPECT_NEAR(f.b1, a * (r - 1 + a), 1e-15);
  EXPECT_NEAR((f.b0 + f.b1) / (1 - f.a1 - f.a2), 1.0, 1e-12);  // DC gain
}

TEST(Synapse, LowpassStepResponseIsExactAtStepEnds) {
  // With the ZOH delay removed, the output after k steps (k = 1, 2, ...) is the continuous
  // response at t = k dt: y[k - 1] = 1 - exp(-k dt / tau).
  const double tau = 0.005, dt = 0.001;
  const auto y = step_response(Synapse::lowpass(tau), dt, 100);
  for (int k = 1; k <= 100; ++k) EXPECT_NEAR(y[k - 1], 1 - std::exp(-k * dt / tau), 1e-14) << k;
}

TEST(Synapse, AlphaStepResponseIsExactAtStepEnds) {
  const double tau = 0.01, dt = 0.001;
  const auto y = step_response(Synapse::alpha(tau), dt, 300);
  for (int k = 1; k <= 300; ++k) {
    const double t = k * dt;
    EXPECT_NEAR(y[k - 1], 1 - (1 + t / tau) * std::exp(-t / tau), 1e-13) << k;
  }
  // Also for a step 10^4 times smaller than tau. The double pole near 1 makes the
  // second-order recursion lose accuracy as ~eps / (dt/tau)^2, hence the looser bound.
  const auto fine = step_response(Synapse::alpha(0.1), 1e-5, 20000);
  for (int k : {1, 10, 1000, 20000}) {
    const double t = k * 1e-5;
    EXPECT_NEAR(fine[k - 1], 1 - (1 + t / 0.1) * std::exp(-t / 0.1), 1e-8) << k;
  }
}

TEST(Synapse, NoneIsIdentity) {
  const DiscreteFilter f = discretize(Synapse::none(), 0.001);
  EXPECT_EQ(f.order, 0);
  FilterState state(f, 3);
  const double x[3] = {1, -2, 3.5};
  double y[3];
  state.step(x, y);
  EXPECT_EQ(y[0], 1);
  EXPECT_EQ(y[1], -2);
  EXPECT_EQ(y[2], 3.5);
}

TEST(Synapse, ElementsAreIndependentAndInPlaceWorks) {
  FilterState state(discretize(Synapse::alpha(0.005), 0.001), 2);
  FilterState single(discretize(Synapse::alpha(0.005), 0.001), 1);
  EXPECT_EQ(state.size(), 2u);
  for (int k = 0; k < 50; ++k) {
    double xy[2] = {std::sin(0.3 * k), 1.0};  // filtered in place
    const double x0 = xy[0];
    double y0;
    state.step(xy, xy);
    single.step(&x0, &y0);
    EXPECT_EQ(xy[0], y0);
  }
}

TEST(Synapse, FirstOrderFilterWithB1RunsAsGeneral) {
  DiscreteFilter f;
  f.order = 1;
  f.a1 = 0.5;
  f.b0 = 0.25;
  f.b1 = 0.25;
  FilterState state(f, 1);
  const double xs[] = {1, 0, 0};
  const double expected[] = {0.25, 0.125 + 0.25, 0.1875};
  for (int k = 0; k < 3; ++k) {
    double y;
    state.step(&xs[k], &y);
    EXPECT_DOUBLE_EQ(y, expected[k]) << k;
  }
}

TEST(Synapse, ValidationAndDescribe) {
  try {
    Synapse::lowpass(0);
    FAIL() << "tau = 0 accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.object(), "synapse");
    EXPECT_EQ(e.attr(), "tau");
    EXPECT_EQ(e.message(), "must be > 0 (got 0); use no synapse for a direct connection");
  }
  EXPECT_THROW(Synapse::lowpass(-0.005), ValidationError);
  EXPECT_THROW(Synapse::alpha(0), ValidationError);
  EXPECT_THROW(Synapse::alpha(NAN), ValidationError);
  EXPECT_THROW(Synapse::lowpass(INFINITY), ValidationError);
  EXPECT_THROW(discretize(Synapse::lowpass(0.005), 0), ValidationError);
  EXPECT_EQ(Synapse::none().describe(), "none");
  EXPECT_EQ(Synapse::lowpass(0.005).describe(), "Lowpass(0.005)");
  EXPECT_EQ(Synapse::alpha(0.01).describe(), "Alpha(0.01)");
  EXPECT_TRUE(Synapse::none().is_none());
  EXPECT_EQ(Synapse::lowpass(0.005), Synapse::lowpass(0.005));
  EXPECT_NE(Synapse::lowpass(0.005), Synapse::alpha(0.005));
}
