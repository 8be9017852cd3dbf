// AdaptiveLif and AdaptiveLifRate (Nengo's AdaptiveLIF, AdaptiveLIFRate): the step against a
// transcription of Nengo's, written here from nengo/neurons.py and independent of the
// implementation, and against Nengo 4.0.0 itself; the rates, gain/bias and inc_n = 0 against
// LIF's; the registry, a model file on the reference backend, and the Loihi backend's refusal.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "model_runs.hpp"
#include "nefsim/core/adaptive_lif.hpp"
#include "nefsim/core/distributions.hpp"
#include "nefsim/core/errors.hpp"
#include "neuron_test_support.hpp"

using namespace nefsim;
using namespace nefsim::neuron_test;

namespace {

struct Case {
  double dt, tau_n, inc_n, tau_rc, tau_ref, min_voltage, amplitude;
};

// Nengo 4.0.0's AdaptiveLIF.step, line by line over whole arrays:
//   n = adaptation
//   super().step(dt, J - n, output, voltage, refractory_time)   # LIF.step
//   n += (dt / self.tau_n) * (self.inc_n * output - n)
// with LIF.step the transcription of neuron_test_support.hpp and the C library's log1p and
// expm1 (numpy's).
struct NengoAdaptiveLif {
  Case p;
  ReferenceLif lif;
  std::vector<double> adaptation, output;

  NengoAdaptiveLif(const Case& params, const std::vector<double>& v0)
      : p(params),
        lif{p.dt,        p.tau_rc, p.tau_ref, p.min_voltage,
            p.amplitude, kLibm,    v0,        std::vector<double>(v0.size(), 0.0)},
        adaptation(v0.size(), 0.0),  // Choice([0])
        output(v0.size()) {}

  const std::vector<double>& voltage() const { return lif.voltage; }

  std::vector<std::uint32_t> step(const std::vector<double>& J) {
    std::vector<double> j(J.size());
    for (std::size_t i = 0; i < J.size(); ++i) j[i] = J[i] - adaptation[i];
    std::vector<std::uint32_t> spikes = lif.step(j);
    std::fill(output.begin(), output.end(), 0.0);
    for (const std::uint32_t i : spikes) output[i] = p.amplitude / p.dt;
    for (std::size_t i = 0; i < J.size(); ++i)
      adaptation[i] += (p.dt / p.tau_n) * (p.inc_n * output[i] - adaptation[i]);
    return spikes;
  }
};

// Nengo 4.0.0's AdaptiveLIFRate.step: LIFRate.step with J - n, then the same update.
struct NengoAdaptiveLifRate {
  Case p;
  std::vector<double> adaptation, output;

  std::vector<double> step(const std::vector<double>& J) {
    for (std::size_t i = 0; i < J.size(); ++i) {
      const double j = J[i] - adaptation[i] - 1;
      output[i] = j > 0 ? p.amplitude / (p.tau_ref + p.tau_rc * std::log1p(1.0 / j)) : 0.0;
    }
    for (std::size_t i = 0; i < J.size(); ++i)
      adaptation[i] += (p.dt / p.tau_n) * (p.inc_n * output[i] - adaptation[i]);
    return output;
  }
};

AdaptiveLif adaptive_lif(const Case& p) {
  return AdaptiveLif(p.tau_n, p.inc_n, p.tau_rc, p.tau_ref, p.min_voltage, p.amplitude);
}

std::vector<double> initial_voltages(std::uint64_t seed, std::size_t n) {
  Rng rng(seed);
  std::vector<double> v(n);
  for (auto& x : v) x = rng.uniform();
  return v;
}

}  // namespace

