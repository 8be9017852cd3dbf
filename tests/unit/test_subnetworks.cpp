// Subnetworks (a model file included under a name) and ensemble arrays. Both only add ordinary
// objects under qualified names, so the checks are against the same objects written out by
// hand: an included ensemble has exactly the numbers of an ensemble given its qualified name,
// the objects outside a subnetwork do not change when it is included, and an array's members
// are those of the ensembles and sliced connections Nengo's EnsembleArray makes.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "model_runs.hpp"

namespace nefsim {
namespace {

namespace fs = std::filesystem;
using frontend::ModelFile;
using frontend::Network;
using frontend::Override;
using test::error_of;
using test::probe_named;
using test::run_model;

// A folder of model files for one test, removed at its end.
class Files {
 public:
  Files() : dir_(fs::temp_directory_path() / ("nefsim_subnetworks_" + std::to_string(getpid()))) {
    fs::create_directories(dir_);
  }
  ~Files() { fs::remove_all(dir_); }
  Files(const Files&) = delete;
  Files& operator=(const Files&) = delete;
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path dir_;
};

// A recurrent 1-D ensemble fed through a passthrough node, probed filtered: what a subnetwork
// file typically holds.
const char* const kChannel = R"(seed: 7
dt: 0.001
duration: 0.2
nodes:
  - {name: in, size_in: 1}
ensembles:
  - {name: a, n_neurons: 30, dimensions: 1}
connections:
  - {pre: in, post: a, synapse: null}
  - {pre: a, post: a, name: rec, transform: 0.5}
probes:
  - {name: a, target: a, synapse: 0.01}
  - {name: spikes, target: a.neurons}
)";

// The outside of the including model: a stimulus and an ensemble of its own.
std::string outer(const std::string& networks, const std::string& extra_connections = "") {
  return "seed: 1\nduration: 0.2\n" + networks +
         "nodes:\n  - {name: stim, output: {sine: {frequency: 2}}}\n"
         "ensembles:\n  - {name: b, n_neurons: 40, dimensions: 1}\n"
         "connections:\n  - {pre: stim, post: b}\n" +
         extra_connections + "probes:\n  - {name: b, target: b.neurons}\n";
}

ModelFile load(const std::string& path, const std::vector<Override>& overrides = {}) {
  return nefsim::load_model_file(path, overrides);
}

TEST(Subnetworks, IncludingOneLeavesTheObjectsOutsideItUnchanged) {
  const Files files;
  files.write("chan.yaml", kChannel);
  const auto without = run_model(load(files.write("without.yaml", outer(""))), 0.2);
  const auto with =
      run_model(load(files.write("with.yaml", outer("networks:\n  - {name: c, file: chan.yaml}\n",
                                                    "  - {pre: b, post: c.in}\n"))),
                0.2);
  EXPECT_EQ(probe_named(*with.sim, "b"), probe_named(*without.sim, "b"));
  EXPECT_GT(probe_named(*with.sim, "c.spikes").nonzero.size(), 0U);
}

TEST(Subnetworks, AnIncludedObjectIsSeededByItsQualifiedName) {
  // The file's objects under "c." have the numbers of the same objects given those names in
  // C++ (the included file's own seed, 7, is not used).
  const Files files;
  files.write("chan.yaml", kChannel);
  const ModelFile file =
      load(files.write("top.yaml", outer("networks:\n  - {name: c, file: chan.yaml}\n",
                                         "  - {pre: b, post: c.in}\n")));
  const auto included = run_model(file, 0.2);

  Network by_hand(1);
  by_hand.node("stim", sine_node(2, 1));
  by_hand.ensemble("b", 40, 1);
  by_hand.node("c.in", passthrough_node(1));
  by_hand.ensemble("c.a", 30, 1);
  by_hand.connect(by_hand.nodes()[0], by_hand.ensembles()[0]);
  by_hand.connect(by_hand.ensembles()[0], by_hand.nodes()[1]);
  by_hand.connect(by_hand.nodes()[1], by_hand.ensembles()[1]).synapse(Synapse::none());
  by_hand.connect(by_hand.ensembles()[1], by_hand.ensembles()[1])
      .transform(frontend::Transform::of(0.5));
  by_hand.probe("c.spikes", by_hand.ensembles()[1].neurons());
  ModelFile hand{"", by_hand, file.run, {}};
  const auto expected = run_model(hand, 0.2);
  EXPECT_EQ(probe_named(*included.sim, "c.spikes"), probe_named(*expected.sim, "c.spikes"));
}

TEST(Subnetworks, CppIncludeNamesEveryObjectAndReference) {
  Network sub;
  auto& a = sub.ensemble("a", 10, 1);
  sub.node("in", passthrough_node(1));
  sub.connect(sub.nodes()[0], a);
  sub.connect(a, a).name("rec").learning_rule(Pes{});
  sub.connect(sub.nodes()[0], sub.connections()[1].learning_rule_input());
  sub.probe("w", sub.connections()[1]);
  sub.metric("m", "w");
  Network net;
  net.include("arm", sub);
  ASSERT_NE(net.find_ensemble("arm.a"), nullptr);
  ASSERT_NE(net.find_node("arm.in"), nullptr);
  EXPECT_EQ(net.connections()[1].name(), "arm.rec");
  EXPECT_EQ(net.connections()[2].post().describe(), "arm.rec.learning_rule");
  EXPECT_EQ(net.probes()[0].name(), "arm.w");
  EXPECT_EQ(net.probes()[0].target().name, "arm.rec");
  EXPECT_EQ(net.metrics()[0].signal(), "arm.w");
  // The same prefix twice, or one an object already has, is refused.
  EXPECT_NE(error_of([&] { net.include("arm", sub); }).find("already exists"), std::string::npos);
  net.ensemble("solo", 1, 1);
  EXPECT_NE(error_of([&] { net.include("solo", sub); }).find("already exists"), std::string::npos);
  EXPECT_NE(error_of([&] { net.ensemble("arm", 1, 1); }).find("subnetwork"), std::string::npos);
  // The names under an ensemble's or node's name are not to be had (the builder names an
  // ensemble's noise "<ensemble>.noise"), and a qualified name claims its prefixes.
  EXPECT_NE(error_of([&] {
              net.node("solo.noise", passthrough_node(1));
            }).find("'solo' is an ensemble or node, so no name may start with 'solo.'"),
            std::string::npos);
  net.node("q.r", passthrough_node(1));
  EXPECT_NE(error_of([&] { net.ensemble("q", 1, 1); }).find("subnetwork"), std::string::npos);
  // Included networks nest: an object two levels down is "outer.inner.name".
  Network top;
  top.include("outer", net);
  EXPECT_NE(top.find_ensemble("outer.arm.a"), nullptr);
  EXPECT_EQ(top.subnetworks().count("outer.arm"), 1U);
}

TEST(Subnetworks, OverridesReachIntoTheIncludedFile) {
  const Files files;
  files.write("chan.yaml", kChannel);
  const std::string top = files.write(
      "top.yaml",
      outer("networks:\n  - {name: c, file: chan.yaml, set: {ensembles.a.n_neurons: 12}}\n"));
  EXPECT_EQ(load(top).network.find_ensemble("c.a")->n_neurons(), 12U);
  // The command line (or a sweep axis) comes after the entry's own set, so it wins.
  EXPECT_EQ(load(top, {{"networks.c.ensembles.a.n_neurons", "9", {}}})
                .network.find_ensemble("c.a")
                ->n_neurons(),
            9U);
  // An override of the include entry itself stays in this file.
  files.write("other.yaml", kChannel);
  EXPECT_EQ(
      load(top, {{"networks.c.file", "other.yaml", {}}}).network.find_ensemble("c.a")->n_neurons(),
      12U);
  // A wrong path names the override as it was given.
  EXPECT_EQ(error_of([&] {
              load(top, {{"networks.c.ensembles.zz.n_neurons", "9", {}}});
            }),
            "--set networks.c.ensembles.zz.n_neurons=9: 'ensembles' has no item 'zz' (names: a, "
            "or an index)");
  // A bad value from the entry's set is placed at the entry.
  const std::string bad = files.write(
      "bad.yaml",
      outer("networks:\n  - {name: c, file: chan.yaml, set: {ensembles.a.radius: -1}}\n"));
  EXPECT_NE(error_of([&] { load(bad); }).find(bad + ":4:38: set ensembles.a.radius=-1"),
            std::string::npos)
      << error_of([&] { load(bad); });
}

TEST(Subnetworks, ErrorsInsideAnIncludedFileCarryItsOwnLineAndColumn) {
  const Files files;
  const std::string chan =
      files.write("sub/chan.yaml", std::string(kChannel) + "  - {name: c, target: nowhere}\n");
  const std::string top =
      files.write("top.yaml", outer("networks:\n  - {name: c, file: sub/chan.yaml}\n"));
  EXPECT_EQ(error_of([&] { load(top); }).substr(0, chan.size() + 7), chan + ":14:23:");
  // A missing file is reported at the include entry's `file`.
  const std::string missing =
      files.write("missing.yaml", outer("networks:\n  - {name: c, file: nothere.yaml}\n"));
  EXPECT_NE(error_of([&] { load(missing); }).find(missing + ":4:21: networks[0].file"),
            std::string::npos);
  // So is one that is not a regular file, which could be endless.
  const std::string device =
      files.write("device.yaml", outer("networks:\n  - {name: c, file: /dev/zero}\n"));
  EXPECT_NE(error_of([&] { load(device); }).find("'/dev/zero' is not a regular file"),
            std::string::npos);
  // A file that includes itself, directly or not, is refused where the cycle closes.
  files.write("x.yaml", "networks:\n  - {name: y, file: y.yaml}\n");
  const std::string y = files.write("y.yaml", "networks:\n  - {name: x, file: ./x.yaml}\n");
  const std::string msg = error_of([&] { load(y); });
  EXPECT_NE(msg.find("includes itself"), std::string::npos) << msg;
  // Names written in a file are plain: '.' belongs to qualified names.
  const std::string dotted =
      files.write("dotted.yaml", "ensembles:\n  - {name: a.b, n_neurons: 2, dimensions: 1}\n");
  EXPECT_NE(error_of([&] { load(dotted); }).find("dotted.yaml:2:12: ensembles[0].name"),
            std::string::npos);
}

TEST(Subnetworks, ANodeModelMayNameAnIncludedNode) {
  // An LQR designed on a plant inside a subnetwork ("arm.plant") has the gains of one designed
  // on the same plant in its own file, and the loop runs the same.
  const Files files;
  const std::string plant =
      "  - name: plant\n    model: {type: cart_pendulum, cart_mass: 1.0, links: [{mass: 1.0, "
      "length: 2.0}], initial_angles: [0.2]}\n";
  files.write("plant.yaml", "nodes:\n" + plant + "probes:\n  - {name: state, target: plant}\n");
  const std::string lqr =
      "  - {name: ctrl, model: {type: lqr, plant: P, Q: [1, 1, 1.0e4, 1.0e3], R: 20}}\n";
  const auto with_plant = [&](const std::string& p) {
    std::string l = lqr;
    l.replace(l.find("plant: P"), 8, "plant: " + p);
    return l + "connections:\n  - {pre: " + p +
           ", post: ctrl, synapse: null}\n  - {pre: ctrl, post: " + p + ", synapse: null}\n";
  };
  const auto included = run_model(
      load(files.write("in.yaml", "networks:\n  - {name: arm, file: plant.yaml}\nnodes:\n" +
                                      with_plant("arm.plant"))),
      1.0);
  const auto flat =
      run_model(load(files.write("flat.yaml", "nodes:\n" + plant + with_plant("plant") +
                                                  "probes:\n  - {name: state, target: plant}\n")),
                1.0);
  ASSERT_EQ(included.model.gains.size(), 1U);
  EXPECT_EQ(included.model.gains[0].second, flat.model.gains[0].second);
  const ProbeData& a = probe_named(*included.sim, "arm.state");
  const ProbeData& b = probe_named(*flat.sim, "state");
  EXPECT_EQ(a.values, b.values);
}

TEST(EnsembleArrays, MembersAreNengosEnsemblesAndSlicedConnections) {
  // The YAML array against the same objects made by hand in C++, as Nengo's EnsembleArray
  // makes them: the numbers agree bit for bit.
  const ModelFile file = parse_model_text(R"(seed: 3
nodes:
  - {name: stim, output: [0.5, -0.25, 0.75]}
ensembles:
  - name: ea
    ensemble_array: {n_ensembles: 3, n_neurons: 40}
    max_rates: {uniform: [100, 200]}
connections:
  - {pre: stim, post: ea.input}
probes:
  - {name: out, target: ea.output, synapse: 0.05}
)",
                                          "ea.yaml");
  const auto array = run_model(file, 0.5);

