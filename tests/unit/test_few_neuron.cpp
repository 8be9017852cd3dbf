// Few-neuron control (issue 7): the membrane_lif neuron against its closed-form rate and its
// rate-coded (proportional) regime, explicit gains and biases, the spike encoder, the Lu.i
// board's multiplication test and its silence for a negative current, and the two-neuron and
// Lu.i controllers of examples/two_neuron and examples/lui keeping the pole up for the whole
// run from both signs of the paper's 0.2 rad perturbation.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "model_runs.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/membrane_lif.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/frontend/overrides.hpp"
#include "nefsim/models/devices/lui_board.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim {
namespace {

using test::error_of;

// The period of C dV/dt = -g (V - V_leak) + J from V_reset to V_th, plus tau_ref, written from
// the solution V(t) = V_inf + (V_reset - V_inf) exp(-t / tau) with plain log.
double closed_form_rate(double J, double c, double g, double v_leak, double v_th, double v_reset,
                        double tau_ref) {
  const double v_inf = v_leak + J / g;
  if (v_inf <= v_th) return 0.0;
  return 1.0 / (tau_ref + (c / g) * std::log((v_inf - v_reset) / (v_inf - v_th)));
}

// Spikes of one neuron over `seconds` at a constant current.
double count_spikes(const MembraneLif& type, double J, double dt, double seconds) {
  Rng rng(1);
  auto group = type.make_group(1, dt, rng);
  std::uint32_t active = 0;
  double value = 0, spikes = 0;
  for (long k = 0, n = std::lround(seconds / dt); k < n; ++k)
    if (group->step(&J, &active, &value)) spikes += value * dt / type.amplitude();
  return spikes;
}

TEST(MembraneLif, RateMatchesTheClosedFormAndTheSimulatedCount) {
  // A leaky neuron (tau_mem 20 ms) with an offset leak, a refractory period and a negative reset.
  const MembraneLif leaky(2e-3, 0.1, -0.2, 0.5, -0.3, -0.5, 0.001, 1.0);
  // The paper's: tau_mem 100 s, no refractory period.
  const MembraneLif paper;
  for (const MembraneLif* type : {&leaky, &paper}) {
    for (double J : {0.02, 0.2, 1.0, 10.0, 1e3, 1e5}) {
      SCOPED_TRACE(type->describe() + " at J = " + std::to_string(J));
      const double expected = closed_form_rate(J, type->c_mem(), type->g_leak(), type->v_leak(),
                                               type->v_th(), type->v_reset(), type->tau_ref());
      EXPECT_NEAR(type->rate(J), expected, 1e-9 * std::max(1.0, expected));
      // The exact per-step integration fires several times a step at high rates: the count
      // over 10 s is rate x 10 s within the one spike the start phase can add or take.
      EXPECT_NEAR(count_spikes(*type, J, 1e-3, 10.0), 10.0 * expected, 1.0 + 1e-9 * expected);
    }
  }
  EXPECT_EQ(paper.rate(paper.threshold_current()), 0.0);
  EXPECT_GT(paper.rate(paper.threshold_current() * 1.001), 0.0);
}

// The rate-coded regime: with tau_mem = 100 s the rate is J / (C (V_th - V_reset)), less the
// leak, within 1 % for every current from 1 to 1e6 (1 Hz to 1 MHz); analytically the relative
// deficit is about 1 / (2 tau J), 0.5 % at J = 1.
TEST(MembraneLif, ThePapersNeuronFiresInProportionToItsCurrent) {
  const MembraneLif paper(1.0, 0.01, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
  // J = 3^k from 1 to 1e6 (an integer counter: a float one accumulates rounding).
  for (int k = 0; k <= 12; ++k) {
    const double J = std::pow(3.0, k);
    const double ratio = paper.rate(J) / J;
    EXPECT_LT(ratio, 1.0) << J;
    EXPECT_GT(ratio, 0.99) << J;
    EXPECT_NEAR(ratio, 1.0 - 1.0 / (2 * 100.0 * J), 1.0 / (8 * 100.0 * J * J) + 1e-12) << J;
  }
}

TEST(MembraneLif, GainAndBiasPlaceTheInterceptAndMaxRateAndInvert) {
  const MembraneLif type(1.0, 0.05, 0.1, 1.0, 0.0, -1.0, 0.002, 1.0);
  Eigen::VectorXd max_rates(3), intercepts(3), gain, bias, back_rates, back_intercepts;
  max_rates << 50, 200, 400;
  intercepts << -0.5, 0.0, 0.9;
  type.gain_bias(max_rates, intercepts, gain, bias);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(type.rate(gain[i] + bias[i]), max_rates[i], 1e-9 * max_rates[i]);
    EXPECT_EQ(type.rate(gain[i] * (intercepts[i] - 1e-9) + bias[i]), 0.0);
    EXPECT_GT(type.rate(gain[i] * (intercepts[i] + 1e-6) + bias[i]), 0.0);
  }
  type.max_rates_intercepts(gain, bias, back_rates, back_intercepts);
  EXPECT_LT((back_rates - max_rates).cwiseAbs().maxCoeff(), 1e-9 * 400);
  EXPECT_LT((back_intercepts - intercepts).cwiseAbs().maxCoeff(), 1e-9);
  max_rates[2] = 600;  // a period of 1.67 ms, under tau_ref
  EXPECT_NE(error_of([&] { type.gain_bias(max_rates, intercepts, gain, bias); }).find("tau_ref"),
            std::string::npos);
}

TEST(MembraneLif, RejectsNonPhysicalParameters) {
  EXPECT_NE(error_of([] { MembraneLif(0.0); }).find("c_mem"), std::string::npos);
  EXPECT_NE(error_of([] { MembraneLif(1.0, 0.0); }).find("g_leak"), std::string::npos);
  EXPECT_NE(error_of([] { MembraneLif(1.0, 0.01, 0.0, 0.0, 0.0); }).find("v_th"),
            std::string::npos);
  EXPECT_NE(error_of([] { MembraneLif(1.0, 0.01, 0.0, 1.0, 0.0, 0.5); }).find("v_min"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              make_neuron_type("membrane_lif", {{"tau_mem", 1.0}});
            }).find("takes: amplitude, c_mem"),
            std::string::npos);
}

