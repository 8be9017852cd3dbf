// PES on connections from neurons, BCM and Oja: each rule's weight trajectory against a
// transcription of Nengo's step (SimPES, SimBCM, SimOja in nengo/builder/learning_rules.py)
// applied to the activities the run recorded, with Nengo's timing; what the rules accept and
// the errors naming the connection and the field; the chip's refusals; an allocation-free
// step. tests/python/test_learning_rules.py runs the same rules against Nengo itself.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "error_of.hpp"
#include "model_runs.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim::frontend {
namespace {

using nefsim::parse_model_text;
using test::error_of;

constexpr double kDt = 0.001;
constexpr std::size_t kSteps = 300;

// Rate neurons (so the recorded outputs are every neuron's every step), a pre driven by a sine
// and a post by a constant, and the learning connection pre.neurons[1:5] -> post.neurons[0:3]
// with `rule`; PES gets a 3-value error (one per post neuron).
std::string tiny_model(const std::string& rule, bool error) {
  std::string text = R"(
dt: 0.001
seed: 4
nodes:
  - {name: x, output: {sine: {frequency: 3.0, amplitude: 0.8}}}
  - {name: y, output: 0.4}
  - {name: e, output: {sine: {frequency: 5.0, amplitude: 1.0}}}
ensembles:
  - {name: pre, n_neurons: 6, dimensions: 1, neuron: {type: lif_rate}}
  - {name: post, n_neurons: 4, dimensions: 1, neuron: {type: lif_rate}}
connections:
  - {pre: x, post: pre, synapse: null}
  - {pre: y, post: post, synapse: null}
  - name: learned
    pre: "pre.neurons[1:5]"
    post: "post.neurons[0:3]"
    transform: [[0.02, -0.01, 0.03, 0.0], [0.01, 0.02, -0.02, 0.01], [-0.03, 0.0, 0.01, 0.02]]
    learning_rule: )" +
                     rule + "\n";
  if (error)
    text += "  - {pre: e, post: learned.learning_rule, transform: [[1.0], [-0.5], [0.25]]}\n";
  text += R"(probes:
  - {name: w, target: learned}
  - {name: pre_out, target: pre.neurons}
  - {name: post_out, target: post.neurons}
)";
  return text;
}

// A rule's synapse as Nengo builds it (in "set" mode): `value()` is the filter's output up to
// and including this step's input (or, with no synapse, the input itself).
struct Filtered {
  std::optional<double> tau;
  std::vector<double> y, last;
  Filtered(std::optional<double> t, std::size_t n) : tau(t), y(n, 0.0), last(n, 0.0) {}
  void input(const std::vector<double>& x) {
    last = x;
    if (!tau) return;
    const double a = std::exp(-kDt / *tau);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = a * y[i] + (1 - a) * last[i];
  }
  const std::vector<double>& value() const { return tau ? y : last; }
};

std::vector<double> row_of(const ProbeData& p, std::size_t s) {
  std::vector<double> v(p.size);
  for (std::size_t j = 0; j < p.size; ++j) v[j] = p.at(s, j);
  return v;
}

struct Expected {
  enum { pes, bcm, oja } rule;
  double rate;
  std::optional<double> pre_tau, post_tau, theta_tau;
  double beta = 1.0;
};

