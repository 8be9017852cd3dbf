// PES learning: the update against a hand computation with analytic LIF rates, learning a
// communication channel from zero decoders (the issue's model as written) on every backend,
// the chip's update against Nengo's rule by hand, determinism, learning rate 0, the weights
// probe, the model-file errors, what the chip refuses, and the two learning controllers of
// examples/.

#include <cmath>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "model_runs.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/models/control_metrics.hpp"
#include "nefsim/run/load.hpp"
#include "test_files.hpp"

namespace nefsim::frontend {
namespace {

// The model files with nefsim's shipped node models.
using nefsim::parse_model_text;

using test::error_of;

using LearningRun = test::ModelRun;

LearningRun run_text(const std::string& text, double seconds,
                     const std::string& backend_name = "reference") {
  return test::run_model(parse_model_text(text, "model.yaml"), seconds, backend_name);
}

const ProbeData& probe(const LearningRun& r, const std::string& name) {
  return test::probe_named(*r.sim, name);
}

std::string read_example(const std::string& name) {
  return test::read_file(std::string(NEFSIM_SOURCE_DIR) + "/examples/" + name);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

double rms(const ProbeData& p, std::size_t column, double from, double to) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < p.samples(); ++s)
    if (p.t[s] >= from && p.t[s] < to) sum += p.at(s, column) * p.at(s, column), ++n;
  return std::sqrt(sum / static_cast<double>(n));
}

// The issue's model, as written, plus probes.
const std::string kChannel = read_example("learn_communication_channel.yaml");

// Without learning (rate 0) the output stays 0 and the error is the target itself, RMS
// 0.8 / sqrt(2) over whole periods. PES brings it under 15 % of that within 8 s (a 0.5 Hz
// sine: four periods).
TEST(Pes, LearnsACommunicationChannelFromZeroDecoders) {
  const double target_rms = 0.8 / std::sqrt(2.0);
  const LearningRun frozen =
      run_text(replaced(kChannel, "learning_rate: 1.0e-4", "learning_rate: 0"), 10.0);
  EXPECT_NEAR(rms(probe(frozen, "error"), 0, 8.0, 10.0), target_rms, 0.01 * target_rms);
  const LearningRun r = run_text(kChannel, 10.0);
  const ProbeData& error = probe(r, "error");
  EXPECT_LT(rms(error, 0, 8.0, 10.0), 0.15 * target_rms);
  // The decoders started at zero and moved: the first weights sample is (almost) zero.
  const ProbeData& w = probe(r, "weights");
  ASSERT_EQ(w.size, 100u);
  double first = 0, last = 0;
  for (std::size_t j = 0; j < w.size; ++j)
    first += std::abs(w.at(0, j)), last += std::abs(w.at(w.samples() - 1, j));
  EXPECT_LT(first, 0.05 * last);
}

// Same seed, same bits, also through the chip's seeded stochastic rounding.
TEST(Pes, IsDeterministicForASeed) {
  for (const char* name : {"reference", "loihi"}) {
    SCOPED_TRACE(name);
    const LearningRun a = run_text(kChannel, 2.0, name), b = run_text(kChannel, 2.0, name);
    EXPECT_EQ(probe(a, "weights").values, probe(b, "weights").values);
    EXPECT_EQ(probe(a, "error").values, probe(b, "error").values);
  }
}

// Learning rate 0: the weights probe shows the solved decoders (identity function, transform 1)
// at every sample.
TEST(Pes, LearningRateZeroLeavesTheDecodersUnchanged) {
  std::string text =
      replaced(kChannel, "function: zero, learning_rule: {pes: {learning_rate: 1.0e-4}}",
               "learning_rule: {pes: {learning_rate: 0}}");
  const LearningRun r = run_text(text, 1.0);
  const ProbeData& w = probe(r, "weights");
  const Eigen::MatrixXd& decoders = r.model.connections[1].decoded()->decoders;
  ASSERT_EQ(decoders.cols(), 100);
  ASSERT_GT(decoders.norm(), 0.0);
  for (std::size_t s = 0; s < w.samples(); ++s)
    for (std::size_t j = 0; j < 100; ++j)
      ASSERT_EQ(w.at(s, j), decoders(0, static_cast<Eigen::Index>(j)));
}

// The update by hand: LIF rate neurons on a constant input fire at the analytic rate
// r_j = 1 / (tau_ref - tau_rc ln(1 - 1/J_j)), J_j = gain_j e_j x + bias_j. With no pre synapse,
// step k's update uses step k-1's rates, so after K steps with a constant error e0 every
// weight is L_j = -(kappa dt / n) e0 r_j (K - 1), from zero.
TEST(Pes, TheUpdateIsMinusKappaDtOverNTimesErrorTimesActivity) {
  const std::string text = R"(
dt: 0.001
nodes:
  - {name: x, output: 0.3}
  - {name: e, output: [0.5, -2.0]}
ensembles:
  - {name: pre, n_neurons: 7, dimensions: 1, neuron: {type: lif_rate, tau_rc: 0.02, tau_ref: 0.002}}
  - {name: post, n_neurons: 5, dimensions: 2}
connections:
  - {pre: x, post: pre, synapse: null}
  - {name: learned, pre: pre, post: post, function: {zero: 2}, learning_rule: {pes: {learning_rate: 0.01, pre_synapse: null}}}
  - {pre: e, post: learned.learning_rule, synapse: null}
probes:
  - {name: w, target: learned}
)";
  const std::size_t K = 50;
  const LearningRun r = run_text(text, 0.001 * K);
  const BuiltEnsemble& pre = r.model.ensembles[0];
  const ProbeData& w = probe(r, "w");
  ASSERT_EQ(w.size, 14u);
  const double kappa = 0.01, dt = 0.001, n = 7, e0[2] = {0.5, -2.0};
  int active = 0;
  for (Eigen::Index j = 0; j < 7; ++j) {
    const double J = pre.gain[j] * pre.encoders(j, 0) * 0.3 + pre.bias[j];
    const double rate = J > 1 ? 1.0 / (0.002 - 0.02 * std::log1p(-1.0 / J)) : 0.0;
    active += rate > 0;
    for (std::size_t d = 0; d < 2; ++d) {
      const double expected = -(kappa * dt / n) * e0[d] * rate * static_cast<double>(K - 1);
      EXPECT_NEAR(w.at(K - 1, d * 7 + static_cast<std::size_t>(j)), expected,
                  1e-12 + 1e-9 * std::abs(expected))
          << "row " << d << ", neuron " << j;
    }
  }
  EXPECT_GT(active, 0);
}

