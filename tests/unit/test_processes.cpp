// Nengo's processes as node outputs and ensemble noise (core/processes.hpp): white noise's
// moments and 1/sqrt(dt) scale, white signal's rms, period and band limit, Piecewise's and
// PresentInput's values at given times (Nengo's rules and its own test cases), seeding, the
// model-file forms and their errors, and ensemble noise in the neurons' input current. The
// statistical tolerances are 4.5 standard errors of the estimate, from the sample counts.

#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "error_of.hpp"
#include "model_runs.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/processes.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim {
namespace {

using frontend::Network;

constexpr double kSigmas = 4.5;

// The run copy of a process with step dt, as the builder makes it.
std::unique_ptr<NodeModel> prepared(const NodeModelPtr& m, double dt, std::uint64_t seed = 7) {
  auto run = m->for_run(seed, dt);
  EXPECT_NE(run, nullptr);
  return run;
}

// Output at step k (t = k dt), as the simulators ask for it.
std::vector<double> at(NodeModel& m, std::size_t k, double dt) {
  std::vector<double> out(m.size_out());
  m.output(static_cast<double>(k) * dt, {}, out);
  return out;
}

struct Moments {
  double mean = 0, var = 0;
  std::size_t n = 0;
};

Moments moments(const std::vector<double>& x) {
  Moments m;
  m.n = x.size();
  for (const double v : x) m.mean += v;
  m.mean /= static_cast<double>(m.n);
  for (const double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= static_cast<double>(m.n - 1);
  return m;
}

// The sample mean's and variance's standard errors for Gaussian data are std / sqrt(n) and
// var sqrt(2 / (n - 1)).
void expect_gaussian_moments(const std::vector<double>& x, double mean, double sd) {
  const Moments m = moments(x);
  const auto n = static_cast<double>(m.n);
  EXPECT_NEAR(m.mean, mean, kSigmas * sd / std::sqrt(n));
  EXPECT_NEAR(m.var, sd * sd, kSigmas * sd * sd * std::sqrt(2.0 / (n - 1)));
}

TEST(WhiteNoise, MeanAndStdTimesOneOverSqrtDt) {
  const double dt = 0.002, mean = 0.3, sd = 0.7;
  for (const bool scale : {true, false}) {
    auto m = prepared(white_noise_node(4, mean, sd, scale), dt);
    std::vector<double> x;
    for (std::size_t k = 1; k <= 50000; ++k)
      for (const double v : at(*m, k, dt)) x.push_back(v);
    // Nengo scales the whole draw, mean included.
    const double alpha = scale ? 1.0 / std::sqrt(dt) : 1.0;
    SCOPED_TRACE(scale ? "scaled" : "unscaled");
    expect_gaussian_moments(x, alpha * mean, alpha * sd);
  }
}

TEST(WhiteNoise, ConsecutiveStepsAndValuesAreUncorrelated) {
  const double dt = 0.001;
  auto m = prepared(white_noise_node(2), dt);
  const std::size_t n = 40000;
  double lag = 0, cross = 0;
  std::vector<double> prev = at(*m, 0, dt);
  for (std::size_t k = 1; k <= n; ++k) {
    const std::vector<double> now = at(*m, k, dt);
    lag += now[0] * prev[0] * dt;  // unit variance after undoing the 1/sqrt(dt)
    cross += now[0] * now[1] * dt;
    prev = now;
  }
  // Each product of independent unit normals has variance 1.
  EXPECT_NEAR(lag / n, 0.0, kSigmas / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(cross / n, 0.0, kSigmas / std::sqrt(static_cast<double>(n)));
}

TEST(WhiteNoise, SameSeedSameBitsAndCloneRestarts) {
  const double dt = 0.001;
  auto a = prepared(white_noise_node(3), dt, 11);
  auto b = prepared(white_noise_node(3), dt, 11);
  auto c = prepared(white_noise_node(3), dt, 12);
  const std::vector<double> a5 = at(*a, 5, dt);
  EXPECT_EQ(a5, at(*b, 5, dt));
  EXPECT_NE(a5, at(*c, 5, dt));
  EXPECT_NE(a5, at(*a, 6, dt));
  EXPECT_EQ(a5, at(*a, 5, dt));  // asking again changes nothing
  EXPECT_EQ(a5, at(*a->clone(), 5, dt));
  // A given seed replaces the one the builder derives.
  auto own = prepared(white_noise_node(3, 0, 1, true, 99), dt, 1);
  auto own2 = prepared(white_noise_node(3, 0, 1, true, 99), dt, 2);
  EXPECT_EQ(at(*own, 3, dt), at(*own2, 3, dt));
}

TEST(WhiteNoise, RefusesBadParameters) {
  EXPECT_NE(test::error_of([] { white_noise_node(0); }).find("size"), std::string::npos);
  EXPECT_NE(test::error_of([] { white_noise_node(1, 0, 0); }).find("std"), std::string::npos);
  EXPECT_NE(test::error_of([] { white_noise_node(1, NAN); }).find("mean"), std::string::npos);
}

// One period of a white signal, dimension d.
std::vector<double> period_of(NodeModel& m, std::size_t steps, double dt, std::size_t d) {
  std::vector<double> x;
  for (std::size_t k = 1; k <= steps; ++k) x.push_back(at(m, k, dt)[d]);
  return x;
}

TEST(WhiteSignal, RmsPeriodAndNoPowerAboveHigh) {
  const double dt = 0.001, period = 1.0, high = 50.0, rms = 0.8;
  const std::size_t dims = 16, length = 1000;  // 2 ceil(period / dt / 2) steps
  auto m = prepared(white_signal_node(dims, period, high, rms), dt);
  double power = 0;
  for (std::size_t d = 0; d < dims; ++d) {
    const std::vector<double> x = period_of(*m, length, dt, d);
    for (std::size_t k = 0; k < length; ++k) {
      // Periodic to the bit, one period and several later.
      ASSERT_EQ(at(*m, k + 1 + length, dt)[d], x[k]);
      ASSERT_EQ(at(*m, k + 1 + 7 * length, dt)[d], x[k]);
      power += x[k] * x[k] / static_cast<double>(length * dims);
    }
    // The discrete Fourier transform of the period: nothing above high (k / period Hz),
    // nothing at 0, and power at the frequencies below it.
    double below = 0, above = 0;
    for (std::size_t f = 0; f <= length / 2; ++f) {
      std::complex<double> c = 0;
      for (std::size_t k = 0; k < length; ++k)
        c += x[k] * std::polar(1.0, -2 * std::numbers::pi * static_cast<double>(f * k) /
                                        static_cast<double>(length));
      (static_cast<double>(f) / period > high || f == 0 ? above : below) += std::norm(c);
    }
    EXPECT_LT(above, 1e-18 * below) << "dimension " << d;
  }
  // Each of the 50 kept frequencies of each dimension carries a complex Gaussian coefficient,
  // whose power is exponential (standard deviation = mean): the sum over all 800 has a
  // relative standard deviation of 1 / sqrt(800) around rms^2.
  EXPECT_NEAR(power, rms * rms, kSigmas * rms * rms / std::sqrt(50.0 * dims));
}

TEST(WhiteSignal, Y0StartsNearestToIt) {
  const double dt = 0.001;
  auto m = prepared(white_signal_node(3, 0.5, 10.0, 0.5, 0.2), dt);
  for (std::size_t d = 0; d < 3; ++d) {
    const std::vector<double> x = period_of(*m, 500, dt, d);
    for (const double v : x) EXPECT_LE(std::abs(x[0] - 0.2), std::abs(v - 0.2));
  }
}

TEST(WhiteSignal, RefusesHighBelowOneOverPeriodAndAboveNyquist) {
  EXPECT_NE(test::error_of([] { white_signal_node(1, 0.5, 1.0); }).find("high"), std::string::npos);
  const auto m = white_signal_node(1, 1.0, 400.0);
  const std::string e = test::error_of([&] { m->for_run(1, 0.002); });
  EXPECT_NE(e.find("Nyquist"), std::string::npos) << e;
  EXPECT_NE(e.find("250"), std::string::npos) << e;
  // A period too long to compute is refused, not left to run or to exhaust memory.
  const std::string slow =
      test::error_of([] { white_signal_node(1, 1e4, 400.0)->for_run(1, 1e-3); });
  EXPECT_NE(slow.find("operations to compute"), std::string::npos) << slow;
  const std::string huge =
      test::error_of([] { white_signal_node(1, 1e300, 1.0)->for_run(1, 1e-3); });
  EXPECT_NE(huge.find("white_signal: one period of"), std::string::npos) << huge;
}

// Nengo's TestPiecewise.test_basic and test_lists_in_data, at dt = 0.001.
TEST(Piecewise, ZeroHoldsEachValueFromItsTime) {
  const double dt = 0.001;
  auto m =
      prepared(piecewise_node({{0.05, Eigen::Vector2d(1, 0)}, {0.1, Eigen::Vector2d(0, 1)}}), dt);
  const std::vector<std::pair<std::size_t, std::vector<double>>> expected{
      {1, {0, 0}},  {25, {0, 0}},  {49, {0, 0}},  {50, {1, 0}},
      {75, {1, 0}}, {100, {0, 1}}, {150, {0, 1}}, {100000, {0, 1}}};
  for (const auto& [k, y] : expected) EXPECT_EQ(at(*m, k, dt), y) << "step " << k;
  // Before the first time: zeros (Nengo's test_default_zero).
  std::vector<double> out(2);
  m->output(-10, {}, out);
  EXPECT_EQ(out, (std::vector<double>{0, 0}));
}

// Nengo's test_interpolation_1d data, linear: the data points, the midpoints, zero outside.
TEST(Piecewise, LinearInterpolatesAndIsZeroOutside) {
  const double dt = 0.001;
  std::vector<std::pair<double, Eigen::VectorXd>> data;
  for (const auto& [t, y] :
       std::vector<std::pair<double, double>>{{0.05, 1.0}, {0.0, -0.5}, {0.1, -0.5}, {0.075, -1.0}})
    data.emplace_back(t, Eigen::VectorXd::Constant(1, y));
  auto m = prepared(piecewise_node(data, Interpolation::linear), dt);
  const auto y = [&](std::size_t k) { return at(*m, k, dt)[0]; };
  EXPECT_DOUBLE_EQ(y(50), 1.0);
  EXPECT_DOUBLE_EQ(y(75), -1.0);
  EXPECT_DOUBLE_EQ(y(100), -0.5);
  EXPECT_NEAR(y(25), 0.25, 1e-12);  // halfway from -0.5 to 1
  EXPECT_NEAR(y(60), 0.2, 1e-12);   // 2/5 of the way from 1 to -1
  EXPECT_NEAR(y(90), -0.7, 1e-12);  // 3/5 of the way from -1 to -0.5
  EXPECT_EQ(y(101), 0.0);           // scipy's fill_value=0 after the last time
}

TEST(Piecewise, RefusesMismatchedSizesRepeatedTimesAndOnePointLinear) {
  using V = Eigen::VectorXd;
  EXPECT_NE(test::error_of([] {
              piecewise_node({{0.0, V::Ones(2)}, {0.1, V::Ones(3)}});
            }).find("time 0.1 has 3 values instead of 2"),
            std::string::npos);
  EXPECT_NE(test::error_of([] {
              piecewise_node({{0.1, V::Ones(1)}, {0.1, V::Zero(1)}});
            }).find("more than once"),
            std::string::npos);
  EXPECT_NE(test::error_of([] {
              piecewise_node({{0.1, V::Ones(1)}}, Interpolation::linear);
            }).find("two times"),
            std::string::npos);
}

// Nengo's test_present_input: input floor((t - dt) / presentation_time + 1e-7) mod n at t.
TEST(PresentInput, CyclesThroughTheInputs) {
  const double dt = 0.001, time = 0.1;
  const std::vector<Eigen::VectorXd> inputs{Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4),
                                            Eigen::Vector2d(5, 6)};
  auto m = prepared(present_input_node(inputs, time), dt);
  for (std::size_t k = 1; k <= 1000; ++k) {
    const double t = static_cast<double>(k) * dt;
    const auto i = static_cast<std::size_t>(std::floor((t - dt) / time + 1e-7)) % 3;
    ASSERT_EQ(at(*m, k, dt), (std::vector<double>{inputs[i][0], inputs[i][1]})) << "step " << k;
  }
  EXPECT_EQ(at(*m, 100, dt), (std::vector<double>{1, 2}));  // the first input's last step
  EXPECT_EQ(at(*m, 101, dt), (std::vector<double>{3, 4}));
  EXPECT_EQ(at(*m, 301, dt), (std::vector<double>{1, 2}));
}

// Every process's output, asked for every step, allocates nothing.
TEST(Processes, OutputIsAllocationFree) {
  const double dt = 0.001;
  std::vector<std::unique_ptr<NodeModel>> models;
  models.push_back(prepared(white_noise_node(8), dt));
  models.push_back(prepared(white_signal_node(8, 1.0, 10.0), dt));
  models.push_back(
      prepared(piecewise_node({{0.0, Eigen::Vector2d(0, 1)}, {0.5, Eigen::Vector2d(1, 0)}}), dt));
  models.push_back(
      prepared(piecewise_node({{0.0, Eigen::Vector2d(0, 1)}, {0.5, Eigen::Vector2d(1, 0)}},
                              Interpolation::linear),
               dt));
  models.push_back(prepared(present_input_node({Eigen::Vector2d(1, 2)}, 0.1), dt));
  std::vector<double> out(8);
  const long before = test::allocations();
  for (auto& m : models)
    for (std::size_t k = 1; k <= 2000; ++k)
      m->output(static_cast<double>(k) * dt, {}, std::span<double>(out.data(), m->size_out()));
  EXPECT_EQ(test::allocations(), before);
}

// --- In networks: the builder's seeds, the model-file forms, ensemble noise ---

frontend::ModelFile parse(const std::string& text) { return parse_model_text(text, "m.yaml"); }

std::vector<double> probe_values(const std::string& text, const std::string& probe,
                                 double seconds) {
  const test::ModelRun r = test::run_model(parse(text), seconds);
  return test::probe_named(*r.sim, probe).values;
}

TEST(ProcessSeeds, FromTheNetworkSeedAndTheNodeName) {
  const std::string base = R"(seed: 3
nodes:
  - {name: a, output: {white_noise: {size: 2}}}
  - {name: b, output: {white_noise: {size: 2}}}
probes:
  - {name: a, target: a}
  - {name: b, target: b}
)";
  const std::vector<double> a = probe_values(base, "a", 0.05);
  EXPECT_EQ(a, probe_values(base, "a", 0.05));  // run to run
  EXPECT_NE(a, probe_values(base, "b", 0.05));  // another name, another stream
  // A node added before it changes nothing.
  const std::string more = R"(seed: 3
nodes:
  - {name: c, output: {white_signal: {period: 1, high: 5}}}
  - {name: a, output: {white_noise: {size: 2}}}
probes:
  - {name: a, target: a}
)";
  EXPECT_EQ(a, probe_values(more, "a", 0.05));
  std::string reseeded = base;
  reseeded.replace(0, 7, "seed: 4");
  EXPECT_NE(a, probe_values(reseeded, "a", 0.05));
  // A given seed: the same numbers under any name.
  const std::string given = R"(nodes:
  - {name: x, output: {white_noise: {seed: 5}}}
  - {name: y, output: {white_noise: {seed: 5}}}
probes:
  - {name: x, target: x}
  - {name: y, target: y}
)";
  EXPECT_EQ(probe_values(given, "x", 0.05), probe_values(given, "y", 0.05));
  // A fresh simulator of the same model replays the stream.
  const test::ModelRun r = test::run_model(parse(base), 0.05);
  auto again = backend("reference").compile(r.model);
  again->run_steps(50);
  EXPECT_EQ(test::probe_named(*again, "a").values, a);
}

