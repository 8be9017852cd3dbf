// The rate-to-spike types (Nengo's RegularSpiking, StochasticSpiking, PoissonSpiking) against
// Nengo 4.0.0's own step sequence (rates_to_spikes_nengo.py prints it), their delegation to the
// base, and their statistics.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "nefsim/core/adaptive_lif.hpp"
#include "nefsim/core/rates_to_spikes.hpp"
#include "nefsim/core/saturating_rates.hpp"
#include "neuron_test_support.hpp"

namespace nefsim {
namespace {

using neuron_test::step;
using neuron_test::validation_error;

NeuronTypePtr wrap(const std::string& name, NeuronTypePtr base, double amplitude = 1.0) {
  return make_neuron_type(name, {{"amplitude", amplitude}}, std::move(base));
}

// nengo.RegularSpiking(nengo.Tanh(tau_ref=0.0025), amplitude=0.5) from the voltages V0, 200
// steps of 1 ms: each step's spike count per neuron ('-' a negative spike: a Tanh's rate is
// negative below J = 0 and floor rounds toward -inf), and the final voltages.
TEST(RatesToSpikes, RegularTanhIsNengos) {
  const double dt = 0.001, amplitude = 0.5;
  const std::vector<double> v0{0.1, 0.5, 0.9, 0.0, 0.75};
  // Each neuron's counts are one string split over lines, not a list missing its commas.
  // NOLINTBEGIN(bugprone-suspicious-missing-comma)
  const std::vector<std::string> nengo_counts{
      "-00-0-00-00-00-0-00-00-00-0-00-00-00-0-00-00-00-0-00-00-00-00-0-00-00-00-0-00-00-00-0-00-00-"
      "00-0-00-00-00-0-00-00-00-00-0-00-00-00-0-00-00-00-0-00-00-00-0-00-00-00-0-00-00-00-00-0-00-"
      "00-"
      "00-0-00-00-00-",
      "000000-00000000000-000000000000-000000000000-00000000000-000000000000-000000000000-"
      "00000000000-000000000000-000000000000-00000000000-000000000000-000000000000-00000000000-"
      "000000000000-000000000000-000",
      "1000000001000000001000000010000000010000000100000000100000001000000001000000001000000010000"
      "0000100000001000000001000000001000000010000000010000000100000000100000001000000001000000001"
      "000000010000000010",
      "0010010100101001001010010100100101001010010010100101001001010010100100101001010010100100101"
      "0010100100101001010010010100101001001010010100100101001010010010100101001010010010100101001"
      "001010010100100101",
      "0000100000010001000100100010010010100100100100101001001001001010010010010010001001000100000"
      "1000000000000000-00000-000-00-000-00-00-00-00-0-00-00-00-00-0-00-00-00-00-0-00-00-000-00-"
      "000-"
      "000-000000-00000"};
  // NOLINTEND(bugprone-suspicious-missing-comma)
  const std::vector<double> nengo_voltage{0.688139708410675, 0.7099743820076796,
                                          0.20500899612726858, 0.1222064060653576,
                                          0.750000000000001};
  const auto type = wrap("regular_spiking", std::make_shared<Tanh>(0.0025), amplitude);
  EXPECT_EQ(type->describe(), "regular_spiking(tanh(tau_ref=0.0025), amplitude=0.5)");
  EXPECT_TRUE(type->spiking());
  EXPECT_TRUE(type->multiple_spikes_per_step());
  Rng rng(1);
  auto g = type->make_group(v0.size(), dt, rng, {{"voltage", v0}});
  std::vector<std::string> counts(v0.size());
  for (int k = 1; k <= 200; ++k) {
    const std::vector<double> J{-1.5, -0.2, 0.3, 2.0, 1.5 * std::sin(2 * M_PI * 5 * k * dt)};
    std::vector<double> dense(v0.size(), 0.0);
    const auto out = step(*g, J);
    for (std::size_t f = 0; f < out.active.size(); ++f) dense[out.active[f]] = out.value[f];
    for (std::size_t i = 0; i < v0.size(); ++i) {
      const double n = dense[i] * dt / amplitude;
      ASSERT_EQ(n, std::round(n)) << "step " << k;  // whole spikes of amplitude / dt
      counts[i] += n < 0 ? '-' : static_cast<char>('0' + static_cast<int>(n));
    }
  }
  EXPECT_EQ(counts, nengo_counts);
  // To rounding: numpy's tanh (its own vector code) and the C library's differ in the last bit
  // at some currents (tanh(-1.5)), as do their sines.
  for (std::size_t i = 0; i < v0.size(); ++i)
    EXPECT_NEAR(g->voltage()[i], nengo_voltage[i], 1e-12) << i;
}

// Without a given voltage, it starts ~ U(0, 1) from the group's rng, as SpikingRectifiedLinear.
TEST(RatesToSpikes, DefaultVoltageIsUniform) {
  Rng a(9), b(9);
  auto g = wrap("regular_spiking", make_neuron_type("lif_rate"))->make_group(4, 0.001, a);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(g->voltage()[i], b.uniform());
}

// The tuning is the base's: gain_bias, rates, threshold and max_rates_intercepts (with the
// base's amplitude, not the wrapper's, as in Nengo).
TEST(RatesToSpikes, TuningIsTheBases) {
  const NeuronTypePtr base = make_neuron_type("lif_rate", {{"amplitude", 2.0}});
  for (const char* name : {"regular_spiking", "stochastic_spiking", "poisson_spiking"}) {
    const auto t = wrap(name, base, 0.25);
    EXPECT_EQ(t->name(), name);
    EXPECT_EQ(t->amplitude(), 0.25);
    EXPECT_EQ(t->base(), base.get());
    EXPECT_EQ(t->threshold_current(), 1.0);
    const Eigen::Vector2d max_rates(150, 300), intercepts(-0.3, 0.4);
    Eigen::VectorXd g1, b1, g2, b2, r1, c1, r2, c2;
    t->gain_bias(max_rates, intercepts, g1, b1);
    base->gain_bias(max_rates, intercepts, g2, b2);
    EXPECT_EQ(g1, g2);
    EXPECT_EQ(b1, b2);
    t->max_rates_intercepts(g1, b1, r1, c1);
    base->max_rates_intercepts(g1, b1, r2, c2);
    EXPECT_EQ(r1, r2);
    EXPECT_EQ(c1, c2);
    for (const double J : {0.5, 1.2, 4.0}) EXPECT_EQ(t->rate(J), base->rate(J));
  }
}

// The base runs with its own state: with an AdaptiveLIFRate base, the spikes are Nengo's
// RegularSpiking.step (transcribed here) of the rates an AdaptiveLIFRate group of its own gives,
// from a given adaptation; the adaptation is an initial-state variable of the wrapper.
TEST(RatesToSpikes, BaseKeepsItsState) {
  const NeuronTypePtr base = make_neuron_type("adaptive_lif_rate", {{"inc_n", 0.05}});
  const auto t = wrap("regular_spiking", base);
  EXPECT_EQ(t->state_names(), (std::vector<std::string>{"voltage", "adaptation"}));
  EXPECT_EQ(wrap("poisson_spiking", base)->state_names(), std::vector<std::string>{"adaptation"});
  const double dt = 0.001;
  Rng rng(2), base_rng(2);
  auto g = t->make_group(2, dt, rng, {{"voltage", {0.0, 0.5}}, {"adaptation", {0.0, 1.0}}});
  auto rates = base->make_group(2, dt, base_rng, {{"adaptation", {0.0, 1.0}}});
  std::vector<double> v{0.0, 0.5};
  const std::vector<double> J{3.0, 4.0};
  double first = 0, last = 0;
  for (int s = 0; s < 3000; ++s) {
    std::vector<double> r(2, 0.0), spikes(2, 0.0);
    const auto base_out = step(*rates, J);
    for (std::size_t f = 0; f < base_out.active.size(); ++f)
      r[base_out.active[f]] = base_out.value[f];
    const auto out = step(*g, J);
    for (std::size_t f = 0; f < out.active.size(); ++f) spikes[out.active[f]] = out.value[f] * dt;
    for (std::size_t i = 0; i < 2; ++i) {
      v[i] += dt * r[i];
      const double n = std::floor(v[i]);
      v[i] -= n;
      ASSERT_EQ(spikes[i], n) << "step " << s << ", neuron " << i;
    }
    (s == 0 ? first : last) = r[0];
  }
  EXPECT_LT(last, 0.6 * first);  // it adapted
}

// The stochastic and Poisson counts have Nengo's statistics: the mean count per step is
// dt * rate (negative for a negative rate), stochastic rounding takes only the two whole
// numbers around it, and the Poisson variance equals the mean, both below and above the
// mean of 10 where the method changes.
TEST(RatesToSpikes, StochasticAndPoissonStatistics) {
  const double dt = 0.001;
  // rectified_linear's rate is J: means 0.3, 2.7, 25 spikes per step; a tanh's negative one.
  const std::vector<double> J{300.0, 2700.0, 25000.0};
  for (const char* name : {"stochastic_spiking", "poisson_spiking"}) {
    SCOPED_TRACE(name);
    Rng rng(5);
    auto g = wrap(name, make_neuron_type("rectified_linear"))->make_group(J.size(), dt, rng);
    std::vector<double> sum(J.size(), 0.0), sum2(J.size(), 0.0);
    const int steps = 40000;
    for (int s = 0; s < steps; ++s) {
      std::vector<double> dense(J.size(), 0.0);
      const auto out = step(*g, J);
      for (std::size_t f = 0; f < out.active.size(); ++f) dense[out.active[f]] = out.value[f] * dt;
      for (std::size_t i = 0; i < J.size(); ++i) {
        const double n = dense[i];
        ASSERT_EQ(n, std::floor(n));
        if (std::string(name) == "stochastic_spiking") {
          const double mean = J[i] * dt;
          ASSERT_TRUE(n == std::floor(mean) || n == std::floor(mean) + 1) << n;
        }
        sum[i] += n;
        sum2[i] += n * n;
      }
    }
    for (std::size_t i = 0; i < J.size(); ++i) {
      const double mean = J[i] * dt, m = sum[i] / steps, var = sum2[i] / steps - m * m;
      EXPECT_NEAR(m, mean, 4 * std::sqrt(mean / steps)) << i;
      if (std::string(name) == "poisson_spiking") {
        EXPECT_NEAR(var, mean, 0.05 * mean) << i;
      }
    }
  }
  Rng rng(6);
  auto g = wrap("stochastic_spiking", std::make_shared<Tanh>(0.0025))->make_group(1, dt, rng);
  double total = 0;
  for (int s = 0; s < 20000; ++s)
    for (const double v : step(*g, {-1.0}).value) total += v * dt;
  EXPECT_NEAR(total / 20000, -std::tanh(1.0) / 0.0025 * dt, 0.02);
}

TEST(RatesToSpikes, StepAllocatesNothing) {
  for (const char* name : {"regular_spiking", "stochastic_spiking", "poisson_spiking"}) {
    Rng rng(3);
    auto g = wrap(name, make_neuron_type("adaptive_lif_rate"))->make_group(50, 0.001, rng);
    const std::vector<double> J(50, 30.0);
    std::vector<std::uint32_t> active(50);
    std::vector<double> value(50);
    const long before = test::allocations();
    for (int s = 0; s < 100; ++s) g->step(J.data(), active.data(), value.data());
    EXPECT_EQ(test::allocations(), before) << name;
  }
}

TEST(RatesToSpikes, RefusesABadBase) {
  auto e = validation_error([] { make_neuron_type("regular_spiking"); });
  EXPECT_EQ(e.object(), "regular_spiking");
  EXPECT_EQ(e.attr(), "base");
  EXPECT_EQ(e.message(), "needs a base rate type, e.g. {type: regular_spiking, base: lif_rate}");
  e = validation_error([] { wrap("poisson_spiking", make_neuron_type("lif")); });
  EXPECT_EQ(e.object(), "poisson_spiking");
  EXPECT_EQ(e.attr(), "base");
  EXPECT_NE(e.message().find("'lif' is a spiking type"), std::string::npos) << e.message();
  e = validation_error([] { make_neuron_type("tanh", {}, make_neuron_type("lif_rate")); });
  EXPECT_EQ(e.object(), "tanh");
  EXPECT_EQ(e.attr(), "base");
  e = validation_error([] { wrap("regular_spiking", make_neuron_type("tanh"), 0.0); });
  EXPECT_EQ(e.attr(), "amplitude");
  e = validation_error([] {
    make_neuron_type("regular_spiking", {{"tau_ref", 1}}, make_neuron_type("tanh"));
  });
  EXPECT_EQ(e.attr(), "tau_ref");  // the base's parameters are the base's
  EXPECT_EQ(neuron_type_defaults("stochastic_spiking"),
            (std::map<std::string, double>{{"amplitude", 1.0}}));
  EXPECT_TRUE(neuron_type_takes_base("poisson_spiking"));
  EXPECT_FALSE(neuron_type_takes_base("tanh"));
}

}  // namespace
}  // namespace nefsim
