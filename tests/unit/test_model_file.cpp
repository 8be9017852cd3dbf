// The YAML model-file loader: a valid file becomes the expected Network, and every kind of
// mistake gives a ModelFileError at the right "file:line:col: path". Line and column numbers
// below are counted by hand from the test texts (both 1-based).

#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace nefsim::frontend {
namespace {

// The model files with nefsim's shipped node models.
using nefsim::load_model_file;
using nefsim::parse_model_text;

const char* const kCommunicationChannel = R"(seed: 1
dt: 0.001
duration: 10.0
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 1.0}}}
ensembles:
  - name: a
    n_neurons: 100
    dimensions: 1
    neuron: {type: lif, tau_rc: 0.02, tau_ref: 0.002}
    max_rates: {uniform: [200, 400]}
    intercepts: {uniform: [-1, 1]}
  - {name: b, n_neurons: 100, dimensions: 1}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: b, synapse: 0.005}
probes:
  - {name: stim, target: stim}
  - {name: b, target: b, synapse: 0.01}
  - {name: a_spikes, target: a.neurons, attr: spikes}
)";

ModelFile parse(const std::string& text) { return parse_model_text(text, "m.yaml"); }

/// Parses `text` expecting a ModelFileError at line:col with `path`, whose message
/// contains `fragment`.
void expect_error(const std::string& text, int line, int col, const std::string& path,
                  const std::string& fragment) {
  try {
    parse(text);
    ADD_FAILURE() << "no error; expected one at " << line << ":" << col << " " << path;
  } catch (const ModelFileError& e) {
    const std::string what = e.what();
    const std::string where = "m.yaml:" + std::to_string(line) + ":" + std::to_string(col) + ": ";
    EXPECT_EQ(what.rfind(where + (path.empty() ? "" : path + ": "), 0), 0u) << what;
    EXPECT_EQ(e.file(), "m.yaml");
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_EQ(e.col(), col) << what;
    EXPECT_EQ(e.path(), path) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what << "\n  lacks: " << fragment;
  }
}

/// An ensemble, a node and a connection between them, followed by `rest`.
std::string with_objects(const std::string& rest) {
  return "nodes:\n"
         "  - {name: stim, output: 0.5}\n"
         "ensembles:\n"
         "  - {name: a, n_neurons: 10, dimensions: 2}\n"
         "  - {name: b, n_neurons: 10, dimensions: 1}\n" +
         rest;
}

// ------------------------------------------------------------------------- valid files