TEST(Pes, ModelFileErrorsNameTheField) {
  const auto error = [](const std::string& text) {
    return error_of([&] { parse_model_text(text, "m.yaml"); });
  };
  const std::string head = R"(
nodes:
  - {name: stim, output: 1.0}
ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
  - {name: b, n_neurons: 10, dimensions: 1}
connections:
)";
  EXPECT_NE(
      error(head + "  - {name: c, pre: a, post: b}\n  - {pre: stim, post: c.learning_rule}\n")
          .find(
              "m.yaml:9:23: connections[1].post: connection: connection 'c' has no learning_rule"),
      std::string::npos);
  EXPECT_NE(error(head + "  - {pre: stim, post: d.learning_rule}\n").find("unknown connection 'd'"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: stim, post: b, learning_rule: {pes: {}}}\n")
                .find("connections[0].learning_rule: connection 'c': PES learns decoders, so pre "
                      "must be an ensemble's decoded value"),
            std::string::npos);
  EXPECT_NE(
      error(head + "  - {name: c, pre: a, post: b, learning_rule: {pes: {learning_rate: -1}}}\n")
          .find("connections[0].learning_rule.pes.learning_rate: connection 'c': must be >= 0"),
      std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a, post: b, learning_rule: {stdp: {}}}\n")
                .find("unknown learning rule 'stdp'"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {pre: a, post: b, learning_rule: {pes: {}}}\n").find("needs a name"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a, post: b, learning_rule: {pes: {}}}\n  - {pre: "
                         "stim, post: \"c.learning_rule[0]\"}\n")
                .find("remove the slice"),
            std::string::npos);
  // A weights probe on a connection that does not learn fails at build, naming it.
  const ModelFile f = parse_model_text(
      head + "  - {name: c, pre: a, post: b}\nprobes:\n  - {name: w, target: c}\n", "m.yaml");
  EXPECT_NE(
      error_of([&] { build(f.network, {0.001}); }).find("connection 'c' has no learning rule"),
      std::string::npos);
}