// The group against the transcription over 3000 steps: the same spikes at every step and the
// same voltages and adaptation within 1e-12 (the LIF kernel's log1p and expm1 are SLEEF's,
// within 1 ulp of the C library's). Cases: Nengo's defaults; fast strong adaptation with a
// refractory period that is not a whole number of steps; amplitude 2 (the increment is
// inc_n * output, so it scales with the amplitude) with a negative voltage floor and negative
// currents; no refractory period at a half-millisecond step. Currents: constant (the first
// half of the neurons, from below threshold to far above) and varying.
TEST(AdaptiveLif, MatchesNengoStep) {
  for (const Case p :
       {Case{0.001, 1, 0.01, 0.02, 0.002, 0, 1}, Case{0.001, 0.05, 0.3, 0.02, 0.0015, 0, 1},
        Case{0.001, 0.2, 0.05, 0.01, 0.003, -1, 2}, Case{0.0005, 0.5, 0.02, 0.05, 0.0, 0, 1}}) {
    SCOPED_TRACE("tau_n " + std::to_string(p.tau_n) + ", inc_n " + std::to_string(p.inc_n));
    const std::size_t n = 101, constant = n / 2;
    Rng rng(11), input(12);
    auto g = adaptive_lif(p).make_group(n, p.dt, rng);
    NengoAdaptiveLif nengo(p, initial_voltages(11, n));
    ASSERT_TRUE(std::equal(nengo.voltage().begin(), nengo.voltage().end(), g->voltage()));
    const double* n_state = adaptation(*g);
    ASSERT_NE(n_state, nullptr);
    ASSERT_TRUE(std::all_of(n_state, n_state + n, [](double x) { return x == 0.0; }));

    const Eigen::MatrixXd base = Uniform(-2, 30).sample(n, 1, input);
    std::vector<double> J(n);
    long spikes = 0;
    for (int s = 0; s < 3000; ++s) {
      for (std::size_t i = 0; i < n; ++i) {
        const double b = base(static_cast<Eigen::Index>(i), 0);
        J[i] = i < constant ? b : b * (1 + 0.7 * std::sin(0.01 * s + static_cast<double>(i)));
      }
      const Outputs out = step(*g, J);
      const auto expected = nengo.step(J);
      ASSERT_EQ(out.active, expected) << "step " << s;
      for (const double v : out.value) ASSERT_EQ(v, p.amplitude / p.dt);
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_NEAR(g->voltage()[i], nengo.voltage()[i], 1e-12) << "step " << s << " neuron " << i;
        ASSERT_NEAR(n_state[i], nengo.adaptation[i], 1e-12) << "step " << s << " neuron " << i;
      }
      spikes += static_cast<long>(expected.size());
    }
    EXPECT_GT(spikes, 5000);
    // Adaptation took hold: well above zero for the neurons that fire most.
    EXPECT_GT(*std::max_element(n_state, n_state + n), 0.1);
  }
}

// Against Nengo 4.0.0 itself, through its Simulator: the figures below are the output of
// tests/unit/adaptive_lif_nengo.py (4 neurons driven through .neurons with gain 1 and bias 0,
// tau_n 0.1, inc_n 0.05, the rest Nengo's defaults, 1000 steps of 1 ms, initial voltages
// those nefsim's Rng(21) draws, which the script sets as Nengo's initial_state). Nengo's step k
// (from 1) reads the node at t = k dt.
TEST(AdaptiveLif, MatchesNengo) {
  const double dt = 0.001;
  Rng rng(21);
  auto g = AdaptiveLif(0.1, 0.05).make_group(4, dt, rng);
  const std::vector<double> v0{0.03096186157725811, 0.80672273583405907, 0.68168062192447298,
                               0.31989908605576267};
  ASSERT_TRUE(std::equal(v0.begin(), v0.end(), g->voltage()));  // the script's V0
  std::vector<int> spikes(4, 0);
  std::vector<double> n_at_500;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * dt;
    const std::vector<double> J{1.5, 3.0, 12.0, 6.0 + 5.0 * std::sin(2 * M_PI * 3 * t)};
    for (const std::uint32_t i : step(*g, J).active) ++spikes[i];
    if (k == 500) n_at_500.assign(adaptation(*g), adaptation(*g) + 4);
  }
  EXPECT_EQ(spikes, (std::vector<int>{13, 37, 155, 77}));
  const double v[] = {0.6701673793844886, 0.20161077282474377, 0.0, 0.7285310528065185};
  const double n_end[] = {0.6079223444727923, 1.8579857400791895, 7.5680145732335316,
                          2.2023735678836434};
  const double n_mid[] = {0.6587300060622425, 1.9402085184018296, 7.333178724426953,
                          4.937497182880368};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(g->voltage()[i], v[i], 1e-12) << i;
    EXPECT_NEAR(adaptation(*g)[i], n_end[i], 1e-12) << i;
    EXPECT_NEAR(n_at_500[i], n_mid[i], 1e-12) << i;
  }
}