TEST(ProcessModelFile, EveryFormReadsAndRuns) {
  const std::string text = R"(dt: 0.001
nodes:
  - {name: p, output: {piecewise: {data: {0.05: [1, 0], 0.1: [0, 1]}}}}
  - {name: q, output: {piecewise: {data: {0: -0.5, 0.05: 1}, interpolation: linear}}}
  - {name: r, output: {present_input: {inputs: [[1, 2], [3, 4]], presentation_time: 0.01}}}
  - {name: s, output: {white_signal: {period: 1, high: 5, rms: 0.3, y0: 0, size: 2}}}
  - {name: w, output: {white_noise: {mean: 1, std: 2, scale: false}}}
probes:
  - {name: p, target: p}
  - {name: q, target: q}
  - {name: r, target: r}
  - {name: s, target: s}
)";
  const test::ModelRun r = test::run_model(parse(text), 0.1);
  const ProbeData& p = test::probe_named(*r.sim, "p");
  EXPECT_EQ(p.at(48, 0), 0.0);  // t = 0.049
  EXPECT_EQ(p.at(49, 0), 1.0);  // t = 0.05
  EXPECT_EQ(p.at(99, 1), 1.0);  // t = 0.1
  EXPECT_NEAR(test::probe_named(*r.sim, "q").at(24, 0), 0.25, 1e-12);
  const ProbeData& in = test::probe_named(*r.sim, "r");
  EXPECT_EQ(in.at(9, 1), 2.0);   // t = 0.01: the first input's last step
  EXPECT_EQ(in.at(10, 1), 4.0);  // t = 0.011
  EXPECT_EQ(test::probe_named(*r.sim, "s").size, 2u);
}