TEST(ModelFile, CommunicationChannelParses) {
  const ModelFile m = parse(kCommunicationChannel);
  const Network& net = m.network;
  EXPECT_EQ(m.path, "m.yaml");
  EXPECT_EQ(net.seed(), 1u);
  EXPECT_DOUBLE_EQ(m.run.dt, 0.001);
  ASSERT_TRUE(m.run.duration.has_value());
  EXPECT_DOUBLE_EQ(*m.run.duration, 10.0);
  ASSERT_EQ(net.nodes().size(), 1u);
  ASSERT_EQ(net.ensembles().size(), 2u);
  ASSERT_EQ(net.connections().size(), 2u);
  ASSERT_EQ(net.probes().size(), 3u);

  const Node& stim = net.nodes()[0];
  EXPECT_EQ(stim.name(), "stim");
  EXPECT_EQ(stim.size_in(), 0u);
  EXPECT_EQ(stim.size_out(), 1u);
  EXPECT_EQ(stim.location().line, 5);
  EXPECT_EQ(stim.location().col, 5);
  EXPECT_EQ(stim.location().path, "nodes[0]");

  const Ensemble& a = net.ensembles()[0];
  EXPECT_EQ(a.name(), "a");
  EXPECT_EQ(a.n_neurons(), 100u);
  EXPECT_EQ(a.dimensions(), 1u);
  const auto* lif = dynamic_cast<const Lif*>(a.neuron().get());
  ASSERT_NE(lif, nullptr);
  EXPECT_DOUBLE_EQ(lif->tau_rc(), 0.02);
  EXPECT_DOUBLE_EQ(lif->tau_ref(), 0.002);
  const auto* rates = dynamic_cast<const Uniform*>(a.max_rates().get());
  ASSERT_NE(rates, nullptr);
  EXPECT_DOUBLE_EQ(rates->low(), 200);
  EXPECT_DOUBLE_EQ(rates->high(), 400);
  const auto* intercepts = dynamic_cast<const Uniform*>(a.intercepts().get());
  ASSERT_NE(intercepts, nullptr);
  EXPECT_DOUBLE_EQ(intercepts->low(), -1);
  EXPECT_DOUBLE_EQ(intercepts->high(), 1);
  EXPECT_EQ(a.location().file, "m.yaml");
  EXPECT_EQ(a.location().line, 7);
  EXPECT_EQ(a.location().col, 5);
  EXPECT_EQ(a.location().path, "ensembles[0]");

  const Ensemble& b = net.ensembles()[1];
  EXPECT_EQ(b.name(), "b");
  EXPECT_DOUBLE_EQ(b.radius(), 1.0);
  EXPECT_FALSE(b.seed().has_value());
  EXPECT_NE(dynamic_cast<const Lif*>(b.neuron().get()), nullptr);

  const Connection& c0 = net.connections()[0];
  EXPECT_EQ(c0.pre().kind, Endpoint::Kind::node);
  EXPECT_EQ(c0.pre().name, "stim");
  EXPECT_EQ(c0.post().kind, Endpoint::Kind::ensemble);
  EXPECT_EQ(c0.post().name, "a");
  EXPECT_TRUE(c0.post().slice.all());
  EXPECT_EQ(c0.synapse(), Synapse::lowpass(0.005));  // the default
  EXPECT_EQ(c0.transform().kind, Transform::Kind::scalar);
  EXPECT_DOUBLE_EQ(c0.transform().scalar, 1.0);
  EXPECT_TRUE(c0.function().empty());
  EXPECT_EQ(c0.delay_steps(), 0u);
  EXPECT_EQ(c0.label(), "stim -> a");

  const Connection& c1 = net.connections()[1];
  EXPECT_EQ(c1.pre().kind, Endpoint::Kind::ensemble);
  EXPECT_EQ(c1.post().name, "b");
  EXPECT_EQ(c1.synapse(), Synapse::lowpass(0.005));
  EXPECT_EQ(c1.location().line, 16);
  EXPECT_EQ(c1.location().col, 5);
  EXPECT_EQ(c1.location().path, "connections[1]");

  const Probe& p_stim = net.probes()[0];
  EXPECT_EQ(p_stim.name(), "stim");
  EXPECT_EQ(p_stim.target().kind, Endpoint::Kind::node);
  EXPECT_EQ(p_stim.attr(), Probe::Attr::output);
  EXPECT_TRUE(p_stim.synapse().is_none());  // probes are unfiltered by default
  EXPECT_FALSE(p_stim.sample_every().has_value());
  const Probe& p_b = net.probes()[1];
  EXPECT_EQ(p_b.attr(), Probe::Attr::decoded);
  EXPECT_EQ(p_b.synapse(), Synapse::lowpass(0.01));
  const Probe& p_spikes = net.probes()[2];
  EXPECT_EQ(p_spikes.target().kind, Endpoint::Kind::neurons);
  EXPECT_EQ(p_spikes.target().name, "a");
  EXPECT_EQ(p_spikes.attr(), Probe::Attr::spikes);
  EXPECT_EQ(p_spikes.location().path, "probes[2]");
  EXPECT_EQ(p_spikes.location().line, 20);
}

TEST(ModelFile, ExampleFileMatchesAndLoads) {
  const std::string path = std::string(NEFSIM_SOURCE_DIR) + "/examples/communication_channel.yaml";
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, kCommunicationChannel);
  const ModelFile m = load_model_file(path);
  EXPECT_EQ(m.path, path);
  EXPECT_EQ(m.network.ensembles().size(), 2u);
  EXPECT_EQ(m.network.ensembles()[0].location().file, path);
}

TEST(ModelFile, DefaultsWhenKeysAreOmitted) {
  const ModelFile m = parse("ensembles:\n  - {name: a, n_neurons: 5, dimensions: 3}\n");
  EXPECT_EQ(m.network.seed(), 0u);
  EXPECT_DOUBLE_EQ(m.run.dt, 0.001);
  EXPECT_FALSE(m.run.duration.has_value());
  EXPECT_TRUE(m.network.nodes().empty());
  EXPECT_TRUE(m.network.connections().empty());
  // An empty section is an empty list.
  EXPECT_TRUE(parse("ensembles:\n  - {name: a, n_neurons: 5, dimensions: 3}\nprobes:\n")
                  .network.probes()
                  .empty());
}

