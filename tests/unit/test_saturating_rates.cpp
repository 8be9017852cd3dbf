// Sigmoid and Tanh against Nengo 4.0's own numbers (nengo.Sigmoid / nengo.Tanh, tau_ref 0.0025:
// gain_bias([100, 300], [-0.5, 0.2]) and step at J = -1.5, 0, 2, printed by Nengo itself).

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/saturating_rates.hpp"

namespace nefsim {
namespace {

void expect_gain_bias(const NeuronType& t, const std::vector<double>& gain,
                      const std::vector<double>& bias) {
  Eigen::VectorXd g, b;
  t.gain_bias(Eigen::Vector2d(100, 300), Eigen::Vector2d(-0.5, 0.2), g, b);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(g[i], gain[i], 1e-15 * std::abs(gain[i])) << i;
    EXPECT_NEAR(b[i], bias[i], 1e-15 * std::abs(bias[i])) << i;
  }
}

TEST(SaturatingRates, SigmoidIsNengos) {
  const Sigmoid s(0.0025);
  EXPECT_DOUBLE_EQ(s.rate(-1.5), 72.97020952254253);
  EXPECT_DOUBLE_EQ(s.rate(0.0), 200.0);
  EXPECT_DOUBLE_EQ(s.rate(2.0), 352.318831191153);
  // Below half of 1 / tau_ref the gain is negative, as Nengo's.
  expect_gain_bias(s, {-0.7324081924454063, 1.3732653608351375},
                   {-0.3662040962227032, -0.2746530721670275});
  EXPECT_FALSE(s.spiking());
}

TEST(SaturatingRates, TanhIsNengos) {
  const Tanh t(0.0025);
  EXPECT_DOUBLE_EQ(t.rate(-1.5), -362.0593014579466);
  EXPECT_DOUBLE_EQ(t.rate(0.0), 0.0);
  EXPECT_DOUBLE_EQ(t.rate(2.0), 385.6110320303268);
  expect_gain_bias(t, {0.1702752079219969, 1.2161938431595707},
                   {0.08513760396099845, -0.24323876863191415});
}

// The intercept is the curve's middle and x = 1 its max rate; the inverse (max_rates_intercepts)
// gives them back.
TEST(SaturatingRates, TuningPlacesMiddleAndMaxRate) {
  for (const NeuronTypePtr& t : {make_neuron_type("sigmoid", {{"tau_ref", 0.002}}),
                                 make_neuron_type("tanh", {{"tau_ref", 0.002}})}) {
    const Eigen::Vector3d max_rates(260, 330, 480), intercepts(-0.7, 0.1, 0.6);
    Eigen::VectorXd g, b, r, c;
    t->gain_bias(max_rates, intercepts, g, b);
    t->max_rates_intercepts(g, b, r, c);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(t->rate(g[i] + b[i]), max_rates[i], 1e-9) << t->name();
      EXPECT_NEAR(t->rate(g[i] * intercepts[i] + b[i]), t->rate(0.0), 1e-9) << t->name();
      EXPECT_NEAR(r[i], max_rates[i], 1e-9);
      EXPECT_NEAR(c[i], intercepts[i], 1e-12);
    }
  }
}

TEST(SaturatingRates, RefusesWhatNengoRefuses) {
  EXPECT_THROW(Sigmoid(0.0), ValidationError);
  EXPECT_THROW(make_neuron_type("tanh", {{"tau_ref", -1}}), ValidationError);
  Eigen::VectorXd g, b;
  // A max rate at or above 1 / tau_ref cannot be reached.
  EXPECT_THROW(Tanh(0.0025).gain_bias(Eigen::Vector2d(100, 400), Eigen::Vector2d(0, 0), g, b),
               ValidationError);
}

}  // namespace
}  // namespace nefsim