  Network by_hand(3);
  Eigen::VectorXd stim(3);
  stim << 0.5, -0.25, 0.75;
  by_hand.node("stim", constant_node(stim));
  by_hand.node("ea.input", passthrough_node(3));
  by_hand.node("ea.output", passthrough_node(3));
  for (std::size_t i = 0; i < 3; ++i) {
    auto& e = by_hand.ensemble("ea." + std::to_string(i), 40, 1);
    e.max_rates(std::make_shared<Uniform>(100, 200));
    by_hand.connect(by_hand.nodes()[1][frontend::Slice::range(i, i + 1)], e)
        .synapse(Synapse::none());
    by_hand.connect(e, by_hand.nodes()[2][frontend::Slice::range(i, i + 1)])
        .synapse(Synapse::none());
  }
  by_hand.connect(by_hand.nodes()[0], by_hand.nodes()[1]);
  by_hand.probe("out", by_hand.nodes()[2]).synapse(Synapse::lowpass(0.05));
  const auto expected = run_model(ModelFile{"", by_hand, file.run, {}}, 0.5);
  const auto& out = probe_named(*array.sim, "out");
  EXPECT_EQ(out, probe_named(*expected.sim, "out"));
  // And each member represents its slice: the decoded output ends near the input (40 LIF
  // neurons decode a constant to within a few percent of the radius).
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(out.at(out.samples() - 1, i), stim[static_cast<Eigen::Index>(i)], 0.05) << i;
}