// Nengo's steps on the recorded activities. Step k (1-based) probes W before its delta:
// W_k = W_0 + sum_{i<k} delta_i, delta_i from step i's error and the filters' values with
// step i's outputs.
void expect_trajectory(const test::ModelRun& r, const Expected& x) {
  const ProbeData& w = test::probe_named(*r.sim, "w");
  const ProbeData& pre_out = test::probe_named(*r.sim, "pre_out");
  const ProbeData& post_out = test::probe_named(*r.sim, "post_out");
  const std::size_t rows = 3, cols = 4, pre_first = 1;
  ASSERT_EQ(w.size, rows * cols);
  ASSERT_EQ(w.samples(), kSteps);
  std::vector<double> W = row_of(w, 0);  // the transform: nothing learned before step 1
  EXPECT_DOUBLE_EQ(W[0], 0.02);
  EXPECT_DOUBLE_EQ(W[11], 0.02);
  Filtered pre(x.pre_tau, 6), post(x.post_tau, 4), theta(x.theta_tau, 4);
  double moved = 0, scale = 0;
  for (std::size_t k = 0; k < kSteps; ++k) {
    for (std::size_t j = 0; j < W.size(); ++j) {
      ASSERT_NEAR(w.at(k, j), W[j], 1e-12 + 1e-9 * std::abs(W[j]))
          << "step " << k + 1 << ", weight " << j;
      moved = std::max(moved, std::abs(W[j] - w.at(0, j)));
      scale = std::max(scale, std::abs(W[j]));
    }
    pre.input(row_of(pre_out, k));
    post.input(row_of(post_out, k));
    theta.input(row_of(post_out, k));
    const std::vector<double>&a = pre.value(), &p = post.value(), &th = theta.value();
    // The error visible at step k: its source's value at t = (k+1) dt (no synapse).
    const double t = static_cast<double>(k + 1) * kDt;
    const double e0 = std::sin(2 * M_PI * 5.0 * t), e[3] = {e0, -0.5 * e0, 0.25 * e0};
    for (std::size_t i = 0; i < rows; ++i) {
      for (std::size_t j = 0; j < cols; ++j) {
        double& wij = W[i * cols + j];
        const double aj = a[pre_first + j];
        switch (x.rule) {
          case Expected::pes: wij += -x.rate * kDt / cols * e[i] * aj; break;
          case Expected::bcm: wij += x.rate * kDt * p[i] * (p[i] - th[i]) * aj; break;
          case Expected::oja: wij += x.rate * kDt * (p[i] * aj - x.beta * p[i] * p[i] * wij); break;
        }
      }
    }
  }
  EXPECT_GT(moved, 1e-3 * scale) << "the weights should learn";
}

test::ModelRun run(const std::string& text) {
  return test::run_model(parse_model_text(text, "m.yaml"), kSteps * kDt);
}

// The error here has no synapse: it is read the step it is computed.
std::string pes_model(const std::string& rule) {
  std::string text = tiny_model(rule, true);
  const std::string from = "transform: [[1.0], [-0.5], [0.25]]}";
  text.replace(text.find(from), from.size(), from.substr(0, from.size() - 1) + ", synapse: null}");
  return text;
}

TEST(PesFromNeurons, FollowsNengosStepWithAPreSynapse) {
  expect_trajectory(run(pes_model("{pes: {learning_rate: 1.0e-3, pre_synapse: 0.01}}")),
                    {Expected::pes, 1e-3, 0.01, std::nullopt, std::nullopt});
}

TEST(PesFromNeurons, FollowsNengosStepWithoutAPreSynapse) {
  expect_trajectory(run(pes_model("{pes: {learning_rate: 1.0e-3, pre_synapse: null}}")),
                    {Expected::pes, 1e-3, std::nullopt, std::nullopt, std::nullopt});
}

TEST(Bcm, FollowsNengosStep) {
  expect_trajectory(run(tiny_model("{bcm: {learning_rate: 1.0e-7, theta_synapse: 0.05}}", false)),
                    {Expected::bcm, 1e-7, 0.005, 0.005, 0.05});
  expect_trajectory(
      run(tiny_model("{bcm: {learning_rate: 1.0e-7, pre_synapse: null, post_synapse: 0.002, "
                     "theta_synapse: 0.02}}",
                     false)),
      {Expected::bcm, 1e-7, std::nullopt, 0.002, 0.02});
}