TEST(ModelFile, NodeOutputs) {
  const ModelFile m = parse(R"(nodes:
  - {name: c, output: 0.5}
  - {name: v, output: [0.1, 0.2]}
  - {name: s, output: {step: {time: 0.5, before: 0, after: 2}}}
  - {name: p, size_in: 2}
  - {name: f, size_in: 3, output: {function: product}}
  - {name: g, size_in: 2, output: {function: square}}
  - {name: w, output: {sine: {frequency: 2, amplitude: 3, phase: 0.5, offset: 1}}}
)");
  const auto& nodes = m.network.nodes();
  ASSERT_EQ(nodes.size(), 7u);
  const auto out = [&](std::size_t i, double t, std::vector<double> in = {}) {
    auto model = nodes[i].model()->clone();
    std::vector<double> y(model->size_out());
    model->output(t, in, y);
    return y;
  };
  EXPECT_EQ(nodes[0].size_out(), 1u);
  EXPECT_EQ(out(0, 0.0), std::vector<double>{0.5});
  EXPECT_EQ(out(1, 0.0), (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(out(2, 0.4), std::vector<double>{0.0});
  EXPECT_EQ(out(2, 0.6), std::vector<double>{2.0});
  EXPECT_EQ(nodes[3].size_in(), 2u);
  EXPECT_EQ(out(3, 0.0, {1, 2}), (std::vector<double>{1, 2}));
  EXPECT_EQ(nodes[4].size_in(), 3u);
  EXPECT_EQ(nodes[4].size_out(), 1u);
  EXPECT_EQ(out(4, 0.0, {2, 3, 4}), std::vector<double>{24});
  EXPECT_EQ(out(5, 0.0, {2, 3}), (std::vector<double>{4, 9}));
  EXPECT_NEAR(out(6, 0.0)[0], 3 * std::sin(0.5) + 1, 1e-12);
}

TEST(ModelFile, EnsembleOptionsAndDistributions) {
  const ModelFile m = parse(R"(ensembles:
  - name: a
    n_neurons: 3
    dimensions: 1
    radius: 2.5
    neuron: rectified_linear
    max_rates: {gaussian: {mean: 300, std: 10}}
    intercepts: {linspace: [-0.5, 0.5]}
    encoders: [[1], [-1], [1]]
    eval_points: {uniform_hypersphere: {surface: false}}
    n_eval_points: 750
    seed: 3
  - name: b
    n_neurons: 2
    dimensions: 2
    neuron: {type: lif_rate, tau_rc: 0.05}
    max_rates: [100, 200]
    intercepts: 0.1
    encoders: {choice: {options: [[1, 0], [0, 1]], weights: [1, 3]}}
    eval_points: {uniform: {low: -1, high: 1}}
  - name: c
    n_neurons: 2
    dimensions: 1
    encoders: {choice: [1, -1]}
    eval_points: {gaussian: [0, 0.5]}
)");
  const auto& ens = m.network.ensembles();
  ASSERT_EQ(ens.size(), 3u);
  const Ensemble& a = ens[0];
  EXPECT_DOUBLE_EQ(a.radius(), 2.5);
  EXPECT_EQ(a.neuron()->name(), "rectified_linear");
  EXPECT_NE(dynamic_cast<const Gaussian*>(a.max_rates().get()), nullptr);
  EXPECT_NE(dynamic_cast<const LinSpace*>(a.intercepts().get()), nullptr);
  const auto* enc = dynamic_cast<const Samples*>(a.encoders().get());
  ASSERT_NE(enc, nullptr);
  EXPECT_EQ(enc->values(), (Eigen::MatrixXd(3, 1) << 1, -1, 1).finished());
  const auto* ev = dynamic_cast<const UniformHypersphere*>(a.eval_points().get());
  ASSERT_NE(ev, nullptr);
  EXPECT_FALSE(ev->surface());
  EXPECT_EQ(a.n_eval_points(), 750u);
  EXPECT_EQ(a.seed(), std::optional<std::uint64_t>(3));

  const Ensemble& b = ens[1];
  EXPECT_EQ(b.neuron()->name(), "lif_rate");
  EXPECT_DOUBLE_EQ(b.neuron()->params().at("tau_rc"), 0.05);
  EXPECT_DOUBLE_EQ(b.neuron()->params().at("tau_ref"), 0.002);  // unset parameters keep defaults
  const auto* rates = dynamic_cast<const Samples*>(b.max_rates().get());
  ASSERT_NE(rates, nullptr);
  EXPECT_EQ(rates->values(), (Eigen::MatrixXd(2, 1) << 100, 200).finished());
  const auto* icpt = dynamic_cast<const Samples*>(b.intercepts().get());
  ASSERT_NE(icpt, nullptr);
  EXPECT_EQ(icpt->values(), Eigen::MatrixXd::Constant(1, 1, 0.1));
  EXPECT_NE(dynamic_cast<const Choice*>(b.encoders().get()), nullptr);
  const auto* uni = dynamic_cast<const Uniform*>(b.eval_points().get());
  ASSERT_NE(uni, nullptr);
  EXPECT_DOUBLE_EQ(uni->low(), -1);

  EXPECT_NE(dynamic_cast<const Choice*>(ens[2].encoders().get()), nullptr);
  EXPECT_NE(dynamic_cast<const Gaussian*>(ens[2].eval_points().get()), nullptr);
}

// A rate-to-spike type names its base as a neuron type of its own; initial_state maps the
// type's state variables to distributions.
TEST(ModelFile, WrappedNeuronAndInitialState) {
  const ModelFile m = parse(R"(ensembles:
  - name: a
    n_neurons: 2
    dimensions: 1
    neuron: {type: regular_spiking, base: {type: tanh, tau_ref: 0.002}, amplitude: 0.5}
    initial_state: {voltage: [0.25, 0.5]}
  - name: b
    n_neurons: 3
    dimensions: 1
    neuron: {type: poisson_spiking, base: lif_rate}
  - name: c
    n_neurons: 3
    dimensions: 1
    initial_state: {voltage: {uniform: [0, 0.5]}, refractory_time: 0.001}
)");
  const auto& ens = m.network.ensembles();
  EXPECT_EQ(ens[0].neuron()->describe(), "regular_spiking(tanh(tau_ref=0.002), amplitude=0.5)");
  const auto* v = dynamic_cast<const Samples*>(ens[0].initial_state().at("voltage").get());
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->values(), (Eigen::MatrixXd(2, 1) << 0.25, 0.5).finished());
  EXPECT_EQ(ens[1].neuron()->describe(),
            "poisson_spiking(lif_rate(amplitude=1, tau_rc=0.02, tau_ref=0.002), amplitude=1)");
  EXPECT_NE(dynamic_cast<const Uniform*>(ens[2].initial_state().at("voltage").get()), nullptr);
  EXPECT_EQ(ens[2].initial_state().size(), 2u);
}

TEST(ModelFileErrors, WrappedNeuronAndInitialState) {
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, neuron: {type: "
      "regular_spiking}}\n",
      2, 52, "ensembles[0].neuron.base", "missing required key 'base'");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, neuron: {type: tanh, "
      "base: lif_rate}}\n",
      2, 65, "ensembles[0].neuron.base", "unknown key 'base'; allowed keys: type, tau_ref");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, neuron: {type: "
      "regular_spiking, base: lif}}\n",
      2, 82, "ensembles[0].neuron.base", "'lif' is a spiking type");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, initial_state: "
      "{volts: [0]}}\n",
      2, 60, "ensembles[0].initial_state.volts",
      "unknown state variable 'volts' of neuron type 'lif'; it has voltage, "
      "refractory_time");
}