// The C++ API: the same channel built without a model file learns the same way, and an error
// loop without any synapse is an algebraic loop through the learning connection's pre.
TEST(Pes, TheCppApiBuildsLearningConnectionsAndChecksTheirLoops) {
  const auto channel = [](bool synapses) {
    Network net(0);
    Node& stim = net.node("stim", sine_node(0.5, 0.8));
    Node& error = net.node("error", passthrough_node(1));
    Ensemble& pre = net.ensemble("pre", 100, 1);
    Ensemble& post = net.ensemble("post", 100, 1);
    net.connect(stim, pre);
    Connection& learned = net.connect(pre, post)
                              .name("learned")
                              .function(named_function("zero"))
                              .learning_rule(Pes{});
    if (!synapses) learned.synapse(Synapse::none());
    net.connect(post, error).synapse(Synapse::none());
    net.connect(stim, error).transform(Transform::of(-1));
    Connection& to_rule = net.connect(error, learned.learning_rule_input());
    if (!synapses) to_rule.synapse(Synapse::none());
    net.probe("w", learned).sample_every(0.5);
    return net;
  };
  const BuiltModel model = build(channel(true), {0.001});
  ASSERT_NE(model.connections[1].learned(), nullptr);
  EXPECT_EQ(model.connections[4].sink, SinkKind::learning_rule);
  EXPECT_EQ(model.connections[4].sink_index, 1u);
  auto sim = backend("reference").compile(model);
  sim->run_steps(2000);
  ASSERT_EQ(sim->probe_data()[0].samples(), 4u);
  EXPECT_NE(sim->probe_data()[0].at(3, 0), 0.0);
  EXPECT_NE(error_of([&] {
              build(channel(false), {0.001});
            }).find("algebraic loop pre -> post -> error -> pre"),
            std::string::npos);
  // The rule is checked where it is set, whatever way the Pes was made; the name at build.
  Network net(0);
  Ensemble& a = net.ensemble("a", 10, 1);
  Ensemble& b = net.ensemble("b", 10, 1);
  EXPECT_NE(error_of([&] {
              net.connect(a, b).learning_rule(Pes{-1.0, Synapse::lowpass(0.005)});
            }).find("connection 'a -> b'.learning_rule.learning_rate: must be >= 0"),
            std::string::npos);
  net.connections().clear();
  net.connect(a, b).learning_rule(Pes{});
  EXPECT_NE(error_of([&] { build(net, {0.001}); }).find("a learning connection needs a name"),
            std::string::npos);
}

// On both loihi backends the learning synapse runs on the chip, so the channel learns there
// too; the learned value reaches post through the host (two more steps and the host input's
// 5 ms filter), which leaves a larger error than the reference's.
TEST(Pes, LearnsTheChannelOnTheLoihiBackends) {
  const double target_rms = 0.8 / std::sqrt(2.0);
  for (const char* name : {"loihi_float", "loihi"}) {
    SCOPED_TRACE(name);
    const LearningRun frozen =
        run_text(replaced(kChannel, "learning_rate: 1.0e-4", "learning_rate: 0"), 10.0, name);
    EXPECT_NEAR(rms(probe(frozen, "error"), 0, 8.0, 10.0), target_rms, 0.05 * target_rms);
    const LearningRun r = run_text(kChannel, 10.0, name);
    EXPECT_LT(rms(probe(r, "error"), 0, 8.0, 10.0), 0.2 * target_rms);
    EXPECT_EQ(probe(r, "weights").size, 100u);
  }
}

// The chip's rule against Nengo's by hand: with a constant error e0, L_j moves by
// -(kappa dt / n) e0 a_j per step, and the filtered activity a_j sums to neuron j's spike
// count over the run, so after it L_j = -(kappa / n) e0 count_j (less the last spikes' filter
// tail: under 2 % at 100 spikes). The reference matches it that closely. The chip samples its trace
// every 4 steps, which aliases with regular firing (+-20 % per neuron at a constant input), so the
// input varies (a 1 Hz sine) and the float emulator must match within 15 % per neuron and 3 %
// summed. The integer one (7-bit traces, 8-bit weights, stochastic rounding at this small rate) is
// noisy per neuron (+-50 %), so only its sum is held, within 10 %.
TEST(Pes, TheChipsUpdateMatchesNengosRuleByHand) {
  const std::string text = R"(
dt: 0.001
nodes:
  - {name: x, output: {sine: {frequency: 1.0, amplitude: 0.8}}}
  - {name: e, output: 0.5}
  - {name: out, size_in: 1}
ensembles:
  - {name: pre, n_neurons: 20, dimensions: 1}
connections:
  - {pre: x, post: pre}
  - {name: learned, pre: pre, post: out, function: {zero: 1}, learning_rule: {pes: {learning_rate: 1.0e-5}}}
  - {pre: e, post: learned.learning_rule, synapse: null}
probes:
  - {name: w, target: learned, sample_every: 4.0}
  - {name: spikes, target: pre.neurons}
)";
  const double T = 4.0, kappa = 1e-5, e0 = 0.5, n = 20;
  for (const auto& [name, per_neuron, summed] :
       std::vector<std::tuple<std::string, double, double>>{
           {"reference", 0.02, 0.005}, {"loihi_float", 0.15, 0.03}, {"loihi", 0.0, 0.1}}) {
    SCOPED_TRACE(name);
    const LearningRun r = run_text(text, T, name);
    const ProbeData& w = probe(r, "w");
    const ProbeData& spikes = probe(r, "spikes");
    double learned = 0, expected = 0;
    for (std::size_t j = 0; j < 20; ++j) {
      double count = 0;
      for (std::size_t s = 0; s < spikes.samples(); ++s) count += spikes.at(s, j) != 0.0;
      const double predicted = -(kappa / n) * e0 * count;
      learned += w.at(0, j);
      expected += predicted;
      if (per_neuron > 0 && count >= 100) {
        EXPECT_NEAR(w.at(0, j), predicted, per_neuron * std::abs(predicted))
            << "neuron " << j << ", " << count << " spikes";
      }
    }
    ASSERT_LT(expected, 0.0);
    EXPECT_NEAR(learned, expected, summed * std::abs(expected));
  }
}