// Parses `text` expecting a ModelFileError at line:col whose message contains `fragment`.
void expect_error(const std::string& text, int line, int col, const std::string& fragment) {
  try {
    parse(text);
    ADD_FAILURE() << "no error; expected " << fragment;
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.col(), col) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ProcessModelFile, ErrorsNameTheField) {
  expect_error("nodes:\n  - {name: w, output: {white_noise: {std: -1}}}\n", 2, 43,
               "white_noise.std: node 'w': must be finite and > 0 (got -1)");
  expect_error("nodes:\n  - {name: w, output: {white_noise: {sdt: 1}}}\n", 2, 38, "'sdt'");
  expect_error("nodes:\n  - {name: s, output: {white_signal: {period: 1, high: 0.5}}}\n", 2, 56,
               "must be >= 1 / period = 1");
  expect_error("nodes:\n  - {name: s, output: {white_signal: {high: 5}}}\n", 2, 38, "period");
  expect_error("nodes:\n  - {name: p, output: {piecewise: {data: {0: 1, 1: [1, 2]}}}}\n", 2, 52,
               "has 2 values, but the first time's has 1");
  expect_error("nodes:\n  - {name: p, output: {piecewise: {data: {0: 1}, interpolation: cubic}}}\n",
               2, 65, "cubic");
  expect_error(
      "nodes:\n  - {name: r, output: {present_input: {inputs: [[1], [1, 2]], "
      "presentation_time: 0.1}}}\n",
      2, 54, "has 2 values, but the first input has 1");
  expect_error(
      "nodes:\n  - {name: r, output: {present_input: {inputs: [1], presentation_time: 0}}}\n", 2,
      72, "presentation_time: node 'r': must be finite and > 0");
  expect_error("nodes:\n  - {name: w, size_in: 1, output: {white_noise: {}}}\n", 2, 24,
               "only a function output");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 10, dimensions: 1, noise: {white_noise: {size: 3}}}\n",
      2, 73, "must be 10, one value per neuron");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 2, dimensions: 1, noise: {piecewise: {data: {0: "
      "1}}}}\n",
      2, 51, "one value per neuron, 2");
}

TEST(ProcessModelFile, TooHighAWhiteSignalForTheStepIsABuildErrorAtTheNode) {
  const frontend::ModelFile f =
      parse("dt: 0.01\nnodes:\n  - {name: s, output: {white_signal: {period: 1, high: 80}}}\n");
  const std::string e = test::error_of([&] { frontend::build(f.network, {f.run.dt}); });
  EXPECT_EQ(e.rfind("m.yaml:3:5: ", 0), 0u) << e;
  EXPECT_NE(e.find("node 's': high: must not exceed the Nyquist frequency 0.5 / dt = 50 (got 80)"),
            std::string::npos)
      << e;
}

// Noise of std sigma (scaled) adds N(0, sigma^2 / dt) to each neuron's current each step, on top
// of its bias, independently per neuron; a current probe sees it, as Nengo's Neurons.input.
TEST(EnsembleNoise, AddsToTheNeuronsCurrentWithVarianceSigmaSquaredOverDt) {
  const double dt = 0.001, sigma = 0.05;
  const std::string text = R"(seed: 2
ensembles:
  - {name: a, n_neurons: 20, dimensions: 1, noise: {white_noise: {std: 0.05}}}
  - {name: b, n_neurons: 20, dimensions: 1}
probes:
  - {name: a, target: a.neurons, attr: current}
  - {name: b, target: b.neurons, attr: current}
)";
  const test::ModelRun r = test::run_model(parse(text), 2.0);
  const ProbeData& a = test::probe_named(*r.sim, "a");
  const ProbeData& b = test::probe_named(*r.sim, "b");
  const BuiltEnsemble& ea = r.model.ensembles[0];
  std::vector<double> x;
  for (std::size_t s = 0; s < a.samples(); ++s)
    for (std::size_t i = 0; i < 20; ++i) {
      x.push_back(a.at(s, i) - ea.bias[static_cast<Eigen::Index>(i)]);
      ASSERT_EQ(b.at(s, i), r.model.ensembles[1].bias[static_cast<Eigen::Index>(i)]);
    }
  expect_gaussian_moments(x, 0.0, sigma / std::sqrt(dt));
  // Its node is seeded by its name, "a.noise", and fed with unit weights, not the gains.
  ASSERT_TRUE(ea.noise_node);
  const BuiltNode& node = r.model.nodes[*ea.noise_node];
  EXPECT_EQ(node.name, "a.noise");
  auto own = node.model->clone();
  for (std::size_t i = 0; i < 20; ++i)
    EXPECT_NEAR(x[i], at(*own, 1, dt)[i], 1e-12 * std::abs(ea.bias[static_cast<Eigen::Index>(i)]))
        << "neuron " << i;  // J - bias: rounded once
}

