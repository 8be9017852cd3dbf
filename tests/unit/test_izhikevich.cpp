// Izhikevich against Nengo 4.0.0's own numbers (izhikevich_nengo.py prints them): the step from
// given voltages and recoveries, and the numerical tuning (rates, gain_bias,
// max_rates_intercepts), for Nengo's defaults and a chattering parameter set.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "nefsim/core/izhikevich.hpp"
#include "neuron_test_support.hpp"

namespace nefsim {
namespace {

using neuron_test::step;
using neuron_test::validation_error;

struct NengoFigures {
  Izhikevich type;
  std::vector<std::string> spikes;
  std::vector<double> voltage, recovery, rates, gain, bias, max_rates, intercepts;
};

const std::vector<double> kV0{0.3, -70.0, -65.0, 10.0, 0.9};
const std::vector<double> kU0{0.0, -14.0, 2.0, 0.0, -3.0};
const std::vector<double> kJ{-50.0, 5.0, 10.0, 25.0, 3.0};
const std::vector<double> kRatesJ{-40.0, 0.0, 3.7, 5.0, 12.5, 40.0};

const std::vector<NengoFigures>& nengo_figures() {
  // Each spike train is one string split over lines, not a list missing its commas.
  // NOLINTBEGIN(bugprone-suspicious-missing-comma)
  static const std::vector<NengoFigures> figures{
      {Izhikevich(),
       {"1000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "000000000000000000000000000000000000",
        "0000000010000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000001000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000100000000000000000000000000000000000000000000000000000000000000000000"
        "000000000000000000000000000010000000",
        "0000000000000000000000000000000000000000000000000001000000000000000000000000000000000000"
        "0000000000100000000000000000000000000000000000000000000001000000000000000000000000000000"
        "0000000000000000100000000000000000000000000000000000000000000001000000000000000000000000"
        "000000000000000000000010000000000000",
        "1000000001000000000000000000010000000000000000000100000000000000000001000000000000000000"
        "0100000000000000000001000000000000000000010000000000000000000100000000000000000001000000"
        "0000000000000100000000000000000001000000000000000000010000000000000000000100000000000000"
        "000001000000000000000000010000000000",
        "1000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "000000000000000000000000000000000000"},
       {-77.6360780264423, -75.3161639080315, -71.81511259774297, -65.48355709101817,
        -65.0015316750573},
       {-17.414370600019584, -4.880870232368893, -3.082618276113972, 7.922922460975604,
        -12.99976180165252},
       {0.0, 0.0, 0.0, 9.0, 25.0, 85.0},
       {45.00000000000002, 123.66666666666667, 373.12500000000006},
       {26.1, -8.766666666666652, -220.27500000000003},
       {24.0, 0.0},
       {0.15999999999999992, -1.0}},
      {Izhikevich(0.03, 0.2, -50.0, 2.0),
       {"1000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "000000000000000000000000000000000000",
        "0000000010001000100000100000000000000000000000000000000000000000000000000000000000000000"
        "0000100010000100000000001000000000000000000000000000000000000000000000000000000000000000"
        "0000001000100001000000001000000000000000000000000000000000000000000000000000000000000000"
        "000000010001000010000000010000000000",
        "0000000000000000000000000000000000000100010001000010000010000000100000000010000000010000"
        "0001000000000000000000000000000000000000010001000100001000001000000010000000010000000100"
        "0000000001000001000000001000000000100000001000000000001000000100000000000000000000000000"
        "000000000010001000100001000001000000",
        "1001001001001001001001000100010001000100010001000100010001000100010001000100010001000100"
        "0100010001000100010001000100010001000100010001000100010001000100010001000100010001000100"
        "0100010001000100010001000100010001000100010001000100010001000100010001000100010001000100"
        "010001000100010001000100010001000100",
        "1000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "0000000000000000000000000000000000000000000000000000000000000000000000000000000000000000"
        "000000000000000000000000000000000000"},
       {-97.25488463230417, -73.86127944991779, -36.97985933420148, -35.34250750604445,
        -65.00000018735084},
       {-17.519972858707497, -6.369511553787565, -1.4766694351268113, 9.47030153577075,
        -12.999999976419373},
       {0.0, 0.0, 0.0, 42.0, 143.0, 335.0},
       {6.675444444444444, 20.718095238095238, 71.3409090909091},
       {6.937722222222223, 1.5281904761904777, -39.20454545454545},
       {142.0, 0.0},
       {0.15999999999999992, -1.0}},
  };
  // NOLINTEND(bugprone-suspicious-missing-comma)
  return figures;
}

TEST(Izhikevich, StepIsNengos) {
  for (const NengoFigures& f : nengo_figures()) {
    SCOPED_TRACE(f.type.describe());
    Rng rng(1);
    auto g = f.type.make_group(kV0.size(), 0.001, rng, {{"voltage", kV0}, {"recovery", kU0}});
    std::vector<std::string> spikes(kV0.size());
    for (int s = 0; s < 300; ++s) {
      const auto out = step(*g, kJ);
      std::vector<char> fired(kV0.size(), '0');
      for (std::size_t k = 0; k < out.active.size(); ++k) {
        fired[out.active[k]] = '1';
        ASSERT_EQ(out.value[k], 1 / 0.001);
      }
      for (std::size_t i = 0; i < kV0.size(); ++i) spikes[i] += fired[i];
    }
    EXPECT_EQ(spikes, f.spikes);
    for (std::size_t i = 0; i < kV0.size(); ++i) EXPECT_EQ(g->voltage()[i], f.voltage[i]) << i;
  }
}

// The recovery is not exposed by the group, so it is checked through its effect: from Nengo's
// final state, 50 more steps of our group and of one started there agree.
TEST(Izhikevich, RecoveryIsNengos) {
  for (const NengoFigures& f : nengo_figures()) {
    Rng a(1), b(1);
    auto ran = f.type.make_group(kV0.size(), 0.001, a, {{"voltage", kV0}, {"recovery", kU0}});
    for (int s = 0; s < 300; ++s) step(*ran, kJ);
    auto restarted =
        f.type.make_group(kV0.size(), 0.001, b, {{"voltage", f.voltage}, {"recovery", f.recovery}});
    for (int s = 0; s < 200; ++s) {
      ASSERT_EQ(step(*ran, kJ).active, step(*restarted, kJ).active) << s;
      for (std::size_t i = 0; i < kV0.size(); ++i)
        ASSERT_EQ(ran->voltage()[i], restarted->voltage()[i]) << s;
    }
  }
}

TEST(Izhikevich, TuningIsNengos) {
  for (const NengoFigures& f : nengo_figures()) {
    SCOPED_TRACE(f.type.describe());
    for (std::size_t k = 0; k < kRatesJ.size(); ++k) EXPECT_EQ(f.type.rate(kRatesJ[k]), f.rates[k]);
    Eigen::VectorXd gain, bias, max_rates, intercepts;
    f.type.gain_bias(Eigen::Vector3d(150, 250, 330), Eigen::Vector3d(-0.5, 0.1, 0.6), gain, bias);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(gain[i], f.gain[static_cast<std::size_t>(i)]) << i;
      EXPECT_EQ(bias[i], f.bias[static_cast<std::size_t>(i)]) << i;
    }
    f.type.max_rates_intercepts(Eigen::Vector2d(10, 4), Eigen::Vector2d(2, -1), max_rates,
                                intercepts);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(max_rates[i], f.max_rates[static_cast<std::size_t>(i)]) << i;
      EXPECT_EQ(intercepts[i], f.intercepts[static_cast<std::size_t>(i)]) << i;
    }
  }
}

TEST(Izhikevich, ThresholdCurrent) {
  const Izhikevich t;
  const double j = t.threshold_current();
  EXPECT_EQ(t.rate(j), 0.0);
  EXPECT_GT(t.rate(std::nextafter(j, 1e9)), 0.0);
  EXPECT_GT(j, 3.7);  // kRatesJ: silent at 3.7, firing at 5
  EXPECT_LT(j, 5.0);
}

TEST(Izhikevich, DefaultStateAndParams) {
  Rng a(4), b(4);
  auto g = make_neuron_type("izhikevich", {{"coupling", 0.25}})->make_group(3, 0.001, a);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(g->voltage()[i], b.uniform());  // U(0, 1), as Nengo's
  EXPECT_EQ(make_neuron_type("izhikevich")->describe(),
            "izhikevich(coupling=0.2, reset_recovery=8, reset_voltage=-65, tau_recovery=0.02)");
  EXPECT_EQ(Izhikevich().state_names(), (std::vector<std::string>{"voltage", "recovery"}));
  EXPECT_EQ(validation_error([] { Izhikevich(0.0); }).attr(), "tau_recovery");
  EXPECT_EQ(validation_error([] { Izhikevich(0.02, -1); }).attr(), "coupling");
  Eigen::VectorXd gain, bias;
  // Above what any current up to 10 * 2^9 gives.
  EXPECT_EQ(validation_error([] {
              Eigen::VectorXd g, c;
              Izhikevich().gain_bias(Eigen::Vector2d(100, 1e6), Eigen::Vector2d(0, 0), g, c);
            }).attr(),
            "max_rates");
  std::vector<std::uint32_t> active(3);
  std::vector<double> value(3), J(3, 12.0);
  const long before = test::allocations();
  for (int s = 0; s < 100; ++s) g->step(J.data(), active.data(), value.data());
  EXPECT_EQ(test::allocations(), before);
}

}  // namespace
}  // namespace nefsim
