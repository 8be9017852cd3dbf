// Neuron types: rate curves against their closed forms, gain/bias against their definition,
// the spiking LIF against a direct transcription of Nengo's LIF.step and against the analytic
// rate, and the registry's errors.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "lif_kernels.hpp"  // core's private header: the kernels behind the LIF step
#include "nefsim/core/adaptive_lif.hpp"
#include "nefsim/core/distributions.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/neuron_types.hpp"
#include "neuron_test_support.hpp"

using namespace nefsim;
using namespace nefsim::neuron_test;

namespace {

// 1 / (tau_ref + tau_rc log(1 + 1/(J - 1))), written with log rather than log1p.
double lif_rate_closed_form(double J, double tau_rc, double tau_ref) {
  return J > 1 ? 1.0 / (tau_ref + tau_rc * std::log(1.0 + 1.0 / (J - 1.0))) : 0.0;
}

// Spikes of one neuron per current in J over `seconds`.
std::vector<double> spike_counts(const NeuronType& type, const std::vector<double>& J, double dt,
                                 double seconds) {
  Rng rng(1);
  auto g = type.make_group(J.size(), dt, rng);
  std::vector<std::uint32_t> active(J.size());
  std::vector<double> value(J.size()), counts(J.size(), 0.0);
  const long steps = std::lround(seconds / dt);
  for (long s = 0; s < steps; ++s) {
    const std::size_t k = g->step(J.data(), active.data(), value.data());
    for (std::size_t f = 0; f < k; ++f) counts[active[f]] += value[f] * dt;  // spikes x amplitude
  }
  return counts;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(Lif, RateMatchesClosedForm) {
  const Lif lif(0.02, 0.002);
  for (const double J : {-3.0, 0.0, 1.0, 1.0 + 1e-9, 1.01, 1.5, 2.0, 5.0, 100.0, 1e6}) {
    const double expected = lif_rate_closed_form(J, 0.02, 0.002);
    if (expected == 0) {
      EXPECT_EQ(lif.rate(J), 0.0) << J;
    } else {
      EXPECT_NEAR(lif.rate(J), expected, 1e-9 * expected) << J;
    }
  }
  EXPECT_NEAR(Lif(0.05, 0.001, 0, 2.5).rate(3.0), 2.5 * lif_rate_closed_form(3.0, 0.05, 0.001),
              1e-9);

  const std::vector<double> J = {0.5, 1.2, 2, 7, -1};
  std::vector<double> out(J.size());
  lif.rates(J.data(), out.data(), J.size());
  for (std::size_t i = 0; i < J.size(); ++i) EXPECT_EQ(out[i], lif.rate(J[i]));
}

TEST(LifRate, RateAndGroupOutput) {
  const LifRate type(0.03, 0.004, 1.5);
  const Lif lif(0.03, 0.004, 0, 1.5);
  const std::vector<double> J = {0.2, 1.0, 1.3, 4.0, 0.9, 20.0};
  for (const double j : J) EXPECT_EQ(type.rate(j), lif.rate(j));
  EXPECT_FALSE(type.spiking());
  Rng rng(3);
  auto g = type.make_group(J.size(), 0.001, rng);
  EXPECT_EQ(g->voltage(), nullptr);
  const Outputs out = step(*g, J);
  EXPECT_EQ(out.active, (std::vector<std::uint32_t>{2, 3, 5}));
  for (std::size_t f = 0; f < out.active.size(); ++f)
    EXPECT_EQ(out.value[f], lif.rate(J[out.active[f]]));
}

TEST(GainBias, PlacesInterceptAndMaxRate) {
  Rng rng(4);
  const int n = 200;
  const Eigen::VectorXd max_rates = Uniform(200, 400).sample(n, 1, rng).col(0);
  const Eigen::VectorXd intercepts = Uniform(-1, 0.95).sample(n, 1, rng).col(0);
  const std::vector<NeuronTypePtr> types = {std::make_shared<Lif>(), std::make_shared<LifRate>(),
                                            std::make_shared<RectifiedLinear>(),
                                            std::make_shared<SpikingRectifiedLinear>()};
  for (const auto& type : types) {
    Eigen::VectorXd gain, bias;
    type->gain_bias(max_rates, intercepts, gain, bias);
    ASSERT_EQ(gain.size(), n);
    ASSERT_EQ(bias.size(), n);
    const bool relu = type->name().find("rectified") != std::string::npos;
    for (int i = 0; i < n; ++i) {
      const double c = intercepts[i];
      // At the intercept J is the threshold (1 for LIF, 0 for ReLU) up to rounding.
      EXPECT_NEAR(gain[i] * c + bias[i], relu ? 0.0 : 1.0, 8e-16 * (1 + std::abs(bias[i])));
      EXPECT_EQ(type->rate(gain[i] * (c - 1e-9) + bias[i]), 0.0) << type->name() << " " << i;
      EXPECT_GT(type->rate(gain[i] * (c + 1e-6) + bias[i]), 0.0) << type->name() << " " << i;
      EXPECT_NEAR(type->rate(gain[i] + bias[i]), max_rates[i], 1e-9 * max_rates[i]) << type->name();
    }
  }
}

TEST(GainBias, Errors) {
  const Lif lif;  // 1/tau_ref = 500 Hz
  Eigen::VectorXd gain, bias;
  auto e = validation_error(
      [&] { lif.gain_bias(Eigen::Vector3d(100, 600, 100), Eigen::Vector3d(0, 0, 0), gain, bias); });
  EXPECT_EQ(e.object(), "neuron");
  EXPECT_EQ(e.attr(), "max_rates");
  EXPECT_TRUE(contains(e.message(), "neuron 1: max rate 600 Hz exceeds 1/tau_ref = 500 Hz"))
      << e.what();

  e = validation_error(
      [&] { lif.gain_bias(Eigen::Vector2d(100, 100), Eigen::Vector2d(0.5, 1.0), gain, bias); });
  EXPECT_EQ(e.attr(), "intercepts");
  EXPECT_TRUE(contains(e.message(), "neuron 1: intercept 1")) << e.what();

  e = validation_error(
      [&] { lif.gain_bias(Eigen::Vector2d(0, 100), Eigen::Vector2d(0, 0), gain, bias); });
  EXPECT_EQ(e.attr(), "max_rates");
  EXPECT_TRUE(contains(e.message(), "neuron 0:")) << e.what();

  e = validation_error(
      [&] { lif.gain_bias(Eigen::Vector2d(500, 100), Eigen::Vector2d(0, 0), gain, bias); });
  EXPECT_TRUE(contains(e.message(), "neuron 0:")) << e.what();  // exactly 1/tau_ref: infinite gain

  EXPECT_THROW(
      RectifiedLinear().gain_bias(Eigen::Vector2d(100, -5), Eigen::Vector2d(0, 0), gain, bias),
      ValidationError);
  EXPECT_THROW(lif.gain_bias(Eigen::Vector2d(100, 100), Eigen::Vector3d(0, 0, 0), gain, bias),
               ValidationError);

  // Without a refractory period any rate is reachable.
  Lif(0.02, 0.0).gain_bias(Eigen::Vector2d(5000, 1e5), Eigen::Vector2d(0, 0.5), gain, bias);
  EXPECT_NEAR(Lif(0.02, 0.0).rate(gain[1] + bias[1]), 1e5, 1e-9 * 1e5);
}

// Every kernel this CPU runs (AVX-512, AVX2, portable), stepped as a group against the
// transcription of Nengo's formula:
// - with the kernel's own log1p and expm1, the same spikes and voltages bit for bit at every
//   step (a refractory clock off by a bit would show in a later voltage), which shows that the
//   restructured step is Nengo's formula operation for operation;
// - with the C library's (Nengo's own), the same spikes and voltages within 1e-12.
// The cases: a refractory period that is a whole number of steps, one that is not, none, and a
// negative voltage floor (and none, -inf) with negative currents; 303 neurons leave a tail
// after the last whole vector of 4 and of 8.
TEST(Lif, EveryKernelMatchesNengoStep) {
  struct Case {
    double dt, tau_rc, tau_ref, min_voltage, amplitude;
  };
  const auto& kernels = lif_kernels::available();
  ASSERT_STREQ(kernels.back().name, "portable");
  for (const auto& kernel : kernels) {
    for (const Case c : {Case{0.001, 0.02, 0.002, 0, 1}, Case{0.001, 0.02, 0.0015, 0, 1},
                         Case{0.0005, 0.05, 0.0, 0, 2}, Case{0.001, 0.01, 0.003, -1, 1},
                         Case{0.001, 0.01, 0.003, -std::numeric_limits<double>::infinity(), 1}}) {
      SCOPED_TRACE(std::string(kernel.name) + ", tau_ref " + std::to_string(c.tau_ref));
      const std::size_t n = 303;
      const Lif lif(c.tau_rc, c.tau_ref, c.min_voltage, c.amplitude);
      Rng rng(11), ref_rng(11), input(12);
      auto g = lif_kernels::make_lif_group(lif, n, c.dt, rng, kernel);
      const auto reference = [&](Math math) {
        return ReferenceLif{c.dt,
                            c.tau_rc,
                            c.tau_ref,
                            c.min_voltage,
                            c.amplitude,
                            math,
                            std::vector<double>(n),
                            std::vector<double>(n, 0.0)};
      };
      ReferenceLif same = reference({kernel.log1p, kernel.expm1}), nengo = reference(kLibm);
      for (std::size_t i = 0; i < n; ++i) same.voltage[i] = nengo.voltage[i] = ref_rng.uniform();
      ASSERT_TRUE(std::equal(same.voltage.begin(), same.voltage.end(), g->voltage()));

      const Eigen::MatrixXd base = Uniform(-2, 30).sample(n, 1, input);
      std::vector<double> J(n);
      long total_spikes = 0;
      for (int s = 0; s < 3000; ++s) {
        for (std::size_t i = 0; i < n; ++i)
          J[i] = base(static_cast<Eigen::Index>(i), 0) * (1 + 0.5 * std::sin(0.01 * s + i));
        const Outputs out = step(*g, J);
        const auto expected = same.step(J);
        ASSERT_EQ(out.active, expected) << "step " << s;
        for (const double v : out.value) ASSERT_EQ(v, c.amplitude / c.dt);
        ASSERT_TRUE(std::equal(same.voltage.begin(), same.voltage.end(), g->voltage()))
            << "step " << s;
        ASSERT_EQ(nengo.step(J), expected) << "step " << s;
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_NEAR(nengo.voltage[i], g->voltage()[i], 1e-12) << "step " << s;
        total_spikes += static_cast<long>(expected.size());
      }
      EXPECT_GT(total_spikes, 10000);  // the comparison covered many spikes and refractory exits
    }
  }
}

// The kernel Lif::make_group uses is the fastest this CPU runs.
TEST(Lif, MakeGroupUsesTheFirstKernel) {
  const auto& kernels = lif_kernels::available();
  Rng a(3), b(3);
  auto by_type = Lif().make_group(64, 0.001, a);
  auto by_kernel = lif_kernels::make_lif_group(Lif(), 64, 0.001, b, kernels.front());
  const std::vector<double> J(64, 40.0);
  for (int s = 0; s < 50; ++s) {
    ASSERT_EQ(step(*by_type, J).active, step(*by_kernel, J).active);
    ASSERT_TRUE(std::equal(by_type->voltage(), by_type->voltage() + 64, by_kernel->voltage()));
  }
#if defined(__x86_64__)
  // This machine kind has AVX2 and FMA, so the vector kernels are among those tested above.
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    EXPECT_STRNE(kernels.front().name, "portable");
  }
#endif
}

TEST(Lif, HandSteppedNeuron) {
  // One neuron, J = 30, dt = 1 ms, tau_rc = 20 ms, tau_ref = 2 ms.
  const double dt = 0.001, tau_rc = 0.02, tau_ref = 0.002, J = 30;
  Rng rng(5);
  const double v0 = Rng(5).uniform();
  auto g = Lif(tau_rc, tau_ref).make_group(1, dt, rng);
  const std::vector<double> current{J};
  // Step 1: a whole step, v1 = v0 + (J - v0)(1 - exp(-dt/tau_rc)) = about 1.46 > 1: a spike.
  const double v1 = v0 + (J - v0) * (1 - std::exp(-dt / tau_rc));
  ASSERT_GT(v1, 1.0);
  Outputs out = step(*g, current);
  ASSERT_EQ(out.active, std::vector<std::uint32_t>{0});
  EXPECT_EQ(out.value[0], 1.0 / dt);
  EXPECT_EQ(g->voltage()[0], 0.0);
  // The spike happened s seconds before the end of the step, where J + (1 - J) e^(-s/tau) = v1.
  const double s = -tau_rc * std::log((J - v1) / (J - 1));
  ASSERT_GT(s, 0.0);
  ASSERT_LT(s, dt);
  // Step 2: refractory time tau_ref + dt - s - dt = tau_ref - s > dt, so the voltage stays 0.
  out = step(*g, current);
  EXPECT_TRUE(out.active.empty());
  EXPECT_EQ(g->voltage()[0], 0.0);
  // Step 3: refractory until tau_ref - s - dt into the step, then integrates from 0 for the rest.
  //         That fraction is dt - (tau_ref - s - dt) = s here, as tau_ref = 2 dt.
  const double v3 = J * (1 - std::exp(-s / tau_rc));
  ASSERT_LT(v3, 1.0);  // (for this seed's v0 = 0.288...)
  out = step(*g, current);
  EXPECT_TRUE(out.active.empty());
  EXPECT_NEAR(g->voltage()[0], v3, 1e-12);
}

TEST(Lif, SpikeCountMatchesAnalyticRate) {
  const Lif lif;
  const std::vector<double> J = {1.05, 1.5, 2.0, 3.0, 6.0, 15.0, 50.0};
  for (const double dt : {1e-3, 1e-4}) {
    const double seconds = 10;
    const auto counts = spike_counts(lif, J, dt, seconds);
    for (std::size_t i = 0; i < J.size(); ++i) {
      const double rate = lif.rate(J[i]);
      // Nengo's sub-step spike times make the rate exact up to the partial first interval.
      EXPECT_NEAR(counts[i] / seconds, rate, std::max(0.005 * rate, 0.15))
          << "J " << J[i] << " dt " << dt;
      EXPECT_NEAR(counts[i], rate * seconds, 1.0) << "J " << J[i] << " dt " << dt;
    }
  }
}

TEST(Lif, StepDoesNotAllocate) {
  const std::size_t n = 1000;
  Rng rng(6);
  auto g = Lif().make_group(n, 0.001, rng);
  std::vector<double> J(n), value(n);
  std::vector<std::uint32_t> active(n);
  for (std::size_t i = 0; i < n; ++i) J[i] = 0.5 + 0.02 * static_cast<double>(i);
  const long before = test::allocations();
  std::size_t spikes = 0;
  for (int s = 0; s < 200; ++s) spikes += g->step(J.data(), active.data(), value.data());
  EXPECT_EQ(test::allocations(), before);
  EXPECT_GT(spikes, 0u);
}

TEST(Lif, InitialVoltageUniformAndNotRefractory) {
  Rng rng(7), same(7);
  auto g = Lif().make_group(5, 0.001, rng);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(g->voltage()[i], same.uniform());
  EXPECT_EQ(g->size(), 5u);
  // Not refractory: with J below threshold the first step is a whole step for every neuron.
  const double v0 = g->voltage()[2];
  const std::vector<double> J(5, 0.5);
  step(*g, J);
  // (The whole-step factor is computed with the kernel's own expm1.)
  EXPECT_EQ(g->voltage()[2],
            v0 - (0.5 - v0) * lif_kernels::available().front().expm1(-0.001 / 0.02));
}

TEST(RectifiedLinear, RateAndGroup) {
  const RectifiedLinear relu(2.0);
  EXPECT_EQ(relu.rate(-1), 0.0);
  EXPECT_EQ(relu.rate(0), 0.0);
  EXPECT_EQ(relu.rate(3.5), 7.0);
  EXPECT_FALSE(relu.spiking());
  Rng rng(8);
  auto g = relu.make_group(4, 0.001, rng);
  EXPECT_EQ(g->voltage(), nullptr);
  const Outputs out = step(*g, {-1, 2, 0, 5});
  EXPECT_EQ(out.active, (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(out.value, (std::vector<double>{4, 10}));
}

TEST(SpikingRectifiedLinear, CountMatchesRate) {
  const SpikingRectifiedLinear type(1.0);
  EXPECT_TRUE(type.spiking());
  // Includes more than one spike per step (J dt = 2.5) and no spikes at all (J <= 0).
  const std::vector<double> J = {-5, 0, 3.3, 47.0, 250.0, 2500.0};
  const double seconds = 10;
  const auto counts = spike_counts(type, J, 0.001, seconds);
  for (std::size_t i = 0; i < J.size(); ++i)
    EXPECT_NEAR(counts[i], type.rate(J[i]) * seconds, 1.0 + 1e-9 * J[i] * seconds) << J[i];
  // Amplitude scales each spike's value, not the spike count.
  const auto scaled = spike_counts(SpikingRectifiedLinear(3.0), J, 0.001, seconds);
  for (std::size_t i = 0; i < J.size(); ++i)
    EXPECT_NEAR(scaled[i], 3 * counts[i], 1e-6 * (1 + counts[i]));
}

TEST(SpikingRectifiedLinear, StepFormula) {
  const double dt = 0.001;
  Rng rng(9);
  const double v0 = Rng(9).uniform();
  auto g = SpikingRectifiedLinear(2.0).make_group(1, dt, rng);
  EXPECT_EQ(g->voltage()[0], v0);
  const Outputs out = step(*g, {1800.0});  // v = v0 + 1.8: one or two spikes
  const double v = v0 + 1800.0 * dt, spikes = std::floor(v);
  ASSERT_EQ(out.active.size(), 1u);
  EXPECT_EQ(out.value[0], 2.0 / dt * spikes);
  EXPECT_EQ(g->voltage()[0], v - spikes);
}

TEST(NeuronTypes, ConstructorValidation) {
  auto e = validation_error([] { Lif(-1); });
  EXPECT_EQ(e.object(), "lif");
  EXPECT_EQ(e.attr(), "tau_rc");
  EXPECT_EQ(e.message(), "must be > 0 (got -1)");
  EXPECT_EQ(validation_error([] { Lif(0.02, -0.001); }).attr(), "tau_ref");
  EXPECT_EQ(validation_error([] { Lif(0.02, 0.002, 0.5); }).attr(), "min_voltage");
  EXPECT_EQ(validation_error([] { Lif(0.02, 0.002, std::nan("")); }).attr(), "min_voltage");
  EXPECT_EQ(validation_error([] { Lif(0.02, 0.002, 0, 0); }).attr(), "amplitude");
  EXPECT_EQ(validation_error([] { Lif(NAN); }).attr(), "tau_rc");
  EXPECT_EQ(validation_error([] { Lif(0.02, INFINITY); }).attr(), "tau_ref");
  e = validation_error([] { LifRate(0); });
  EXPECT_EQ(e.object(), "lif_rate");
  EXPECT_EQ(e.attr(), "tau_rc");
  EXPECT_EQ(validation_error([] { RectifiedLinear(-2); }).object(), "rectified_linear");
  EXPECT_EQ(validation_error([] { SpikingRectifiedLinear(0); }).object(),
            "spiking_rectified_linear");
  Rng rng(1);
  EXPECT_THROW(Lif().make_group(3, 0.0, rng), ValidationError);
}

// Every registered type reports the amplitude it was made with: the simulators count spikes,
// and the inverse of gain_bias scales max rates, by amplitude(), not by a parameter's name.
TEST(NeuronTypes, EveryTypeReportsItsAmplitude) {
  for (const std::string& name : neuron_type_names()) {
    // A wrapper's amplitude is its own, whatever its base's.
    const NeuronTypePtr base =
        neuron_type_takes_base(name) ? make_neuron_type("lif_rate", {{"amplitude", 3.0}}) : nullptr;
    EXPECT_EQ(make_neuron_type(name, {}, base)->amplitude(), 1.0) << name;
    if (neuron_type_defaults(name).count("amplitude")) {
      EXPECT_EQ(make_neuron_type(name, {{"amplitude", 2.5}}, base)->amplitude(), 2.5) << name;
    }
  }
}

TEST(NeuronTypes, RegistryAndDescribe) {
  EXPECT_EQ(neuron_type_names(),
            (std::vector<std::string>{"lif", "lif_rate", "rectified_linear",
                                      "spiking_rectified_linear", "membrane_lif", "adaptive_lif",
                                      "adaptive_lif_rate", "sigmoid", "tanh", "izhikevich",
                                      "regular_spiking", "stochastic_spiking", "poisson_spiking"}));
  const auto lif = make_neuron_type("lif", {{"tau_rc", 0.05}});
  ASSERT_NE(dynamic_cast<const Lif*>(lif.get()), nullptr);
  EXPECT_EQ(lif->params().at("tau_rc"), 0.05);
  EXPECT_EQ(lif->params().at("tau_ref"), 0.002);
  EXPECT_EQ(make_neuron_type("lif")->describe(),
            "lif(amplitude=1, min_voltage=0, tau_rc=0.02, tau_ref=0.002)");
  EXPECT_EQ(make_neuron_type("lif_rate", {{"amplitude", 0.5}})->describe(),
            "lif_rate(amplitude=0.5, tau_rc=0.02, tau_ref=0.002)");
  EXPECT_EQ(make_neuron_type("rectified_linear")->describe(), "rectified_linear(amplitude=1)");
  EXPECT_EQ(make_neuron_type("spiking_rectified_linear")->name(), "spiking_rectified_linear");

  auto e = validation_error([] { make_neuron_type("hodgkin_huxley"); });
  EXPECT_EQ(e.object(), "neuron");
  EXPECT_EQ(e.attr(), "type");
  EXPECT_EQ(e.message(),
            "unknown neuron type 'hodgkin_huxley'; known: lif, lif_rate, rectified_linear, "
            "spiking_rectified_linear, membrane_lif, adaptive_lif, adaptive_lif_rate, sigmoid, "
            "tanh, izhikevich, regular_spiking, stochastic_spiking, poisson_spiking");
  e = validation_error([] { make_neuron_type("lif", {{"tau", 0.1}}); });
  EXPECT_EQ(e.attr(), "tau");
  EXPECT_TRUE(contains(e.message(), "amplitude, min_voltage, tau_rc, tau_ref")) << e.what();
  EXPECT_EQ(validation_error([] { make_neuron_type("lif", {{"tau_rc", -1}}); }).attr(), "tau_rc");
}

// Nengo's LIF from a given state (lif_initial_state_nengo.py prints these figures with Nengo
// 4.0.0): the voltages and refractory times that nengo.LIF(initial_state={"refractory_time":
// Uniform(-0.001, 0.004)}).make_state(8, rng=RandomState(7)) draws, some refractory into the
// first step (the kernels' partial list at the start), stepped at constant currents. Every
// kernel spikes at Nengo's steps; the portable one (the C library's log1p and expm1, as numpy)
// ends at Nengo's voltages exactly, and each kernel at those of the transcription of Nengo's
// step with its own functions.
TEST(Lif, InitialStateIsNengos) {
  const std::vector<double> v0{0.07630828937395717, 0.7799187922401146, 0.4384092314408935,
                               0.7234651778309412,  0.9779895119966027, 0.5384958704104337,
                               0.5011204636599379,  0.07205113335976154};
  const std::vector<double> rt0{0.00034219490050935576, 0.0014994125041277997,
                                0.0023961499806047027,  0.003018695180521877,
                                0.0009047056657426919,  -0.0006703182654704744,
                                0.00044072799653996765, 0.0035479676385980685};
  const std::vector<double> J{1.5, 3.0, 12.0, 6.0, 0.5, 20.0, 2.2, 40.0};
  const std::vector<std::string> nengo_spikes{
      "000000000000000000001000000000000000000000001000000000000000",
      "001000000000100000000010000000001000000000010000000001000000",
      "001000100100010001000100100010001000100100010001000100100010",
      "000100001000001000001000010000010000100000100000100001000001",
      "000000000000000000000000000000000000000000000000000000000000",
      "100100100100100100100100100100100100100100100100100100100100",
      "000000100000000000000100000000000001000000000000010000000000",
      "000101001010010100101001010010100101001010010100101001010010"};
  const std::vector<double> nengo_voltage{
      0.7208269612604398,  0.6479082252718165, 0.0, 0.0, 0.5237976965128968,
      0.02853998994710451, 0.7745149357364807, 0.0};
  const double dt = 0.001;
  const NeuronState initial{{"voltage", v0}, {"refractory_time", rt0}};
  for (const auto& kernel : lif_kernels::available()) {
    SCOPED_TRACE(kernel.name);
    Rng rng(1);
    auto g = lif_kernels::make_lif_group(Lif(), J.size(), dt, rng, kernel, initial);
    ASSERT_TRUE(std::equal(v0.begin(), v0.end(), g->voltage()));
    ReferenceLif same{dt, 0.02, 0.002, 0.0, 1.0, {kernel.log1p, kernel.expm1}, v0, rt0};
    std::vector<std::string> spikes(J.size());
    for (int s = 0; s < 60; ++s) {
      const Outputs out = step(*g, J);
      ASSERT_EQ(out.active, same.step(J)) << "step " << s;
      for (std::size_t i = 0; i < J.size(); ++i)
        spikes[i] += std::count(out.active.begin(), out.active.end(), i) ? '1' : '0';
    }
    EXPECT_EQ(spikes, nengo_spikes);
    EXPECT_TRUE(std::equal(same.voltage.begin(), same.voltage.end(), g->voltage()));
    for (std::size_t i = 0; i < J.size(); ++i) {
      if (std::string(kernel.name) == "portable") {
        EXPECT_EQ(g->voltage()[i], nengo_voltage[i]);
      } else {
        EXPECT_NEAR(g->voltage()[i], nengo_voltage[i], 1e-12);
      }
    }
  }
  // Through the type, as an ensemble's group is made: the given state, and no draw from rng.
  Rng rng(1);
  auto g = Lif().make_group(J.size(), dt, rng, initial);
  EXPECT_TRUE(std::equal(v0.begin(), v0.end(), g->voltage()));
  EXPECT_EQ(rng.uniform(), Rng(1).uniform());
}

// A given voltage alone: the refractory times stay 0 and the rng is not drawn from; a given
// refractory time alone: the voltages are the default draw, as without any initial state.
TEST(Lif, PartialInitialState) {
  Rng a(4), b(4);
  auto drawn = Lif().make_group(3, 0.001, a);
  auto with_rt = Lif().make_group(3, 0.001, b, {{"refractory_time", {0.0, 0.0, 0.0}}});
  EXPECT_TRUE(std::equal(drawn->voltage(), drawn->voltage() + 3, with_rt->voltage()));
  const std::vector<double> J(3, 5.0);
  for (int s = 0; s < 100; ++s) ASSERT_EQ(step(*drawn, J).active, step(*with_rt, J).active);
}

TEST(NeuronTypes, InitialStateIsChecked) {
  Rng rng(1);
  auto e = validation_error([&] { Lif().make_group(2, 0.001, rng, {{"voltag", {0.1, 0.2}}}); });
  EXPECT_EQ(e.object(), "lif");
  EXPECT_EQ(e.attr(), "initial_state");
  EXPECT_EQ(e.message(), "unknown state variable 'voltag'; lif has voltage, refractory_time");
  e = validation_error([&] { Lif().make_group(3, 0.001, rng, {{"voltage", {0.1, 0.2}}}); });
  EXPECT_EQ(e.message(), "'voltage' has 2 values for 3 neurons");
  e = validation_error([&] {
    Lif().make_group(2, 0.001, rng, {{"refractory_time", {0.1, std::nan("")}}});
  });
  EXPECT_EQ(e.message(), "'refractory_time' of neuron 1 is nan; it must be finite");
  e = validation_error([&] { LifRate().make_group(2, 0.001, rng, {{"voltage", {0.1, 0.2}}}); });
  EXPECT_EQ(e.message(), "unknown state variable 'voltage'; lif_rate has none");
  // Every state variable a type names is one it takes.
  for (const std::string& name : neuron_type_names()) {
    const NeuronTypePtr t = make_neuron_type(
        name, {}, neuron_type_takes_base(name) ? make_neuron_type("adaptive_lif_rate") : nullptr);
    NeuronState initial;
    for (const std::string& s : t->state_names()) initial[s] = {0.25, 0.5};
    EXPECT_NO_THROW(t->make_group(2, 0.001, rng, initial)) << name;
  }
}

// AdaptiveLIF's adaptation, given, is where the first step starts from (Nengo's order: the LIF
// step with J - n, then n decays toward inc_n * output).
TEST(AdaptiveLif, GivenAdaptation) {
  Rng rng(1);
  const double dt = 0.001, tau_n = 0.1, inc_n = 0.05;
  auto g =
      make_neuron_type("adaptive_lif", {{"tau_n", tau_n}, {"inc_n", inc_n}})
          ->make_group(1, dt, rng,
                       {{"voltage", {0.5}}, {"refractory_time", {0.0}}, {"adaptation", {2.0}}});
  const std::vector<double> J{1.5};
  step(*g, J);  // J - n = -0.5: no spike
  EXPECT_DOUBLE_EQ(adaptation(*g)[0], 2.0 + (dt / tau_n) * (0.0 - 2.0));
  EXPECT_DOUBLE_EQ(g->voltage()[0], 0.5 - (-0.5 - 0.5) * std::expm1(-dt / 0.02));
}