// --- In a network: explicit gains and biases, the spike encoder, the rate-coded neuron.

using SimRun = test::ModelRun;

// Runs a model file for `seconds` (its own duration when 0) on the reference backend.
SimRun run_file(const frontend::ModelFile& file, double seconds = 0) {
  return test::run_model(file, seconds > 0 ? seconds : *file.run.duration);
}

SimRun run_text(const std::string& text, double seconds) {
  return run_file(nefsim::parse_model_text(text, "m.yaml"), seconds);
}

const ProbeData& probe(const SimRun& r, const std::string& name) {
  return test::probe_named(*r.sim, name);
}

// Two constant inputs, rate-coded at `rate` Hz per unit, drive one neuron through weights w and
// a synapse; its spike count over 10 s is the weighted input rate times 10 s, within 1 % (the
// leak) and the encoder's and the neuron's one spike each.
std::string weighted_sum_model(double x0, double x1, double rate, double w0, double w1,
                               const std::string& synapse) {
  auto n = [](double v) { return std::to_string(v); };
  return "dt: 0.001\nnodes:\n  - {name: in, output: [" + n(x0) + ", " + n(x1) +
         "]}\n"
         "  - {name: enc, model: {type: spike_encoder, size: 2, rate: " +
         n(rate) +
         "}}\n"
         "ensembles:\n  - {name: e, n_neurons: 1, dimensions: 1, neuron: {type: membrane_lif}, "
         "gain: [1], bias: [0]}\n"
         "connections:\n  - {pre: in, post: enc, synapse: null}\n"
         "  - {pre: enc, post: e.neurons, transform: [[" +
         n(w0) + ", " + n(w1) + "]], synapse: " + synapse +
         "}\n"
         "probes:\n  - {name: s, target: e.neurons, attr: spikes}\n";
}