TEST(Oja, FollowsNengosStep) {
  expect_trajectory(run(tiny_model("{oja: {learning_rate: 1.0e-6}}", false)),
                    {Expected::oja, 1e-6, 0.005, 0.005, std::nullopt, 1.0});
  expect_trajectory(
      run(tiny_model("{oja: {learning_rate: 1.0e-6, beta: 0.5, pre_synapse: 0.01, post_synapse: "
                     "null}}",
                     false)),
      {Expected::oja, 1e-6, 0.01, std::nullopt, std::nullopt, 0.5});
}

TEST(LearningRules, DefaultsAreNengos) {
  const Bcm bcm = Bcm::make(1e-9, Synapse::lowpass(0.01), std::nullopt, Synapse::lowpass(1.0));
  EXPECT_EQ(bcm.post_synapse, Synapse::lowpass(0.01));  // unset: the pre_synapse
  const Bcm b;
  EXPECT_EQ(b.learning_rate, 1e-9);
  EXPECT_EQ(b.theta_synapse, Synapse::lowpass(1.0));
  const Oja o;
  EXPECT_EQ(o.learning_rate, 1e-6);
  EXPECT_EQ(o.beta, 1.0);
  EXPECT_EQ(o.pre_synapse, Synapse::lowpass(0.005));
  EXPECT_EQ(Oja::make(1e-6, Synapse::none(), std::nullopt, 1.0).post_synapse, Synapse::none());
  // The model file's defaults are the same.
  const ModelFile f = parse_model_text(tiny_model("{bcm: {}}", false), "m.yaml");
  const auto& rule = *f.network.connections()[2].learning_rule();
  ASSERT_TRUE(std::holds_alternative<Bcm>(rule));
  EXPECT_EQ(describe(rule), b.describe());
  EXPECT_EQ(describe(*parse_model_text(tiny_model("{oja: null}", false), "m.yaml")
                          .network.connections()[2]
                          .learning_rule()),
            o.describe());
}

// The built record: the matrix is the transform (post slice x pre slice), the columns the pre
// slice, the rows the post neurons; the weights probe records rows x columns.
TEST(LearningRules, NeuronConnectionsLearnTheirTransform) {
  const ModelFile f = parse_model_text(tiny_model("{oja: {}}", false), "m.yaml");
  const BuiltModel m = build(f.network, {kDt});
  const LearnedConnection* l = m.connections[2].learned();
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->decoded(), nullptr);
  EXPECT_EQ(m.connections[2].decoded(), nullptr);
  EXPECT_EQ(l->ensemble(), 0u);
  EXPECT_EQ(m.connections[2].pre_ensemble(), std::optional<std::size_t>(0));
  EXPECT_EQ(l->columns, (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(l->rows, (std::vector<std::size_t>{0, 1, 2}));
  ASSERT_EQ(l->initial.rows(), 3);
  ASSERT_EQ(l->initial.cols(), 4);
  EXPECT_EQ(l->initial(2, 0), -0.03);
  for (std::size_t r = 0; r < 3; ++r)
    EXPECT_EQ(l->row_scale[static_cast<Eigen::Index>(r)],
              m.ensembles[1].gain[static_cast<Eigen::Index>(r)]);
  EXPECT_EQ(m.probes[0].size, 12u);
}

// PES from neurons into an ensemble: the error has the post's dimensions; the learned value
// reaches the post like any neuron connection's (the same output as an unlearned copy while
// the learning rate is 0).
TEST(PesFromNeurons, IntoAnEnsembleDeliversLikeTheTransform) {
  const std::string text = R"(
dt: 0.001
nodes:
  - {name: x, output: {sine: {frequency: 2.0}}}
  - {name: e, output: [0.1, -0.2]}
  - {name: out_a, size_in: 2}
  - {name: out_b, size_in: 2}
ensembles:
  - {name: pre, n_neurons: 8, dimensions: 1}
connections:
  - {pre: x, post: pre}
  - {name: learned, pre: "pre.neurons[2:6]", post: out_a, transform: [[0.001, 0.002, -0.001, 0.0], [0.0, 0.001, 0.001, -0.002]], learning_rule: {pes: {learning_rate: 0}}}
  - {pre: "pre.neurons[2:6]", post: out_b, transform: [[0.001, 0.002, -0.001, 0.0], [0.0, 0.001, 0.001, -0.002]]}
  - {pre: e, post: learned.learning_rule}
probes:
  - {name: a, target: out_a}
  - {name: b, target: out_b}
  - {name: w, target: learned}
)";
  const test::ModelRun r = run(text);
  const ProbeData &a = test::probe_named(*r.sim, "a"), &b = test::probe_named(*r.sim, "b");
  EXPECT_EQ(a.values, b.values);
  double sum = 0;
  for (double v : a.values) sum += std::abs(v);
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(test::probe_named(*r.sim, "w").size, 8u);
}