TEST(ModelFile, ConnectionOptions) {
  const ModelFile m = parse(with_objects(R"(connections:
  - {pre: stim, post: "a[0]", transform: 2.0, function: square, synapse: {alpha: 0.01}}
  - {pre: a, post: b, transform: [[1, 2]], solver: {lstsq: {rcond: 0.05}}, eval_points: {uniform: [-1, 1]}}
  - {pre: a, post: a, transform: [0.5, 0.25], synapse: null, delay_steps: 2, name: recurrent}
  - {pre: "a.neurons[0:10:3]", post: "b.neurons[1:3]", synapse: none, solver: lstsq_l2}
  - {pre: "a[1]", post: b.neurons, transform: {sparse: {shape: [10, 1], indices: [[0, 0], [4, 0]], data: [1, -1]}}}
  - {pre: "a[0, 1]", post: a, synapse: {lowpass: 0.1}, solver: {lstsq_l2: {reg: 0.01}}}
  - {pre: "a[:1]", post: "b[0:1]"}
)"));
  const auto& c = m.network.connections();
  ASSERT_EQ(c.size(), 7u);
  EXPECT_EQ(c[0].post().slice.expand(), std::vector<std::size_t>{0});
  EXPECT_DOUBLE_EQ(c[0].transform().scalar, 2.0);
  EXPECT_EQ(c[0].function().name, "square");
  EXPECT_EQ(c[0].synapse(), Synapse::alpha(0.01));

  EXPECT_EQ(c[1].transform().kind, Transform::Kind::dense);
  EXPECT_EQ(c[1].transform().dense, (Eigen::MatrixXd(1, 2) << 1, 2).finished());
  EXPECT_EQ(c[1].solver()->name(), "lstsq");
  EXPECT_DOUBLE_EQ(c[1].solver()->params().at("rcond"), 0.05);
  EXPECT_NE(dynamic_cast<const Uniform*>(c[1].eval_points().get()), nullptr);

  EXPECT_EQ(c[2].transform().kind, Transform::Kind::diagonal);
  EXPECT_EQ(c[2].transform().diagonal, Eigen::Vector2d(0.5, 0.25));
  EXPECT_TRUE(c[2].synapse().is_none());
  EXPECT_EQ(c[2].delay_steps(), 2u);
  EXPECT_EQ(c[2].label(), "recurrent");

  EXPECT_EQ(c[3].pre().kind, Endpoint::Kind::neurons);
  EXPECT_EQ(c[3].pre().slice.expand(), (std::vector<std::size_t>{0, 3, 6, 9}));
  EXPECT_EQ(c[3].post().kind, Endpoint::Kind::neurons);
  EXPECT_EQ(c[3].post().slice.expand(), (std::vector<std::size_t>{1, 2}));
  EXPECT_TRUE(c[3].synapse().is_none());
  EXPECT_EQ(c[3].solver()->name(), "lstsq_l2");

  ASSERT_EQ(c[4].transform().kind, Transform::Kind::sparse);
  const auto& sparse = c[4].transform().sparse;
  EXPECT_EQ(sparse.rows(), 10);
  EXPECT_EQ(sparse.cols(), 1);
  EXPECT_EQ(sparse.nonZeros(), 2);
  EXPECT_DOUBLE_EQ(sparse.coeff(4, 0), -1);

  EXPECT_EQ(c[5].pre().slice.expand(), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(c[5].synapse(), Synapse::lowpass(0.1));
  EXPECT_DOUBLE_EQ(c[5].solver()->params().at("reg"), 0.01);

  EXPECT_EQ(c[6].pre().slice.expand(), std::vector<std::size_t>{0});
  EXPECT_EQ(c[6].post().slice.expand(), std::vector<std::size_t>{0});
}

TEST(ModelFile, Synapses) {
  const ModelFile m = parse(with_objects(R"(connections:
  - {pre: stim, post: a, synapse: 0}
  - {pre: stim, post: a, synapse: {alpha: 0}}
  - {pre: stim, post: a, synapse: {triangle: 0.01}}
  - {pre: stim, post: a, synapse: {linear_filter: {num: [1], den: [0.005, 1]}}}
  - {pre: stim, post: a, synapse: {linear_filter: {num: [0.1], den: [1, -0.9], analog: false}}}
)"));
  const auto& c = m.network.connections();
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].synapse(), Synapse::lowpass(0));
  EXPECT_EQ(c[1].synapse(), Synapse::alpha(0));
  EXPECT_EQ(c[2].synapse(), Synapse::triangle(0.01));
  EXPECT_EQ(c[3].synapse(), Synapse::linear_filter({1}, {0.005, 1}));
  EXPECT_EQ(c[4].synapse(), Synapse::linear_filter({0.1}, {1, -0.9}, false));
}

TEST(ModelFile, ProbeOptions) {
  const ModelFile m = parse(with_objects(R"(probes:
  - {name: v, target: a.neurons, attr: voltage, sample_every: 0.01}
  - {name: s, target: stim, sample_every: 0.002, synapse: 0.02}
  - {name: d, target: "a[1]", solver: {lstsq_l2: {reg: 0.2}}}
)"));
  const auto& p = m.network.probes();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].attr(), Probe::Attr::voltage);
  EXPECT_EQ(p[0].sample_every(), std::optional<double>(0.01));
  EXPECT_EQ(p[1].attr(), Probe::Attr::output);
  EXPECT_EQ(p[1].synapse(), Synapse::lowpass(0.02));
  EXPECT_EQ(p[2].attr(), Probe::Attr::decoded);
  EXPECT_EQ(p[2].target().slice.expand(), std::vector<std::size_t>{1});
  EXPECT_DOUBLE_EQ(p[2].solver()->params().at("reg"), 0.2);
}