// With a summing junction (no synapse) every input spike moves the membrane at once, so inputs
// of one sign add exactly; inputs of both signs need the synaptic kernel to average them first,
// since the membrane's rail at V_reset would rectify each negative spike on its own.
TEST(RateCodedNeuron, FiresAtTheWeightedSumOfItsInputRates) {
  struct Case {
    double x0, x1, rate, w0, w1;
    const char* synapse;
  };
  for (const Case& c :
       {Case{0.2, 0.5, 1e4, 1.5, 0.2, "null"}, Case{0.01, 0.0, 1e4, 3.0, 0.0, "null"},
        Case{0.3, 0.7, 100, 1.0, 2.0, "null"}, Case{1.0, -0.3, 100, 1.0, 2.0, "0.05"},
        Case{2.0, 1.0, 1e4, 5.0, -2.0, "0.005"}}) {
    const double expected_rate = c.rate * (c.w0 * c.x0 + c.w1 * c.x1);
    SCOPED_TRACE(std::to_string(expected_rate) + " Hz through synapse " + c.synapse);
    const SimRun r = run_text(weighted_sum_model(c.x0, c.x1, c.rate, c.w0, c.w1, c.synapse), 10.0);
    const double spikes = static_cast<double>(r.sim->spike_counts()[0]);
    EXPECT_LE(spikes, 10.0 * expected_rate + 2.0 + c.w0 + std::abs(c.w1));
    EXPECT_GE(spikes, 0.99 * 10.0 * expected_rate - 2.0 - c.w0 - std::abs(c.w1));
  }
  // A negative weighted sum: the membrane rests on its rail and never fires.
  const SimRun quiet = run_text(weighted_sum_model(0.5, 0.5, 1e4, 1.0, -2.0, "0.005"), 10.0);
  EXPECT_EQ(quiet.sim->spike_counts()[0], 0u);
}

TEST(RateCodedNeuron, GainAndBiasAreCheckedWhereTheyAreGiven) {
  const std::string base = "dt: 0.001\nensembles:\n  - {name: e, n_neurons: 2, dimensions: 1, ";
  EXPECT_NE(error_of([&] {
              nefsim::parse_model_text(base + "gain: [1, 1]}\n", "m.yaml");
            }).find("m.yaml:3:50: ensembles[0].gain: ensemble 'e': needs 'bias' too"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              nefsim::parse_model_text(
                  base + "gain: [1, 1], bias: [0, 0], max_rates: [100, 100]}\n", "m.yaml");
            }).find("ensembles[0].max_rates: ensemble 'e': cannot be given with gain and bias"),
            std::string::npos);
  const frontend::ModelFile bad =
      nefsim::parse_model_text(base + "gain: [1, -1], bias: [0, 0]}\n", "m.yaml");
  EXPECT_NE(error_of([&] {
              frontend::build(bad.network, {0.001});
            }).find("gain: neuron 1: must be finite and > 0"),
            std::string::npos);
  // From C++, max_rates with gain and bias is refused at build time.
  frontend::Network net;
  net.ensemble("e", 2, 1)
      .gain(std::make_shared<Samples>(Eigen::MatrixXd::Ones(2, 1)))
      .bias(std::make_shared<Samples>(Eigen::MatrixXd::Zero(2, 1)))
      .max_rates(std::make_shared<Uniform>(100.0, 200.0));
  EXPECT_NE(
      error_of([&] { frontend::build(net, {0.001}); }).find("gain and bias replace max_rates"),
      std::string::npos);
  // Given gains and biases, the built ensemble reports the max rates and intercepts they imply.
  const frontend::ModelFile ok = nefsim::parse_model_text(
      base + "neuron: {type: lif}, gain: [2, 4], bias: [0.5, -1]}\n", "m.yaml");
  const BuiltModel m = frontend::build(ok.network, {0.001});
  EXPECT_DOUBLE_EQ(m.ensembles[0].gain[1], 4.0);
  EXPECT_DOUBLE_EQ(m.ensembles[0].intercepts[0], 0.25);  // (1 - 0.5) / 2
  EXPECT_DOUBLE_EQ(m.ensembles[0].intercepts[1], 0.5);   // (1 + 1) / 4
  EXPECT_DOUBLE_EQ(m.ensembles[0].max_rates[0], Lif().rate(2.5));
}

// --- The Lu.i board.

double board_rate(double weight, int sign, double input_hz, double seconds, double mismatch = 0.0) {
  models::LuiBoardParams p;
  p.weights = {weight, 0.0, 0.0};
  p.signs = {sign, 1, 1};
  p.weight_mismatch = mismatch;
  models::LuiBoard board(p);
  return static_cast<double>(board.run({input_hz, 0.0, 0.0}, seconds)) / seconds;
}

// The paper's tab:Lui_power_table: 10 Hz in, weights 1.42 and 0.71, the output within 4 % of the
// product (the paper measured 3.5 % and 3.8 %).
TEST(LuiBoard, MultipliesItsInputRateByTheWeight) {
  for (double w : {1.42, 0.71}) {
    EXPECT_NEAR(board_rate(w, 1, 10.0, 10.0), 10.0 * w, 0.04 * 10.0 * w) << w;
    EXPECT_NEAR(board_rate(w, 1, 10.0, 100.0), 10.0 * w, 0.005 * 10.0 * w) << w;  // a longer count
  }
  // The shipped example reproduces the test through the node and its output-rate probe.
  const frontend::ModelFile file =
      nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) + "/examples/lui/multiplication.yaml");
  const SimRun r = run_file(file);
  EXPECT_NEAR(probe(r, "rate_1_42").at(probe(r, "rate_1_42").samples() - 1, 0), 14.2, 0.04 * 14.2);
  EXPECT_NEAR(probe(r, "rate_0_71").at(probe(r, "rate_0_71").samples() - 1, 0), 7.1, 0.04 * 7.1);
}