TEST(EnsembleNoise, LoihiRefusesIt) {
  const frontend::ModelFile g =
      parse("ensembles:\n  - {name: a, n_neurons: 2, dimensions: 1, noise: {white_noise: {}}}\n");
  const BuiltModel m = frontend::build(g.network, {g.run.dt});
  const std::string loihi = test::error_of([&] { backend("loihi").compile(m); });
  EXPECT_NE(loihi.find("noise (Ensemble.noise) cannot be mapped"), std::string::npos) << loihi;
}

TEST(EnsembleNoise, TheCppApiRefusesAnInputOrTheWrongSize) {
  Network net;
  frontend::Ensemble& e = net.ensemble("a", 3, 1);
  EXPECT_NE(test::error_of([&] { e.noise(passthrough_node(3)); }).find("must take no input"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] { e.noise(white_noise_node(2)); }).find("one value per neuron, 3"),
            std::string::npos);
  e.noise(white_noise_node(3));
  EXPECT_TRUE(e.noise());
}

// Nengo's NEF integrator (recurrent synapse tau, transform 1; input through transform tau)
// is dx/dt = u: fed with white noise of std sigma (scaled), x is Brownian motion, its increments
// over D seconds independent with variance sigma^2 D. In discrete time the lowpass passes
// (1 - e^(-dt/tau)) tau u each step instead of dt u, which scales that by
// ((1 - e^(-dt/tau)) tau / dt)^2. Rate neurons, so that the decoded value is the state without
// spike noise; many integrators, each its own noise stream (by its node's name), for samples.
TEST(NefIntegrator, WhiteNoiseVarianceGrowsAsSigmaSquaredTimesTimeAndNoInputStaysPut) {
  const double dt = 0.001, tau = 0.1, sigma = 0.3, span = 0.5, duration = 2.0;
  const std::size_t integrators = 100, quiet = 10;
  Network net(1);
  const auto integrator = [&](const std::string& name) {
    frontend::Ensemble& e = net.ensemble(name, 150, 1).neuron(std::make_shared<LifRate>());
    net.connect(e, e).synapse(Synapse::lowpass(tau));
    net.probe(name, e);
    return static_cast<frontend::Endpoint>(e);
  };
  for (std::size_t i = 0; i < integrators; ++i) {
    const frontend::Endpoint x = integrator("x" + std::to_string(i));
    const frontend::Endpoint u = net.node("u" + std::to_string(i), white_noise_node(1, 0.0, sigma));
    net.connect(u, x).transform(frontend::Transform::of(tau)).synapse(Synapse::lowpass(tau));
  }
  for (std::size_t i = 0; i < quiet; ++i) integrator("q" + std::to_string(i));
  const BuiltModel model = frontend::build(net, {dt});
  auto sim = backend("reference").compile(model);
  sim->run_steps(static_cast<std::size_t>(std::lround(duration / dt)));

  // Increments over [0.5, 1], [1, 1.5], [1.5, 2]: after the first, the synapses' start-up
  // (e^(-5) of a tau) is gone.
  const auto steps = static_cast<std::size_t>(std::lround(span / dt));
  std::vector<double> increments;
  for (std::size_t i = 0; i < integrators; ++i) {
    const ProbeData& p = test::probe_named(*sim, "x" + std::to_string(i));
    for (std::size_t end = 2 * steps; end <= 4 * steps; end += steps)
      increments.push_back(p.values[end - 1] - p.values[end - steps - 1]);
  }
  const double per_step = (1 - std::exp(-dt / tau)) * tau / dt;
  const double expected = sigma * sigma * span * per_step * per_step;
  const Moments m = moments(increments);
  const auto n = static_cast<double>(m.n);
  EXPECT_NEAR(m.mean, 0.0, kSigmas * std::sqrt(expected / n));
  EXPECT_NEAR(m.var, expected, kSigmas * expected * std::sqrt(2.0 / (n - 1)));
  // With no input, an integrator only drifts along its decoding error, to where that error
  // changes sign: small next to the spread sigma sqrt(t) that the noise drives (0.42 at 2 s).
  double drift = 0;
  for (std::size_t i = 0; i < quiet; ++i) {
    const double x = test::probe_named(*sim, "q" + std::to_string(i)).values.back();
    drift += x * x / static_cast<double>(quiet);
  }
  EXPECT_LT(std::sqrt(drift), sigma * std::sqrt(duration) / 3);
}

}  // namespace
}  // namespace nefsim