// With inc_n = 0 the adaptation stays 0 and J - 0 is J, so the spikes and voltages are LIF's
// bit for bit (the same kernel, the same initial voltages from the same seed).
TEST(AdaptiveLif, WithoutIncrementIsLif) {
  const std::size_t n = 64;
  Rng a(4), b(4), input(5);
  auto alif = AdaptiveLif(0.3, 0.0, 0.03, 0.001).make_group(n, 0.001, a);
  auto lif = Lif(0.03, 0.001).make_group(n, 0.001, b);
  const Eigen::MatrixXd base = Uniform(0, 20).sample(n, 1, input);
  std::vector<double> J(n);
  long spikes = 0;
  for (int s = 0; s < 2000; ++s) {
    for (std::size_t i = 0; i < n; ++i)
      J[i] = base(static_cast<Eigen::Index>(i), 0) * (1 + std::sin(0.003 * s));
    const Outputs x = step(*alif, J), y = step(*lif, J);
    ASSERT_EQ(x.active, y.active) << "step " << s;
    ASSERT_EQ(x.value, y.value) << "step " << s;
    ASSERT_TRUE(std::equal(alif->voltage(), alif->voltage() + n, lif->voltage())) << "step " << s;
    spikes += static_cast<long>(x.active.size());
  }
  EXPECT_GT(spikes, 1000);
  EXPECT_TRUE(
      std::all_of(adaptation(*alif), adaptation(*alif) + n, [](double x) { return x == 0.0; }));
}

// The steady state under a constant current, as a sanity check of the dynamics: the mean of
// n follows its equation's mean, inc_n * amplitude * rate, and the rate is about LIF's rate at
// J - mean n (n varies little between spikes with tau_n = 0.2 s and rates of 30-350 Hz), and
// at least 5 % below LIF's at J (least at J = 30, near LIF's saturation at 1 / tau_ref, where
// n = 6.9 costs 7 %). Over the last 10 of 20 s, well after the adaptation settled.
TEST(AdaptiveLif, SteadyRateFollowsAdaptation) {
  const double dt = 0.001, inc_n = 0.02, seconds = 10;
  const AdaptiveLif alif(0.2, inc_n);
  const Lif lif;
  const std::vector<double> J{2.0, 4.0, 10.0, 30.0};
  Rng rng(6);
  auto g = alif.make_group(J.size(), dt, rng);
  std::vector<double> count(J.size(), 0.0), n_sum(J.size(), 0.0);
  const long steps = std::lround(seconds / dt);
  for (long s = 0; s < 2 * steps; ++s) {
    const Outputs out = step(*g, J);
    if (s < steps) continue;
    for (const std::uint32_t i : out.active) ++count[i];
    for (std::size_t i = 0; i < J.size(); ++i) n_sum[i] += adaptation(*g)[i];
  }
  for (std::size_t i = 0; i < J.size(); ++i) {
    const double rate = count[i] / seconds, mean_n = n_sum[i] / static_cast<double>(steps);
    SCOPED_TRACE("J " + std::to_string(J[i]) + ": rate " + std::to_string(rate) + " Hz, mean n " +
                 std::to_string(mean_n));
    EXPECT_NEAR(mean_n, inc_n * rate, 0.01 * inc_n * rate);
    EXPECT_NEAR(rate, lif.rate(J[i] - mean_n), 0.03 * rate);
    EXPECT_LT(rate, 0.95 * lif.rate(J[i]));
  }
}

// As in Nengo, the rates and gain/bias are LIF's (AdaptiveLIF inherits LIFRate's), so the
// decoders are solved for the unadapted neuron.
TEST(AdaptiveLif, RatesAndGainBiasAreLifs) {
  const AdaptiveLif alif(0.5, 0.1, 0.03, 0.001, 0, 2);
  const AdaptiveLifRate alif_rate(0.5, 0.1, 0.03, 0.001, 2);
  const Lif lif(0.03, 0.001, 0, 2);
  std::vector<double> J(200), a(200), b(200);
  for (std::size_t i = 0; i < J.size(); ++i) J[i] = -1 + 0.1 * static_cast<double>(i);
  alif.rates(J.data(), a.data(), J.size());
  lif.rates(J.data(), b.data(), J.size());
  EXPECT_EQ(a, b);
  for (const double j : J) {
    EXPECT_EQ(alif.rate(j), lif.rate(j));
    EXPECT_EQ(alif_rate.rate(j), lif.rate(j));
  }
  const Eigen::VectorXd max_rates = Eigen::VectorXd::LinSpaced(20, 50, 400);
  const Eigen::VectorXd intercepts = Eigen::VectorXd::LinSpaced(20, -0.9, 0.9);
  Eigen::VectorXd g0, b0, g1, b1, g2, b2;
  lif.gain_bias(max_rates, intercepts, g0, b0);
  alif.gain_bias(max_rates, intercepts, g1, b1);
  alif_rate.gain_bias(max_rates, intercepts, g2, b2);
  EXPECT_EQ(g0, g1);
  EXPECT_EQ(b0, b1);
  EXPECT_EQ(g0, g2);
  EXPECT_EQ(b0, b2);
  EXPECT_EQ(alif.threshold_current(), 1.0);
  // And an impossible max rate is refused as LIF refuses it.
  EXPECT_EQ(validation_error([&] {
              alif.gain_bias(Eigen::VectorXd::Constant(1, 2000), Eigen::VectorXd::Zero(1), g1, b1);
            }).attr(),
            "max_rates");
}