TEST(ModelFile, SectionsInAnyOrder) {
  // Connections and probes may come before the objects they name.
  const ModelFile m = parse(R"(probes:
  - {name: p, target: a}
connections:
  - {pre: n, post: a}
ensembles:
  - {name: a, n_neurons: 4, dimensions: 1}
nodes:
  - {name: n, output: 1}
)");
  EXPECT_EQ(m.network.connections()[0].pre().kind, Endpoint::Kind::node);
  EXPECT_EQ(m.network.probes()[0].target().kind, Endpoint::Kind::ensemble);
}

// ----------------------------------------------------------------------------- errors

TEST(ModelFileErrors, FileNotFound) {
  try {
    load_model_file("/nonexistent/model.yaml");
    FAIL() << "no error";
  } catch (const ModelFileError& e) {
    FAIL() << "a missing file is not located in a file: " << e.what();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "cannot read model file '/nonexistent/model.yaml': No such file or directory");
  }
}

TEST(ModelFileErrors, YamlSyntax) {
  expect_error("nodes:\n  - {name: a, output: 1}}\n", 2, 25, "",
               "YAML syntax error: illegal flow end");
  expect_error("seed: 1\ndt: 0.001: 2\n", 2, 10, "", "illegal map value");
}

TEST(ModelFileErrors, DocumentShape) {
  expect_error("", 1, 1, "", "the model file is empty");
  expect_error("- a\n- b\n", 1, 1, "", "expected a mapping, got a list");
  expect_error("seed: 1\n---\nseed: 2\n", 3, 1, "", "one YAML document");
}