TEST(LuiBoard, ANegativeSynapticCurrentNeverFires) {
  EXPECT_EQ(board_rate(1.42, -1, 1000.0, 10.0), 0.0);
  // Nor does a mismatched one, and the mismatch is drawn once from the seed.
  EXPECT_EQ(board_rate(1.42, -1, 1000.0, 10.0, 0.1), 0.0);
  models::LuiBoardParams p;
  p.weight_mismatch = 0.1;
  EXPECT_EQ(models::LuiBoard(p).actual_weights(), models::LuiBoard(p).actual_weights());
  p.seed = 1;
  EXPECT_NE(models::LuiBoard(p).actual_weights(),
            models::LuiBoard(models::LuiBoardParams{.weight_mismatch = 0.1}).actual_weights());
  p.tau_syn = -1;
  EXPECT_NE(error_of([&] { models::LuiBoard{p}; }).find("tau_syn"), std::string::npos);
}

// The node's decode, open loop: a constant state z gives the force -K z, for both signs of
// o = K z and of the bias term sum K_i b_i (which flips the switches' polarity). Inferences
// happen at the first step and every period after it, each held until the next. The first
// one is low by the synapse's start-up (its current rises from 0 over tau_syn = 1 ms, 0.2 % of
// the 0.5 s window, and the count includes the bias term); from the second on, the synapse
// carries over and the force is -K z within 0.5 %.
std::string lui_open_loop(const std::string& K, const std::string& z,
                          const std::string& extra = "") {
  return "dt: 0.001\nnodes:\n  - {name: z, output: " + z +
         "}\n"
         "  - {name: lui, model: {type: lui_board, K: " +
         K + ", window: 0.5, period: 0.005" + extra +
         "}}\n"
         "connections:\n  - {pre: z, post: lui, synapse: null}\n"
         "probes:\n  - {name: f, target: \"lui[0]\"}\n";
}

TEST(LuiBoard, TheLoopDecodesMinusKzForEverySign) {
  struct Case {
    const char* K;
    const char* z;
    double expected;
  };
  for (const Case& c :
       {Case{"[1, 2, 3]", "[0.1, 0.2, 0.3]", -1.4}, Case{"[1, 2, 3]", "[-0.1, -0.2, -0.3]", 1.4},
        Case{"[-1, -2, -3]", "[0.1, 0.2, 0.3]", 1.4}, Case{"[1, -2, 3]", "[0.5, 0.2, -0.3]", 0.8},
        Case{"[-210.9, -1763.8, -833.7]", "[0.3, -0.05, 0.2]",
             -(-210.9 * 0.3 + 1763.8 * 0.05 - 833.7 * 0.2)}}) {
    SCOPED_TRACE(std::string(c.K) + " . " + c.z);
    const SimRun r = run_text(lui_open_loop(c.K, c.z), 0.012);
    const ProbeData& f = probe(r, "f");
    // The node's force after each step (its state at t, as probes record a stateful node):
    // the first inference, at step 1, held through step 5; the second from step 6 to 10.
    EXPECT_NE(f.at(0, 0), 0.0);
    for (std::size_t s = 1; s <= 4; ++s) EXPECT_EQ(f.at(s, 0), f.at(0, 0)) << s;
    EXPECT_NE(f.at(5, 0), f.at(4, 0));
    for (std::size_t s = 6; s <= 9; ++s) EXPECT_EQ(f.at(s, 0), f.at(5, 0)) << s;
    EXPECT_NEAR(f.at(5, 0), c.expected, 0.005 * std::abs(c.expected) + 0.005);
  }
}