// Two groups from the same seed give the same bits; the step does not allocate.
TEST(AdaptiveLif, DeterministicAndAllocationFree) {
  const std::size_t n = 500;
  Rng a(8), b(8);
  const AdaptiveLif alif(0.1, 0.05);
  auto x = alif.make_group(n, 0.001, a), y = alif.make_group(n, 0.001, b);
  std::vector<double> J(n), value(n);
  std::vector<std::uint32_t> active(n);
  for (std::size_t i = 0; i < n; ++i) J[i] = 0.5 + 0.05 * static_cast<double>(i);
  for (int s = 0; s < 300; ++s) {
    const Outputs ox = step(*x, J), oy = step(*y, J);
    ASSERT_EQ(ox.active, oy.active);
    ASSERT_TRUE(std::equal(x->voltage(), x->voltage() + n, y->voltage()));
    ASSERT_TRUE(std::equal(adaptation(*x), adaptation(*x) + n, adaptation(*y)));
  }
  const long before = test::allocations();
  std::size_t spikes = 0;
  for (int s = 0; s < 200; ++s) spikes += x->step(J.data(), active.data(), value.data());
  EXPECT_EQ(test::allocations(), before);
  EXPECT_GT(spikes, 0u);
}

// AdaptiveLifRate against its transcription: the same outputs (the rate is LIF's formula with
// the C library's log1p, as numpy's) and adaptation within 1e-12, for constant and varying
// currents.
TEST(AdaptiveLifRate, MatchesNengoStep) {
  const Case p{0.001, 0.1, 0.05, 0.02, 0.002, 0, 1.5};
  const std::size_t n = 40;
  Rng rng(9);
  auto g =
      AdaptiveLifRate(p.tau_n, p.inc_n, p.tau_rc, p.tau_ref, p.amplitude).make_group(n, p.dt, rng);
  EXPECT_EQ(g->voltage(), nullptr);
  NengoAdaptiveLifRate nengo{p, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  std::vector<double> J(n);
  for (int s = 0; s < 2000; ++s) {
    for (std::size_t i = 0; i < n; ++i)
      J[i] = i < n / 2 ? 0.5 * static_cast<double>(i)
                       : 10 * (1 + std::sin(0.005 * s + static_cast<double>(i)));
    const Outputs out = step(*g, J);
    const auto expected = nengo.step(J);
    std::vector<double> dense(n, 0.0);
    for (std::size_t f = 0; f < out.active.size(); ++f) dense[out.active[f]] = out.value[f];
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_NEAR(dense[i], expected[i], 1e-12 * std::max(1.0, expected[i]))
          << "step " << s << " neuron " << i;
      ASSERT_NEAR(adaptation(*g)[i], nengo.adaptation[i], 1e-12) << "step " << s << " neuron " << i;
    }
  }
  EXPECT_GT(*std::max_element(adaptation(*g), adaptation(*g) + n), 1.0);
}

