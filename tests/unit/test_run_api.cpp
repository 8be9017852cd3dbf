// The library's run API (nefsim/run/simulation.hpp) as a C++ program uses it: a network built
// in code reports what the same model file reports, runs are independent within a process,
// and the report's tuning curves are the backend's own.

#include <cmath>

#include <gtest/gtest.h>

#include "flagship.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/report_json.hpp"
#include "nefsim/run/simulation.hpp"

namespace nefsim {
namespace {

const std::string kFlagship =
    std::string(NEFSIM_SOURCE_DIR) + "/examples/cartpole_spiking_lqr.yaml";

// examples/cartpole_spiking_lqr.yaml written with the C++ API: the C++ examples' own.
frontend::Network flagship_in_code() { return examples::cartpole_spiking_lqr(); }

RunOptions seconds(double duration, const std::string& backend = "reference") {
  RunOptions o;
  o.duration = duration;
  o.backend = backend;
  return o;
}

// The report with its measured figures zeroed: what two equal runs must agree on byte for byte.
RunReport without_timing(RunReport r) {
  r.cpu = {};
  r.build_seconds = r.run_seconds = r.real_time_factor = 0;
  for (DecoderReport& d : r.decoders) d.solve.seconds = 0;
  return r;
}

TEST(RunApi, ANetworkBuiltInCodeReportsWhatItsModelFileReports) {
  const frontend::ModelFile file = load_model_file(kFlagship);
  RunOptions from_file = run_options(file);
  from_file.duration = 2.0;
  const RunReport a = run(file.network, from_file);
  const RunReport b = run(flagship_in_code(), seconds(2.0));
  ASSERT_TRUE(a.ok()) << a.status;
  ASSERT_TRUE(b.ok()) << b.status;
  ASSERT_EQ(a.gains.size(), 1u);
  ASSERT_EQ(b.gains.size(), 1u);
  EXPECT_EQ(a.gains[0].first, "plant -> ctrl");
  EXPECT_EQ(b.gains[0].first, "plant -> ctrl");
  EXPECT_EQ(a.gains[0].second, b.gains[0].second);
  EXPECT_EQ(a.probes, b.probes);
  ASSERT_EQ(b.metrics.size(), 1u);
  ASSERT_TRUE(a.metric("theta").metrics && b.metric("theta").metrics) << b.metric("theta").error;
  EXPECT_EQ(a.metric("theta").metrics->iae, b.metric("theta").metrics->iae);
  EXPECT_EQ(a.metric("theta").metrics->isc, b.metric("theta").metrics->isc);
  EXPECT_EQ(a.ensembles[0].spikes, b.ensembles[0].spikes);
  // Balanced after 2 s: theta well inside its initial 0.2 rad.
  const ProbeData& state = b.probe("state");
  EXPECT_LT(std::abs(state.at(state.samples() - 1, 2)), 0.05);
}

TEST(RunApi, RunsInOneProcessAreIndependent) {
  const frontend::Network net = flagship_in_code();
  const RunReport first = run(net, seconds(0.5));
  const RunReport second = run(net, seconds(0.5));
  EXPECT_EQ(first.probes, second.probes);
  EXPECT_EQ(summary_json(without_timing(first)), summary_json(without_timing(second)));
}

TEST(RunApi, ASimulationRunInPiecesEqualsOneRun) {
  const frontend::Network net = flagship_in_code();
  Simulation pieces(net, seconds(1.0));
  pieces.run(0.25);
  pieces.run_steps(250);
  EXPECT_EQ(pieces.steps(), 500u);
  EXPECT_EQ(pieces.report().probes, run(net, seconds(0.5)).probes);
}

// A program that drives a simulation a step at a time pays amortised constant time per
// sample: probe storage grows geometrically, so it moves a logarithmic number of times.
TEST(RunApi, ProbeStorageGrowsGeometricallyWhenRunStepByStep) {
  Simulation sim(flagship_in_code(), seconds(1.0));
  std::size_t moves = 0;
  const double* last = nullptr;
  for (int k = 0; k < 4000; ++k) {
    sim.run_steps(1);
    const double* now = sim.probe_data()[0].t.data();
    moves += now != last;
    last = now;
  }
  EXPECT_EQ(sim.probe_data()[0].samples(), 4000u);
  EXPECT_LE(moves, 16u);
}

TEST(RunApi, AFailedRunReportsItsFailureAndKeepsItsData) {
  frontend::Network net(0);
  models::CartPendulumParams p;
  p.initial_state = Eigen::Vector4d(0, 0, 0.1, 0);
  net.node("plant", std::make_shared<models::CartPendulum>(p));
  net.probe("state", *net.find_node("plant"));
  const RunReport r = run(net, seconds(10.0));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.status.find("failed: node 'plant' at t = "), std::string::npos) << r.status;
  EXPECT_GT(r.probe("state").samples(), 100u);
  EXPECT_LT(r.steps, 10000u);
}

TEST(RunApi, ErrorsNameTheObjectAsTheCliDoes) {
  frontend::Network net = flagship_in_code();
  net.metric("x", "nope");
  try {
    run(net, seconds(0.1));
    FAIL() << "an unknown probe was accepted";
  } catch (const BuildError& e) {
    EXPECT_STREQ(e.what(), "metric 'x': unknown probe 'nope' (probes: state, force, ctrl_spikes)");
  }
  try {
    run(flagship_in_code(), seconds(0.1, "no_such_backend"));
    FAIL() << "an unknown backend was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown backend 'no_such_backend'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(net.metric("y", "state").band(1.5), ValidationError);
}

// On the loihi backend a neuron fires once every whole number of steps (loihi.md 1d), so every
// rate of its tuning curves is 1 / (k dt); the reference LIF's rates are not.
TEST(RunApi, TheLoihiBackendsTuningCurvesAreTheChips) {
  const frontend::Network net = flagship_in_code();
  const RunReport chip = run(net, seconds(0.01, "loihi"));
  const RunReport reference = run(net, seconds(0.01));
  ASSERT_EQ(chip.tuning.size(), 1u);
  const Eigen::MatrixXd& rates = chip.tuning[0].rates;
  std::size_t firing = 0, off_grid = 0;
  for (Eigen::Index i = 0; i < rates.size(); ++i) {
    const double r = rates.data()[i];
    if (r == 0) continue;
    ++firing;
    const double steps = 1.0 / (r * chip.dt);
    EXPECT_NEAR(steps, std::round(steps), 1e-6) << "rate " << r;
    const double ref = reference.tuning[0].rates.data()[i];
    off_grid +=
        ref > 0 && std::abs(1.0 / (ref * chip.dt) - std::round(1.0 / (ref * chip.dt))) > 1e-6;
  }
  EXPECT_GT(firing, 1000u);
  EXPECT_GT(off_grid, 1000u);  // the reference's are the ideal LIF curve
}

}  // namespace
}  // namespace nefsim