TEST(ModelFileErrors, UnknownKeys) {
  expect_error("seed: 1\nprobs: []\n", 2, 1, "probs",
               "unknown key 'probs' (did you mean 'probes'?); allowed keys: seed, dt, duration, "
               "networks, nodes");
  expect_error(R"(ensembles:
  - name: a
    n_neuron: 100
    dimensions: 1
)",
               3, 5, "ensembles[0].n_neuron",
               "ensemble 'a': unknown key 'n_neuron' (did you mean 'n_neurons'?); allowed keys: "
               "name, n_neurons");
  expect_error(with_objects("connections:\n  - {pre: stim, post: a, synapes: 0.1}\n"), 7, 26,
               "connections[0].synapes", "did you mean 'synapse'?");
  // A parameter that the neuron type does not have.
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, neuron: {type: lif, tau_r: 0.1}}\n",
      2, 64, "ensembles[0].neuron.tau_r", "did you mean 'tau_rc'?");
}

TEST(ModelFileErrors, DuplicateKey) {
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, n_neurons: 2, dimensions: 1}\n", 2, 29,
               "ensembles[0].n_neurons", "duplicate key 'n_neurons' (first at line 2)");
}

TEST(ModelFileErrors, WrongTypes) {
  expect_error("ensembles:\n  - {name: a, n_neurons: abc, dimensions: 1}\n", 2, 26,
               "ensembles[0].n_neurons", "ensemble 'a': expected an integer, got 'abc'");
  expect_error("ensembles:\n  - {name: a, n_neurons: 10, dimensions: 1.5}\n", 2, 42,
               "ensembles[0].dimensions", "expected an integer, got '1.5'");
  expect_error("ensembles:\n  - {name: a, n_neurons: \"10\", dimensions: 1}\n", 2, 26,
               "ensembles[0].n_neurons", "expected an integer, got the string '10'");
  expect_error("dt: fast\n", 1, 5, "dt", "expected a finite number, got 'fast'");
  expect_error("nodes:\n  - {name: n, output: .inf}\n", 2, 23, "nodes[0].output",
               "node 'n': expected a finite number, got '.inf'");
  expect_error("ensembles: {a: 1}\n", 1, 12, "ensembles", "expected a list, got a mapping");
  expect_error("ensembles:\n  - a\n", 2, 5, "ensembles[0]", "expected a mapping, got 'a'");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, radius: [1]}\n", 2, 52,
               "ensembles[0].radius", "expected a number, got a list");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1,\n     eval_points: "
      "{uniform_hypersphere: {surface: yes}}}\n",
      3, 51, "ensembles[0].eval_points.uniform_hypersphere.surface",
      "expected true or false, got 'yes'");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, encoders: [[1, 0], [1]]}\n",
               2, 63, "ensembles[0].encoders[1]", "row 1 has 1 entries, but row 0 has 2");
}

TEST(ModelFileErrors, BadValues) {
  expect_error(R"(ensembles:
  - name: a
    n_neurons: -5
    dimensions: 1
)",
               3, 16, "ensembles[0].n_neurons", "ensemble 'a': must be >= 1 (got -5)");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 0}\n", 2, 41,
               "ensembles[0].dimensions", "must be >= 1 (got 0)");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, radius: 0}\n", 2, 52,
               "ensembles[0].radius", "ensemble 'a': must be > 0");
  expect_error("seed: -1\n", 1, 7, "seed", "must be >= 0 (got -1)");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, seed: -3}\n", 2, 50,
               "ensembles[0].seed", "must be >= 0 (got -3)");
  expect_error("dt: 0\n", 1, 5, "dt", "must be > 0 (got 0)");
  expect_error("duration: -1\n", 1, 11, "duration", "must be > 0 (got -1)");
  expect_error("ensembles:\n  - {name: a, n_neurons: 99999999999, dimensions: 1}\n", 2, 26,
               "ensembles[0].n_neurons", "integer out of range");
  expect_error(with_objects("connections:\n  - {pre: a, post: b, delay_steps: -1}\n"), 7, 36,
               "connections[0].delay_steps",
               "connection 'a -> b': must be between 0 and 10000000 (got -1)");
  expect_error(with_objects("probes:\n  - {name: p, target: stim, attr: voltage}\n"), 7, 35,
               "probes[0].attr", "probe 'p': 'voltage' cannot be probed on 'stim'");
  expect_error(with_objects("probes:\n  - {name: p, target: a, attr: volts}\n"), 7, 32,
               "probes[0].attr",
               "unknown probe attribute 'volts'; known: decoded, spikes, voltage, current, output");
  expect_error(with_objects("probes:\n  - {name: p, target: a, sample_every: 0}\n"), 7, 40,
               "probes[0].sample_every", "must be > 0");
}