// What the chip cannot learn is refused, naming the connection and the fix.
TEST(Pes, TheLoihiBackendRefusesWhatTheChipCannotLearn) {
  const auto refusal = [](const std::string& replace_from, const std::string& replace_to) {
    const ModelFile file =
        parse_model_text(replaced(kChannel, replace_from, replace_to), "model.yaml");
    const BuiltModel model = build(file.network, {file.run.dt});
    return error_of([&] { backend("loihi").compile(model); });
  };
  EXPECT_NE(refusal("learning_rate: 1.0e-4}", "learning_rate: 1.0e-4, pre_synapse: {alpha: 0.005}}")
                .find("connection 'learned': PES on the chip needs a Lowpass pre_synapse"),
            std::string::npos);
  EXPECT_NE(refusal("post: post, function: zero", "post: \"post.neurons[0]\", function: zero")
                .find("PES into an ensemble's neurons cannot run on the chip"),
            std::string::npos);
  EXPECT_NE(refusal("learning_rate: 1.0e-4}", "learning_rate: 1.0e-4, pre_synapse: 0.0005}")
                .find("s is below the step 0.001 s, too short for the chip's trace"),
            std::string::npos);
}

double theta_iae(const LearningRun& r) {
  const ProbeData& state = probe(r, "state");
  std::vector<double> theta(state.samples());
  for (std::size_t s = 0; s < state.samples(); ++s) theta[s] = state.at(s, 2);
  return models::control_metrics(state.t, theta, {}, {}).iae;
}

// On the pole 50 % heavier than the design plant, learning lowers theta's IAE over the first
// 3 s, on the reference backend and on the chip; learning rate 0 is the plain spiking LQR
// (the correction stays zero).
TEST(LearningControllers, TheAdaptiveLqrBeatsTheFixedOneOnAMismatchedPlant) {
  const std::string adaptive = read_example("cartpole_adaptive_lqr.yaml");
  const std::string fixed = replaced(adaptive, "learning_rate: 1.0e-3", "learning_rate: 0");
  for (const char* name : {"reference", "loihi"}) {
    SCOPED_TRACE(name);
    const double iae_adaptive = theta_iae(run_text(adaptive, 3.0, name)),
                 iae_fixed = theta_iae(run_text(fixed, 3.0, name));
    EXPECT_LT(iae_adaptive, 0.85 * iae_fixed)
        << "adaptive " << iae_adaptive << ", fixed " << iae_fixed;
  }
}

// After 290 s of learning and 10 s frozen, the imitator alone keeps the pole within 0.02 rad
// and the cart within 0.4 m for the last 60 s (the file's header: 0.014 rad and 0.31 m).
TEST(LearningControllers, TheNeuralImitatorKeepsThePoleUpAfterTheTeacherIsOff) {
  const LearningRun r = run_text(read_example("cartpole_neural_imitator.yaml"), 360.0);
  const ProbeData& state = probe(r, "state");
  std::size_t checked = 0;
  for (std::size_t s = 0; s < state.samples(); ++s) {
    if (state.t[s] < 300.0) continue;
    ++checked;
    ASSERT_LT(std::abs(state.at(s, 2)), 0.02) << "theta at t = " << state.t[s];
    ASSERT_LT(std::abs(state.at(s, 0)), 0.4) << "x at t = " << state.t[s];
  }
  EXPECT_GE(checked, 5999u);
}

}  // namespace
}  // namespace nefsim::frontend