TEST(LuiBoard, RefusesWhatItCannotDecode) {
  // A window that is not whole board steps would be decoded over the wrong time.
  EXPECT_NE(error_of([] {
              nefsim::parse_model_text(
                  lui_open_loop("[1, 2, 3]", "[0.1, 0.2, 0.3]", ", board_dt: 0.3"), "m.yaml");
            })
                .find("nodes[1].model.window: node 'lui': must be a whole number of board steps of "
                      "0.3 s (got 0.5 s)"),
            std::string::npos);
  // A state beyond the bias would need a negative spike rate: the run stops and says so.
  const frontend::ModelFile clipped =
      nefsim::parse_model_text(lui_open_loop("[1, 2, 3]", "[0.1, -3, 5]"), "m.yaml");
  EXPECT_NE(error_of([&] {
              run_file(clipped, 0.01);
            }).find("input 1 is -3 after the sign, below -input_bias = -2"),
            std::string::npos);
}

// --- The spike encoder.

TEST(SpikeEncoder, CountsTheIntegralOfItsInputWithSignsAndSeveralSpikesAStep) {
  const std::string text =
      "dt: 0.001\nnodes:\n  - {name: x, output: {sine: {frequency: 1.0, amplitude: 3.0}}}\n"
      "  - {name: enc, model: {type: spike_encoder, size: 1, rate: 2000}}\n"
      "connections:\n  - {pre: x, post: enc, synapse: null}\n"
      "probes:\n  - {name: s, target: enc}\n  - {name: x, target: x}\n";
  const SimRun r = run_text(text, 1.0);
  const ProbeData& s = probe(r, "s");
  const ProbeData& x = probe(r, "x");
  double count = 0, integral = 0, most = 0;
  for (std::size_t k = 0; k < s.samples(); ++k) {
    const double spikes = s.at(k, 0) * 0.001;
    EXPECT_NEAR(spikes, std::round(spikes), 1e-9) << k;  // whole, signed spikes of 1/dt
    count += spikes;
    integral += 2000 * x.at(k, 0) * 0.001;
    most = std::max(most, std::abs(spikes));
    // the running count tracks the integral
    EXPECT_LE(std::abs(count - integral), 1.0 + 1e-9) << k;
  }
  EXPECT_NEAR(most, 6.0, 1e-9);  // 2000 Hz x 3 at the peak: six spikes in a 1 ms step
}

TEST(MembraneLif, ANonFiniteCurrentSilencesTheNeuron) {
  const MembraneLif type;
  Rng rng(1);
  auto group = type.make_group(1, 1e-3, rng);
  std::uint32_t active = 0;
  double value = 0;
  for (double J : {std::nan(""), 1e3, std::numeric_limits<double>::infinity(), 1e3}) {
    EXPECT_EQ(group->step(&J, &active, &value), 0u) << J;
    EXPECT_TRUE(std::isnan(group->voltage()[0]));
  }
}

// --- The controllers: the pole stays within 0.21 rad of upright (its start plus 5 %) for the
// whole run and ends within 0.02 rad, from +0.2 and -0.2 rad.

void expect_balanced_whole_run(const std::string& example, double initial_angle) {
  SCOPED_TRACE(example + " from " + std::to_string(initial_angle) + " rad");
  const std::string path = std::string(NEFSIM_SOURCE_DIR) + "/examples/" + example;
  const frontend::ModelFile file = nefsim::load_model_file(
      path, {frontend::parse_override("nodes.plant.model.initial_angles=[" +
                                      std::to_string(initial_angle) + "]")});
  const SimRun r = run_file(file);
  const ProbeData& state = probe(r, "state");
  ASSERT_NEAR(state.t.back(), *file.run.duration, 1e-9);
  double worst = 0, last = 0;
  for (std::size_t s = 0; s < state.samples(); ++s) {
    worst = std::max(worst, std::abs(state.at(s, 2)));
    if (state.t[s] > state.t.back() - 1.0) last = std::max(last, std::abs(state.at(s, 2)));
  }
  EXPECT_LE(worst, 0.21);
  EXPECT_LT(last, 0.02);
}

TEST(FewNeuronControl, TwoNeuronsWithFourDendritesBalanceFromBothSides) {
  for (double a : {0.2, -0.2}) expect_balanced_whole_run("two_neuron/cartpole_4_dendrites.yaml", a);
}

TEST(FewNeuronControl, TwoNeuronsWithThreeDendritesBalanceFromBothSides) {
  for (double a : {0.2, -0.2}) expect_balanced_whole_run("two_neuron/cartpole_3_dendrites.yaml", a);
}

TEST(FewNeuronControl, TheLuiBoardLoopBalancesFromBothSides) {
  for (double a : {0.2, -0.2}) expect_balanced_whole_run("lui/cartpole_lui.yaml", a);
}

}  // namespace
}  // namespace nefsim
