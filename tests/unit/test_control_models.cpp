// Plants, controllers and metrics in model files: computed transforms and gains; errors land on
// the offending field; a plant that falls stops the run with the cause and keeps what was
// recorded. (That every example runs and balances its plant is an integration test,
// tests/integration/test_examples.cpp.)

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model_runs.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/models/gate.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/simulation.hpp"

namespace nefsim::frontend {
namespace {

// The model files with nefsim's shipped node models.
using nefsim::load_model_file;
using nefsim::parse_model_text;

struct FinishedRun {
  ModelFile file;
  std::unique_ptr<Simulator> sim;
};

FinishedRun run_file(ModelFile file) {
  const BuiltModel model = build(file.network, {file.run.dt});
  FinishedRun r{std::move(file), backend("reference").compile(model)};
  r.sim->run_steps(static_cast<std::size_t>(std::lround(*r.file.run.duration / r.file.run.dt)));
  return r;
}

const ProbeData& probe(const FinishedRun& r, const std::string& name) {
  return test::probe_named(*r.sim, name);
}

TEST(ControlExamples, TheSpikingTransformIsMinusTheLqrGainOfTheNodeExample) {
  const std::string dir = std::string(NEFSIM_SOURCE_DIR) + "/examples/";
  const ModelFile lqr = load_model_file(dir + "cartpole_lqr.yaml");
  const ModelFile spiking = load_model_file(dir + "cartpole_spiking_lqr.yaml");
  // The gains come from the build: the lqr node's own, and the designed transform's.
  const BuiltModel lqr_model = build(lqr.network, {lqr.run.dt});
  const BuiltModel spiking_model = build(spiking.network, {spiking.run.dt});
  ASSERT_EQ(lqr_model.gains.size(), 1u);
  ASSERT_EQ(spiking_model.gains.size(), 1u);
  EXPECT_EQ(lqr_model.gains[0].first, "lqr");
  EXPECT_EQ(spiking_model.gains[0].first, "plant -> ctrl");
  const Eigen::MatrixXd& K = lqr_model.gains[0].second;
  EXPECT_EQ(K, spiking_model.gains[0].second);
  // The cart-position gain of an LQR with Q_x = 1, R = 20 is sqrt(Q_x / R) in magnitude.
  EXPECT_NEAR(std::abs(K(0, 0)), std::sqrt(1.0 / 20.0), 1e-9);
  const auto& c = spiking.network.connections()[0];
  ASSERT_EQ(c.transform().kind, Transform::Kind::designed);
  EXPECT_EQ(c.transform().design->design().matrix, -K);
}

// A probe's sample at t holds the plant's state at t (as Nengo's probe at t holds the value at
// t), though the loop reads the state of the step's start. Against the textbook upright
// pendulum on a free cart, linearized for a tiny angle (the cubic terms are 1e-12 of it):
// theta'' = (M + m) g / (M l) theta, so theta(t) = theta0 cosh(w t) with no force.
// The non-spiking baselines are what their name says: u = -K x of the state the step starts
// from, with no filter between (issue 17: they were seen through two 5 ms synapses). With the
// probes at the right time, the force recorded at t_k is -K times the state recorded at t_k-1.
TEST(ControlExamples, TheNonSpikingLqrAppliesMinusKxUnfiltered) {
  for (const char* example : {"cartpole_lqr.yaml", "double_pendulum_lqr.yaml"}) {
    const ModelFile file = load_model_file(std::string(NEFSIM_SOURCE_DIR) + "/examples/" + example);
    nefsim::RunOptions o = nefsim::run_options(file);
    o.duration = 1.0;
    const nefsim::RunReport r = nefsim::run(file.network, o);
    ASSERT_TRUE(r.ok()) << r.status;
    ASSERT_EQ(r.gains.size(), 1u);
    const Eigen::MatrixXd& K = r.gains[0].second;
    const ProbeData& state = r.probe("state");
    const ProbeData& force = r.probe("force");
    const auto K_times = [&](std::size_t k) {
      double u = 0;
      for (Eigen::Index j = 0; j < K.cols(); ++j)
        u -= K(0, j) * state.at(k, static_cast<std::size_t>(j));
      return u;
    };
    for (std::size_t k = 1; k < force.samples(); ++k)
      ASSERT_NEAR(force.at(k, 0), K_times(k - 1), 1e-12 * (1 + std::abs(force.at(k, 0))))
          << example << " step " << k;
  }
}

TEST(ControlExamples, APlantsProbeAtTHoldsItsStateAtT) {
  FinishedRun r = run_file(parse_model_text(R"(
dt: 0.001
duration: 1.0
nodes:
  - {name: plant, model: {type: cart_pendulum, cart_mass: 1, gravity: 9.81, links: [{mass: 1, length: 1}], initial_angles: [1.0e-6]}}
probes:
  - {name: state, target: plant}
)",
                                            "m.yaml"));
  const ProbeData& s = probe(r, "state");
  const double w = std::sqrt((1.0 + 1.0) * 9.81 / (1.0 * 1.0));
  ASSERT_EQ(s.samples(), 1000u);
  EXPECT_NEAR(s.t[0], 0.001, 1e-15);  // the first sample is the first step's end, as in Nengo
  for (const std::size_t k : {0u, 499u, 999u}) {
    const double t = s.t[k], exact = 1e-6 * std::cosh(w * t);
    EXPECT_NEAR(s.at(k, 2), exact, 1e-9 * exact) << "t = " << t;
  }
  // One step late would be off by w dt tanh(w t) of it, 4e-3 at 1 s.
  EXPECT_GT(std::abs(s.at(999, 2) - 1e-6 * std::cosh(w * 0.999)), 1e-3 * s.at(999, 2));
}

std::string fails_with(const std::string& text) {
  try {
    parse_model_text(text, "m.yaml");
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "no error";
}

// A gate passes its input on [open_at, close_at) and zeros elsewhere; a window that closes
// before it opens is refused at the field.
TEST(ControlModels, AGatePassesItsInputOnlyWhileOpen) {
  const NodeModelPtr gate = models::gate_node(2, 1.0, 2.0);
  auto g = gate->clone();
  const double in[2] = {3.0, -4.0};
  double out[2];
  for (const auto& [t, open] : std::vector<std::pair<double, bool>>{
           {0.999, false}, {1.0, true}, {1.999, true}, {2.0, false}}) {
    g->output(t, in, out);
    EXPECT_EQ(out[0], open ? 3.0 : 0.0) << "t = " << t;
    EXPECT_EQ(out[1], open ? -4.0 : 0.0) << "t = " << t;
  }
  EXPECT_NE(fails_with("nodes:\n  - {name: g, model: {type: gate, open_at: 2, close_at: 1}}\n")
                .find("nodes[0].model.close_at"),
            std::string::npos)
      << fails_with("nodes:\n  - {name: g, model: {type: gate, open_at: 2, close_at: 1}}\n");
}

TEST(ControlModelErrors, LandOnTheOffendingField) {
  const std::string plant =
      "nodes:\n  - name: plant\n    model: {type: cart_pendulum, links: [{mass: 1, length: 2}]}\n";
  EXPECT_EQ(fails_with("nodes:\n  - {name: p, model: {type: cart_pendulm}}\n"),
            "m.yaml:2:29: nodes[0].model.type: node 'p': unknown node model type 'cart_pendulm' "
            "(did you mean "
            "'cart_pendulum'?); known: cart_pendulum, lqr, pid, sliding_mode, mpc, gate, "
            "sampled_signal, spike_encoder, lui_board");
  EXPECT_NE(
      fails_with("nodes:\n  - name: plant\n    model: {type: cart_pendulum, links: [{mass: 1, "
                 "length: 2}, {mass: 0}]}\n")
          .find("m.yaml:3:71: nodes[0].model.links[1].mass: node 'plant': must be > 0 kg (got 0)"),
      std::string::npos)
      << fails_with(
             "nodes:\n  - name: plant\n    model: {type: cart_pendulum, links: [{mass: 1, length: "
             "2}, {mass: 0}]}\n");
  EXPECT_NE(fails_with(plant + "  - {name: c, model: {type: lqr, plant: plnt, Q: 1, R: 1}}\n")
                .find("m.yaml:4:41: nodes[1].model.plant: node 'c': unknown node 'plnt' (did you "
                      "mean 'plant'?)"),
            std::string::npos)
      << fails_with(plant + "  - {name: c, model: {type: lqr, plant: plnt, Q: 1, R: 1}}\n");
  EXPECT_NE(
      fails_with(
          plant +
          "  - {name: k, output: 1}\n  - {name: c, model: {type: lqr, plant: k, Q: 1, R: 1}}\n")
          .find("nodes[2].model.plant: node 'c': node 'k' is not a plant"),
      std::string::npos);
  EXPECT_NE(fails_with(plant + "  - {name: c, model: {type: lqr, plant: plant, Q: [1, 2], R: 1}}\n")
                .find("nodes[1].model.Q: node 'c': needs 4 x 4 (or 4 diagonal values), got 2 x 2"),
            std::string::npos)
      << fails_with(plant + "  - {name: c, model: {type: lqr, plant: plant, Q: [1, 2], R: 1}}\n");
  EXPECT_NE(fails_with(plant + "  - {name: c, model: {type: lqr, plant: plant, Q: 1, R: -1}}\n")
                .find("m.yaml:4:57: nodes[1].model.R: node 'c': must be positive definite "
                      "(smallest eigenvalue -1)"),
            std::string::npos)
      << fails_with(plant + "  - {name: c, model: {type: lqr, plant: plant, Q: 1, R: -1}}\n");
  EXPECT_NE(
      fails_with(plant + "  - {name: c, model: {type: lqr, plant: plant, Q: 1, R: 1, Rr: 2}}\n")
          .find("unknown key 'Rr'"),
      std::string::npos);
  EXPECT_NE(
      fails_with(plant + "  - {name: c, model: {type: lqr, plant: c, Q: 1, R: 1}}\n").find("cycle"),
      std::string::npos);
  EXPECT_NE(
      fails_with(plant +
                 "probes:\n  - {name: s, target: plant}\nmetrics:\n  - {name: m, signal: st}\n")
          .find("unknown probe 'st' (did you mean 's'?)"),
      std::string::npos);
  EXPECT_NE(
      fails_with(
          plant +
          "probes:\n  - {name: s, target: plant}\nmetrics:\n  - {name: m, signal: s, band: 5}\n")
          .find("metrics[0].band: metric 'm': must be in (0, 1)"),
      std::string::npos);
}

TEST(ControlModels, NodesMayNameNodesDeclaredAfterThem) {
  const ModelFile f = parse_model_text(R"(
nodes:
  - {name: lqr, model: {type: lqr, plant: plant, Q: [1, 1, 100, 10], R: 1}}
  - {name: plant, model: {type: cart_pendulum, links: [{mass: 1, length: 1}]}}
)",
                                       "m.yaml");
  ASSERT_EQ(f.network.nodes().size(), 2u);
  EXPECT_EQ(f.network.nodes()[0].name(), "lqr");  // file order is kept
  EXPECT_EQ(f.network.nodes()[0].size_in(), 4u);
}

TEST(ControlModels, AFallingPoleStopsTheRunWithTheTimeAndKeepsTheRecord) {
  ModelFile f = parse_model_text(R"(
dt: 0.001
duration: 10
nodes:
  - {name: plant, model: {type: cart_pendulum, links: [{mass: 1, length: 1}], initial_angles: [0.2], fall_angle: 1.0}}
probes:
  - {name: state, target: plant}
)",
                                 "m.yaml");
  const BuiltModel model = build(f.network, {f.run.dt});
  auto sim = backend("reference").compile(model);
  try {
    sim->run_steps(10000);
    FAIL() << "the pole did not fall";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("node 'plant' at t = ", 0), 0u) << what;
    EXPECT_NE(what.find("link 1 fell"), std::string::npos) << what;
  }
  const ProbeData& s = sim->probe_data()[0];
  ASSERT_GT(s.samples(), 100u);
  EXPECT_EQ(s.samples(), sim->steps());
  EXPECT_LE(std::abs(s.at(s.samples() - 1, 2)), 1.0);
  EXPECT_GT(std::abs(s.at(s.samples() - 1, 2)), 0.9);
}

}  // namespace
}  // namespace nefsim::frontend