TEST(LearningRules, BadInputNamesTheConnectionAndTheField) {
  const auto error = [](const std::string& text) {
    return error_of([&] {
      const ModelFile f = parse_model_text(text, "m.yaml");
      build(f.network, {0.001});
    });
  };
  const std::string head = R"(
nodes:
  - {name: stim, output: 1.0}
ensembles:
  - {name: a, n_neurons: 10, dimensions: 1}
  - {name: b, n_neurons: 10, dimensions: 1}
connections:
)";
  EXPECT_NE(error(head + "  - {name: c, pre: a, post: b.neurons, transform: 1.0, learning_rule: "
                         "{bcm: {}}}\n")
                .find("connections[0].learning_rule: connection 'c': BCM learns "
                      "neuron-to-neuron weights, so pre must be an ensemble's neurons (got 'a')"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a.neurons, post: b, transform: 0.0, learning_rule: "
                         "{oja: {}}}\n")
                .find("connection 'c': Oja learns neuron-to-neuron weights, so post must be an "
                      "ensemble's neurons (got 'b')"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a.neurons, post: b.neurons, learning_rule: {oja: "
                         "{beta: -1}}}\n")
                .find("connections[0].learning_rule.oja.beta: connection 'c': must be >= 0"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a.neurons, post: b.neurons, learning_rule: {bcm: "
                         "{learning_rate: -1.0e-9}}}\n")
                .find("connections[0].learning_rule.bcm.learning_rate: connection 'c': must be"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a.neurons, post: b.neurons, learning_rule: {bcm: "
                         "{beta: 1}}}\n")
                .find("beta"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a.neurons, post: b.neurons, learning_rule: {oja: "
                         "{}}}\n  - {pre: stim, post: c.learning_rule}\n")
                .find("connection 'c' learns with Oja, which takes no error (only PES and "
                      "Voja have an input)"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: a.neurons, post: b.neurons, learning_rule: {stdp: "
                         "{}}}\n")
                .find("unknown learning rule 'stdp'"),
            std::string::npos);
  // A weights probe of a learning connection from neurons records post x the pre slice.
  const ModelFile f = parse_model_text(
      head +
          "  - {name: c, pre: \"a.neurons[0:4]\", post: b, transform: [[1, 2, 3, 4]], "
          "learning_rule: {pes: {}}}\nprobes:\n  - {name: w, target: c}\n",
      "m.yaml");
  EXPECT_EQ(build(f.network, {0.001}).probes[0].size, 4u);
  // The C++ API checks the ends where the rule is set.
  Network net(0);
  Ensemble& a = net.ensemble("a", 10, 1);
  Ensemble& b = net.ensemble("b", 10, 1);
  EXPECT_NE(error_of([&] { net.connect(a, b.neurons()).learning_rule(Bcm{}); })
                .find("connection 'a -> b.neurons'.learning_rule: BCM learns neuron-to-neuron "
                      "weights, so pre must be an ensemble's neurons (got 'a')"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              net.connect(a.neurons(), b.neurons()).learning_rule(Oja{1e-6, -2.0});
            }).find("connection 'a.neurons -> b.neurons'.learning_rule.beta: must be >= 0"),
            std::string::npos);
  net.connections().clear();
  net.connect(a.neurons(), b.neurons()).name("ok").learning_rule(Oja{});
  EXPECT_NO_THROW(build(net, {0.001}));
}

// The chip learns PES on decoded connections only; anything else is refused by name.
TEST(LearningRules, TheLoihiBackendRefusesWhatItCannotMap) {
  const auto refusal = [](const std::string& text) {
    const ModelFile f = parse_model_text(text, "m.yaml");
    const BuiltModel model = build(f.network, {0.001});
    return error_of([&] { backend("loihi").compile(model); });
  };
  EXPECT_NE(refusal(tiny_model("{bcm: {}}", false))
                .find("loihi: connection 'learned': BCM cannot run on the chip"),
            std::string::npos);
  EXPECT_NE(refusal(tiny_model("{oja: {}}", false))
                .find("loihi: connection 'learned': Oja cannot run on the chip"),
            std::string::npos);
  EXPECT_NE(refusal(pes_model("{pes: {}}"))
                .find("loihi: connection 'learned': PES from an ensemble's neurons cannot run "
                      "on the chip"),
            std::string::npos);
}

// Voja: the post's scaled encoders E against Nengo's SimVoja transcribed over the recorded
// outputs; the ensemble's input x is a node's value straight (no synapse), known exactly.
std::string voja_model(const std::string& rule, const std::string& signal) {
  std::string text = R"(
dt: 0.001
nodes:
  - {name: x, output: [0.6, -0.3]}
  - {name: s, output: )" +
                     signal + R"(}
ensembles:
  - {name: b, n_neurons: 5, dimensions: 2, radius: 1.5, neuron: {type: lif_rate}}
connections:
  - {name: c, pre: x, post: b, synapse: null, learning_rule: )" +
                     rule + R"(}
  - {pre: s, post: c.learning_rule, synapse: null}
probes:
  - {name: e, target: c}
  - {name: out, target: b.neurons}
)";
  return text;
}

TEST(Voja, FollowsNengosStep) {
  for (const auto& [signal, s] : {std::pair<std::string, double>{"0.0", 1.0}, {"-0.4", 0.6}}) {
    SCOPED_TRACE(signal);
    const test::ModelRun r =
        run(voja_model("{voja: {learning_rate: 2.0e-3, post_synapse: 0.01}}", signal));
    const BuiltEnsemble& b = r.model.ensembles[0];
    const ProbeData& e = test::probe_named(*r.sim, "e");
    const ProbeData& out = test::probe_named(*r.sim, "out");
    ASSERT_EQ(e.size, 10u);
    Eigen::MatrixXd E = b.scaled_encoders;
    Filtered p(0.01, 5);
    const double x[2] = {0.6, -0.3}, alpha = 2e-3 * kDt;
    double moved = 0;
    for (std::size_t k = 0; k < kSteps; ++k) {
      for (Eigen::Index i = 0; i < 5; ++i)
        for (Eigen::Index j = 0; j < 2; ++j) {
          const double got = e.at(k, static_cast<std::size_t>(i * 2 + j));
          ASSERT_NEAR(got, E(i, j), 1e-12 + 1e-9 * std::abs(E(i, j)))
              << "step " << k + 1 << ", neuron " << i << ", dim " << j;
          moved = std::max(moved, std::abs(got - b.scaled_encoders(i, j)));
        }
      p.input(row_of(out, k));
      for (Eigen::Index i = 0; i < 5; ++i)
        for (Eigen::Index j = 0; j < 2; ++j) {
          const double pi = p.value()[static_cast<std::size_t>(i)];
          E(i, j) += alpha * s * (b.gain[i] / 1.5 * pi * x[j] - pi * E(i, j));
        }
    }
    EXPECT_GT(moved, 1e-3);
  }
  // A learning signal of -1 turns learning off: the encoders stay the built ones.
  const test::ModelRun off = run(voja_model("{voja: {}}", "-1.0"));
  const ProbeData& e = test::probe_named(*off.sim, "e");
  for (std::size_t j = 0; j < 10; ++j)
    EXPECT_EQ(e.at(kSteps - 1, j),
              off.model.ensembles[0].scaled_encoders(static_cast<Eigen::Index>(j / 2),
                                                     static_cast<Eigen::Index>(j % 2)));
}

TEST(Voja, BadInputNamesTheConnection) {
  const auto error = [](const std::string& text) {
    return error_of([&] {
      const ModelFile f = parse_model_text(text, "m.yaml");
      build(f.network, {0.001});
    });
  };
  const std::string head = R"(
nodes:
  - {name: stim, output: [1.0, 0.0]}
ensembles:
  - {name: b, n_neurons: 10, dimensions: 2}
connections:
)";
  EXPECT_NE(error(head + "  - {name: c, pre: stim, post: b.neurons, transform: [[1, 0]], "
                         "learning_rule: {voja: {}}}\n")
                .find("connections[0].learning_rule: connection 'c': Voja learns the post "
                      "ensemble's encoders, so post must be an ensemble (got 'b.neurons')"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: stim, post: \"b[0]\", transform: [[1, 0]], "
                         "learning_rule: {voja: {}}}\n")
                .find("connection 'c': Voja learns all of the post ensemble's encoders; remove "
                      "the post slice ('b[0]')"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: stim, post: b, learning_rule: {voja: "
                         "{learning_rate: -1}}}\n")
                .find("connections[0].learning_rule.voja.learning_rate: connection 'c': must be"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: stim, post: b, learning_rule: {voja: {}}}\n"
                         "  - {name: d, pre: stim, post: b, learning_rule: {voja: {}}}\n")
                .find("connection 'd': ensemble 'b' already learns its encoders by Voja on "
                      "connection 'c'"),
            std::string::npos);
  EXPECT_NE(error(head + "  - {name: c, pre: stim, post: b, learning_rule: {voja: {}}}\n"
                         "  - {pre: stim, post: c.learning_rule}\n")
                .find("dimension mismatch"),
            std::string::npos);
  const ModelFile f = parse_model_text(
      head + "  - {name: c, pre: stim, post: b, learning_rule: {voja: {}}}\n", "m.yaml");
  const BuiltModel model = build(f.network, {0.001});
  EXPECT_NE(error_of([&] {
              backend("loihi").compile(model);
            }).find("loihi: connection 'c': Voja cannot run on the chip"),
            std::string::npos);
}

// Learning steps allocate nothing: a run's allocations (probe storage and its checks) do not
// grow with its steps.
TEST(LearningRules, StepsAllocateNothing) {
  for (const std::string& rule : {std::string("{bcm: {}}"), std::string("{oja: {}}")}) {
    SCOPED_TRACE(rule);
    std::string text = tiny_model(rule, false);
    text = text.substr(0, text.find("probes:"));
    const ModelFile f = parse_model_text(text, "m.yaml");
    const BuiltModel model = build(f.network, {0.001});
    auto sim = backend("reference").compile(model);
    sim->run_steps(5);
    const long before = test::allocations();
    sim->run_steps(10);
    const long ten = test::allocations() - before;
    sim->run_steps(500);
    EXPECT_EQ(test::allocations() - before - ten, ten);
  }
  for (std::string text : {pes_model("{pes: {}}"), voja_model("{voja: {}}", "0.5")}) {
    text = text.substr(0, text.find("probes:"));
    const BuiltModel model = build(parse_model_text(text, "m.yaml").network, {0.001});
    auto sim = backend("reference").compile(model);
    sim->run_steps(5);
    const long before = test::allocations();
    sim->run_steps(10);
    const long ten = test::allocations() - before;
    sim->run_steps(500);
    EXPECT_EQ(test::allocations() - before - ten, ten);
  }
}

}  // namespace
}  // namespace nefsim::frontend