TEST(AdaptiveLif, RegistryDefaultsAndErrors) {
  // Nengo 4.0.0's defaults.
  EXPECT_EQ(
      make_neuron_type("adaptive_lif")->describe(),
      "adaptive_lif(amplitude=1, inc_n=0.01, min_voltage=0, tau_n=1, tau_rc=0.02, tau_ref=0.002)");
  EXPECT_EQ(make_neuron_type("adaptive_lif_rate")->describe(),
            "adaptive_lif_rate(amplitude=1, inc_n=0.01, tau_n=1, tau_rc=0.02, tau_ref=0.002)");
  const auto t =
      make_neuron_type("adaptive_lif", {{"tau_n", 0.5}, {"inc_n", 0.2}, {"tau_rc", 0.05}});
  const auto* alif = dynamic_cast<const AdaptiveLif*>(t.get());
  ASSERT_NE(alif, nullptr);
  EXPECT_EQ(alif->tau_n(), 0.5);
  EXPECT_EQ(alif->inc_n(), 0.2);
  EXPECT_EQ(alif->params().at("tau_rc"), 0.05);
  EXPECT_TRUE(alif->spiking());
  EXPECT_FALSE(make_neuron_type("adaptive_lif_rate")->spiking());

  // Errors name the type, whichever parameter is wrong.
  for (const auto& [attr, value] : std::vector<std::pair<std::string, double>>{{"tau_n", 0},
                                                                               {"inc_n", -0.1},
                                                                               {"tau_rc", -1},
                                                                               {"tau_ref", NAN},
                                                                               {"min_voltage", 0.5},
                                                                               {"amplitude", 0}}) {
    // Captured by name: clang 14 does not capture structured bindings.
    const auto e = validation_error([&a = attr, v = value] {
      make_neuron_type("adaptive_lif", {{a, v}});
    });
    EXPECT_EQ(e.object(), "adaptive_lif") << attr;
    EXPECT_EQ(e.attr(), attr);
  }
  EXPECT_EQ(validation_error([] { AdaptiveLifRate(-1); }).object(), "adaptive_lif_rate");
  EXPECT_EQ(validation_error([] { AdaptiveLifRate(1, 0.01, 0); }).object(), "adaptive_lif_rate");
  EXPECT_NE(validation_error([] {
              make_neuron_type("adaptive_lif", {{"tau", 1}});
            })
                .message()
                .find("takes: amplitude, inc_n, min_voltage, tau_n, tau_rc, tau_ref"),
            std::string::npos);
  // Other groups have no adaptation state.
  Rng rng(1);
  EXPECT_EQ(adaptation(*Lif().make_group(2, 0.001, rng)), nullptr);
}

namespace {

const std::string kModel = R"(
seed: 3
dt: 0.001
duration: 1
nodes:
  - {name: stim, output: 0.5}
ensembles:
  - name: a
    n_neurons: 50
    dimensions: 1
    neuron: {type: adaptive_lif, tau_n: 0.5, inc_n: 0.05}
connections:
  - {pre: stim, post: a}
probes:
  - {name: a_spikes, target: a.neurons, attr: spikes}
  - {name: a_voltage, target: "a.neurons[0:3]", attr: voltage}
  - {name: a_decoded, target: a, attr: decoded, synapse: 0.01}
)";

}  // namespace

// The model-file syntax, on the reference backend: the neurons fire and adapt (fewer spikes in
// the second half second than in the first), and two runs give the same bits.
TEST(AdaptiveLif, ModelFileOnTheReferenceBackend) {
  const frontend::ModelFile file = parse_model_text(kModel, "alif.yaml");
  const test::ModelRun x = test::run_model(file, 1.0), y = test::run_model(file, 1.0);
  EXPECT_EQ(x.model.ensembles.at(0).neuron->name(), "adaptive_lif");
  const ProbeData& spikes = test::probe_named(*x.sim, "a_spikes");
  ASSERT_EQ(spikes.samples(), 1000u);
  double first = 0, second = 0;
  for (std::size_t s = 0; s < spikes.samples(); ++s)
    for (std::size_t i = 0; i < 50; ++i) (s < 500 ? first : second) += spikes.at(s, i);
  EXPECT_GT(second, 0.0);
  EXPECT_LT(second, 0.9 * first);
  for (const char* name : {"a_spikes", "a_voltage", "a_decoded"}) {
    const ProbeData &p = test::probe_named(*x.sim, name), &q = test::probe_named(*y.sim, name);
    EXPECT_TRUE(p.values == q.values && p.index == q.index && p.nonzero == q.nonzero) << name;
  }
}

// The chip has no adaptation state, so the Loihi lowering refuses the type, naming the
// ensemble and the type.
TEST(AdaptiveLif, RefusedOnLoihi) {
  const frontend::ModelFile file = parse_model_text(kModel, "alif.yaml");
  const BuiltModel m = frontend::build(file.network, {file.run.dt});
  try {
    backend("loihi").compile(m);
    ADD_FAILURE() << "the loihi backend compiled adaptive_lif";
  } catch (const BuildError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ensemble 'a'"), std::string::npos) << what;
    EXPECT_NE(what.find("'adaptive_lif'"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot run on the chip"), std::string::npos) << what;
  }
}