TEST(ModelFileErrors, TimeConstants) {
  const std::string objects =
      with_objects("connections:\n  - pre: stim\n    post: a\n    synapse: ");
  expect_error(objects + "-0.005\n", 9, 14, "connections[0].synapse",
               "connection 'stim -> a': synapse.tau: must be >= 0 (got -0.005)");
  expect_error(objects + "{triangle: -1}\n", 9, 25, "connections[0].synapse.triangle",
               "synapse.t: must be >= 0");
  expect_error(objects + "{linear_filter: {num: [1], den: [0, 1]}}\n", 9, 46,
               "connections[0].synapse.linear_filter.den",
               "its leading coefficient must be non-zero");
  expect_error(objects + "{linear_filter: {num: [1, 2, 3], den: [1, 1]}}\n", 9, 36,
               "connections[0].synapse.linear_filter.num", "the filter must be proper");
  expect_error(objects + "{linear_filter: {num: [1]}}\n", 9, 30,
               "connections[0].synapse.linear_filter.den", "missing required key 'den'");
  expect_error(objects + "{linear_filter: {num: [1], den: [1, 1], analgo: true}}\n", 9, 54,
               "connections[0].synapse.linear_filter.analgo", "did you mean 'analog'?");
  expect_error(objects + "{alpha: -0.01}\n", 9, 22, "connections[0].synapse.alpha", "synapse.tau");
  expect_error(objects + "{lowpas: 0.01}\n", 9, 15, "connections[0].synapse.lowpas",
               "unknown synapse 'lowpas' (did you mean 'lowpass'?)");
  expect_error(R"(ensembles:
  - name: a
    n_neurons: 10
    dimensions: 1
    neuron: {type: lif, tau_rc: -0.02}
)",
               5, 33, "ensembles[0].neuron.tau_rc", "ensemble 'a':");
}

TEST(ModelFileErrors, MissingFields) {
  expect_error("ensembles:\n  - name: a\n    dimensions: 1\n", 2, 5, "ensembles[0].n_neurons",
               "ensemble 'a': missing required key 'n_neurons'");
  expect_error("ensembles:\n  - {n_neurons: 1, dimensions: 1}\n", 2, 5, "ensembles[0].name",
               "missing required key 'name'");
  expect_error(with_objects("connections:\n  - {pre: a}\n"), 7, 5, "connections[0].post",
               "connection: missing required key 'post'");
  expect_error(with_objects("probes:\n  - {name: p}\n"), 7, 5, "probes[0].target",
               "probe 'p': missing required key");
  expect_error("nodes:\n  - {name: n}\n", 2, 5, "nodes[0]", "node 'n': needs an 'output' or");
  expect_error("nodes:\n  - {name: n, output: {function: sum}}\n", 2, 5, "nodes[0]",
               "needs 'size_in'");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, neuron: {tau_rc: 0.1}}\n", 2,
               52, "ensembles[0].neuron.type", "missing required key 'type'");
}

TEST(ModelFileErrors, DuplicateNames) {
  expect_error(R"(ensembles:
  - {name: a, n_neurons: 1, dimensions: 1}
  - {name: a, n_neurons: 2, dimensions: 1}
)",
               3, 12, "ensembles[1].name",
               "duplicate name 'a' (already used at line 2, ensembles[0])");
  // Nodes and ensembles share one namespace.
  expect_error(
      "nodes:\n  - {name: x, output: 1}\nensembles:\n  - {name: x, n_neurons: 1, dimensions: 1}\n",
      4, 12, "ensembles[0].name", "duplicate name 'x' (already used at line 2, nodes[0])");
  expect_error(with_objects("probes:\n  - {name: p, target: a}\n  - {name: p, target: b}\n"), 8, 12,
               "probes[1].name", "duplicate name 'p'");
}

TEST(ModelFileErrors, BadNames) {
  expect_error("ensembles:\n  - {name: a.b, n_neurons: 1, dimensions: 1}\n", 2, 12,
               "ensembles[0].name", "'.' joins a subnetwork's name to its objects' names");
}