TEST(EnsembleArrays, RefusesSizesOutsideTheArray) {
  const auto error = [](const std::string& fields) {
    return error_of(
        [&] { parse_model_text("ensembles:\n  - {name: ea, " + fields + "}\n", "m.yaml"); });
  };
  EXPECT_NE(error("ensemble_array: {n_ensembles: 2, n_neurons: 5}, n_neurons: 3")
                .find("gives it inside 'ensemble_array'"),
            std::string::npos);
  EXPECT_NE(error("ensemble_array: {n_ensembles: 0, n_neurons: 5}").find("n_ensembles"),
            std::string::npos);
  EXPECT_NE(error("ensemble_array: {n_ensembles: 2, n_neurons: 5}, seed: 3").find("no seed"),
            std::string::npos);
}

// examples/subnetworks/chain.yaml: the sine through two included channels equals the sine
// through the three first-order lowpass filters on its way (5 ms, 5 ms, 10 ms), each of which
// scales a sine of angular frequency w by 1 / sqrt(1 + (w tau)^2) and delays its phase by
// atan(w tau), to within the two ensembles' decoding error.
TEST(SubnetworkExample, ChainPassesTheSineThroughBothCopies) {
  const ModelFile file =
      nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) + "/examples/subnetworks/chain.yaml");
  EXPECT_EQ(file.network.find_ensemble("left.a")->n_neurons(), 100U);
  EXPECT_EQ(file.network.find_ensemble("right.a")->n_neurons(), 200U);
  const auto r = run_model(file, *file.run.duration);
  const auto& out = probe_named(*r.sim, "out");
  const double w = 2 * M_PI * 1.0, amplitude = 0.8;
  double gain = 1, phase = 0;
  for (const double tau : {0.005, 0.005, 0.01}) {
    gain /= std::sqrt(1 + w * tau * w * tau);
    phase += std::atan(w * tau);
  }
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < out.samples(); ++s) {
    if (out.t[s] < 0.2) continue;  // the filters' start-up transient (5 time constants)
    const double expected = amplitude * gain * std::sin(w * out.t[s] - phase);
    sum += (out.at(s, 0) - expected) * (out.at(s, 0) - expected);
    ++n;
  }
  EXPECT_LT(std::sqrt(sum / static_cast<double>(n)), 0.03);
}

// examples/ensemble_array.yaml: each member represents its slice, so the output settles at the
// 4-D input, to within 50 neurons' decoding error (a few percent of the radius).
TEST(EnsembleArrayExample, OutputSettlesAtTheInput) {
  const ModelFile file =
      nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) + "/examples/ensemble_array.yaml");
  const auto r = run_model(file, *file.run.duration);
  const auto& out = probe_named(*r.sim, "out");
  const double input[] = {0.5, -0.3, 0.8, 0.1};
  for (std::size_t i = 0; i < 4; ++i) {
    double mean = 0;
    std::size_t n = 0;
    for (std::size_t s = 0; s < out.samples(); ++s)
      if (out.t[s] >= 0.5) {
        mean += out.at(s, i);
        ++n;
      }
    EXPECT_NEAR(mean / static_cast<double>(n), input[i], 0.04) << "dimension " << i;
  }
}

}  // namespace
}  // namespace nefsim