TEST(ModelFileErrors, Distributions) {
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, max_rates: {unifrom: [200, 400]}}\n",
      2, 56, "ensembles[0].max_rates.unifrom",
      "unknown distribution 'unifrom' (did you mean 'uniform'?); known: uniform, gaussian, choice");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, max_rates: {uniform: [200]}}\n", 2,
      65, "ensembles[0].max_rates.uniform", "expected [low, high], got a list of 1");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, max_rates: {uniform: {low: 1}}}\n", 2,
      65, "ensembles[0].max_rates.uniform.high", "missing required key 'high'");
  expect_error(
      "ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, max_rates: {uniform: [1, 2], "
      "gaussian: [1, 2]}}\n",
      2, 55, "ensembles[0].max_rates", "expected a mapping with one key");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, max_rates: }\n", 2, 44,
               "ensembles[0].max_rates", "expected a distribution");
}

TEST(ModelFileErrors, BadSlices) {
  const std::string prefix = with_objects("connections:\n  - {pre: stim, post: ");
  expect_error(prefix + "\"a[0:x]\"}\n", 7, 23, "connections[0].post", "bad slice '[0:x]'");
  expect_error(prefix + "\"a[-1]\"}\n", 7, 23, "connections[0].post", "bad slice '[-1]'");
  expect_error(prefix + "\"a[1:2:3:4]\"}\n", 7, 23, "connections[0].post", "bad slice");
  expect_error(prefix + "\"a[0]]\"}\n", 7, 23, "connections[0].post", "bad slice");
  expect_error(prefix + "\"a[]\"}\n", 7, 23, "connections[0].post", "bad slice");
  expect_error(prefix + "\"a[0:]\"}\n", 7, 23, "connections[0].post", "bad slice");
  expect_error(prefix + "\"a[2:2]\"}\n", 7, 23, "connections[0].post", "selects nothing");
  expect_error(prefix + "\"a[0:4:0]\"}\n", 7, 23, "connections[0].post", "step");
}

TEST(ModelFileErrors, UnknownEndpoints) {
  expect_error(with_objects("connections:\n  - {pre: stm, post: a}\n"), 7, 11, "connections[0].pre",
               "unknown object 'stm' (did you mean 'stim'?) (known: stim, a, b)");
  expect_error(with_objects("connections:\n  - {pre: stim, post: c.neurons}\n"), 7, 23,
               "connections[0].post", "unknown object 'c'");
  expect_error(with_objects("connections:\n  - {pre: stim.neurons, post: a}\n"), 7, 11,
               "connections[0].pre", "'stim' is a node; only ensembles have .neurons");
  expect_error(with_objects("probes:\n  - {name: p, target: bb}\n"), 7, 23, "probes[0].target",
               "probe 'p': unknown object 'bb' (did you mean 'b'?)");
}

TEST(ModelFileErrors, Transforms) {
  const std::string prefix = with_objects("connections:\n  - {pre: a, post: b, transform: ");
  expect_error(prefix + "{sparse: {shape: [1, 2], indices: [[0, 2]], data: [1]}}}\n", 7, 73,
               "connections[0].transform.sparse.indices[0][1]", "column 2 is out of range [0, 2)");
  expect_error(prefix + "{sparse: {shape: [1, 2], indices: [[0, 1]], data: [1, 2]}}}\n", 7, 84,
               "connections[0].transform.sparse.data", "has 2 values for 1 indices");
  expect_error(prefix + "{dense: 1}}\n", 7, 35, "connections[0].transform.dense",
               "unknown transform 'dense'");
  expect_error(prefix + "[]}\n", 7, 34, "connections[0].transform", "expected a non-empty list");
}

TEST(ModelFileErrors, NamedThings) {
  expect_error(with_objects("connections:\n  - {pre: a, post: b, function: sqare}\n"), 7, 33,
               "connections[0].function", "unknown function 'sqare' (did you mean 'square'?)");
  expect_error(with_objects("connections:\n  - {pre: a, post: b, solver: lstsq_l3}\n"), 7, 31,
               "connections[0].solver", "unknown solver 'lstsq_l3' (did you mean 'lstsq_l2'?)");
  expect_error(
      with_objects("connections:\n  - {pre: a, post: b, solver: {lstsq_l2: {rcond: 1}}}\n"), 7, 43,
      "connections[0].solver.lstsq_l2.rcond", "unknown key 'rcond'");
  expect_error("ensembles:\n  - {name: a, n_neurons: 1, dimensions: 1, neuron: lfi}\n", 2, 52,
               "ensembles[0].neuron", "unknown neuron type 'lfi' (did you mean 'lif'?)");
  expect_error("nodes:\n  - {name: n, output: 1, size_in: 2}\n", 2, 35, "nodes[0].size_in",
               "only a function output or a passthrough node");
  expect_error("nodes:\n  - {name: n, output: {sin: {frequency: 1}}}\n", 2, 24,
               "nodes[0].output.sin", "unknown node output 'sin' (did you mean 'sine'?)");
}

}  // namespace
}  // namespace nefsim::frontend
