// The loihi backend end to end: decoded values track their inputs on the integer emulator
// about as well as on the float model of the same mapping (so quantization costs little),
// both backends agree on small models, runs are deterministic, and `nefsim map` reports.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "model_runs.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/backends/loihi_report.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/run/load.hpp"

namespace {

namespace fs = std::filesystem;
using namespace nefsim;

BuiltModel build_yaml(const std::string& name, const std::string& yaml) {
  const frontend::ModelFile f = nefsim::parse_model_text(yaml, name + ".yaml");
  return frontend::build(f.network, {f.run.dt});
}

const ProbeData& probe(const Simulator& sim, const std::string& name) {
  return test::probe_named(sim, name);
}

// RMS of y - x over samples from `skip`, with y compared against x `lag` samples earlier:
// the chip adds latency (decode_tau filters and one step per hop), which is not error.
double tracking_rmse(const ProbeData& x, const ProbeData& y, std::size_t lag, std::size_t skip) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = std::max(skip, lag); i < y.samples(); ++i, ++n) {
    const double e = y.at(i, 0) - x.at(i - lag, 0);
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(n));
}

double best_tracking_rmse(const ProbeData& x, const ProbeData& y) {
  double best = INFINITY;
  for (std::size_t lag = 0; lag < 60; ++lag) best = std::min(best, tracking_rmse(x, y, lag, 200));
  return best;
}

const char* kSineProbe = R"(
seed: 3
dt: 0.001
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 0.8}}}
ensembles:
  - {name: a, n_neurons: 100, dimensions: 1}
connections:
  - {pre: stim, post: a}
probes:
  - {name: stim, target: stim}
  - {name: a, target: a, synapse: 0.01}
  - {name: spikes, target: a.neurons, attr: spikes}
  - {name: v, target: a.neurons, attr: voltage}
)";

const char* kChannel = R"(
seed: 1
dt: 0.001
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 0.8}}}
ensembles:
  - {name: a, n_neurons: 100, dimensions: 1}
  - {name: b, n_neurons: 100, dimensions: 1}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: b, synapse: 0.005}
probes:
  - {name: stim, target: stim}
  - {name: b, target: b, synapse: 0.01}
)";

struct Runs {
  double reference, loihi, loihi_float;
};

Runs run_all(const BuiltModel& m, const std::string& out) {
  Runs r{};
  for (const char* b : {"reference", "loihi", "loihi_float"}) {
    auto sim = backend(b).compile(m);
    sim->run_steps(3000);
    const double e = best_tracking_rmse(probe(*sim, "stim"), probe(*sim, out));
    (std::string(b) == "reference" ? r.reference
     : std::string(b) == "loihi"   ? r.loihi
                                   : r.loihi_float) = e;
  }
  return r;
}

// Sine -> 100 neurons -> probe. The float run of the same mapping has the chip's decoders,
// input encoding and readout but exact arithmetic; the integer run may add quantization
// noise of the order of the weights' 8-bit step (0.2 % of the largest weight, see `nefsim
// map`), far below the decoding error, so it tracks within 25 % of the float run. Both stay
// within the 0.05 that 100 neurons decode a sine to (the reference reaches about 0.02).
TEST(LoihiBackend, DecodedSineTracksInputOnTheEmulator) {
  const Runs r = run_all(build_yaml("sine", kSineProbe), "a");
  EXPECT_LT(r.reference, 0.05);
  EXPECT_LT(r.loihi_float, 0.05);
  EXPECT_LT(r.loihi, 0.05);
  EXPECT_LT(r.loihi, 1.25 * r.loihi_float + 0.005) << "quantization costs more than it should";
}

// Ensemble -> ensemble goes through decode neurons on the chip (10 on/off pairs per
// dimension), whose spikes add noise the reference does not have: the chip's channel is
// allowed 4x the reference's error, and quantization again only a little over the float run.
TEST(LoihiBackend, CommunicationChannelThroughDecodeNeurons) {
  const Runs r = run_all(build_yaml("channel", kChannel), "b");
  EXPECT_LT(r.reference, 0.04);
  EXPECT_LT(r.loihi, 4 * r.reference + 0.02);
  EXPECT_LT(r.loihi, 1.25 * r.loihi_float + 0.005);
}

TEST(LoihiBackend, StateProbesSpikesAndVoltages) {
  const BuiltModel m = build_yaml("state", kSineProbe);
  auto sim = backend("loihi").compile(m);
  sim->run_steps(1000);
  const ProbeData& spikes = probe(*sim, "spikes");
  const ProbeData& v = probe(*sim, "v");
  ASSERT_TRUE(spikes.sparse);
  ASSERT_EQ(spikes.samples(), 1000u);
  EXPECT_EQ(spikes.index.size(), sim->spike_counts()[0]);
  EXPECT_GT(sim->spike_counts()[0], 100u * 10u);         // at least 10 Hz on average
  for (double s : spikes.nonzero) EXPECT_EQ(s, 1000.0);  // 1/dt, Nengo's spike height
  ASSERT_EQ(v.samples(), 1000u);
  for (double x : v.values) {  // voltages in threshold units: reset to 0, never above 1
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.01);  // the threshold, stored as a multiple of 64 of a scale in the thousands
  }
}

TEST(LoihiBackend, SameSeedSameBits) {
  const BuiltModel m = build_yaml("det", kChannel);
  auto a = backend("loihi").compile(m);
  auto b = backend("loihi").compile(m);
  a->run_steps(500);
  b->run_steps(200);
  b->run_steps(300);  // split runs continue exactly
  EXPECT_EQ(a->probe_data(), b->probe_data());
  EXPECT_EQ(a->backend_metrics(), b->backend_metrics());
}

TEST(LoihiBackend, CountsEventsAndEnergy) {
  const BuiltModel m = build_yaml("energy", kSineProbe);
  auto sim = backend("loihi").compile(m);
  sim->run_steps(1000);
  const auto figures = sim->backend_metrics();
  std::map<std::string, double> f(figures.begin(), figures.end());
  // 100 neurons + a 2-compartment readout: every compartment is updated every step.
  EXPECT_EQ(f["compartments"], 102);
  EXPECT_EQ(f["neuron_updates"], 102 * 1000);
  EXPECT_EQ(f["active_updates"] + f["idle_updates"], f["neuron_updates"]);
  // Each host spike touches the 100 weights of its row; each neuron spike the 2 of the
  // readout, one step later, so the last step's spikes are not delivered yet.
  const ProbeData& spikes = probe(*sim, "spikes");
  const double last = static_cast<double>(spikes.row_start[1000] - spikes.row_start[999]);
  EXPECT_EQ(f["synaptic_ops"], 100 * f["host_spikes"] + 2 * (f["spikes"] - last));
  // The on/off encoders fire about once per step together (1000 Hz per dimension).
  EXPECT_NEAR(f["host_spikes"], 1000, 5);
  const double pj = 23.6 * f["synaptic_ops"] + 81 * f["active_updates"] + 52 * f["idle_updates"] +
                    1.7 * f["routes_within_tile"] + 3.0 * f["tile_hops"];
  EXPECT_NEAR(f["energy_total_uj"], pj * 1e-6, 1e-9 + 4e-6 * f["tile_hops"]);
  EXPECT_NEAR(f["energy_per_inference_uj"], f["energy_total_uj"] / 1000, 1e-12);
}

TEST(LoihiBackend, RefusesWhatTheChipCannotRun) {
  const auto fails = [](const std::string& yaml, const std::string& needle) {
    try {
      backend("loihi").compile(build_yaml("bad", yaml));
      ADD_FAILURE() << "no error for " << needle;
    } catch (const BuildError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string base = "nodes:\n  - {name: stim, output: 0.5}\nensembles:\n";
  fails(base +
            "  - {name: a, n_neurons: 10, dimensions: 1, neuron: {type: lif_rate}}\nconnections:\n "
            " - {pre: stim, post: a}\n",
        "neuron type 'lif_rate' cannot run on the chip");
  fails(base + "  - {name: a, n_neurons: 10, dimensions: 1, neuron: {type: lif, tau_rc: 20}}\n",
        "tau_rc is too long");
  fails(base +
            "  - {name: a, n_neurons: 10, dimensions: 1}\n  - {name: b, n_neurons: 10, dimensions: "
            "1}\n"
            "connections:\n  - {pre: a, post: b, synapse: {alpha: 0.01}}\n",
        "connection 'a -> b': an Alpha synapse (Alpha(0.01)) cannot run on the chip");
  for (const std::string syn : {"{triangle: 0.01}", "{linear_filter: {num: [1], den: [0.01, 1]}}"})
    for (const char* name : {"loihi", "loihi_float"}) try {
        backend(name).compile(build_yaml(
            "bad", base +
                       "  - {name: a, n_neurons: 10, dimensions: 1}\n  - {name: b, n_neurons: 10, "
                       "dimensions: 1}\nconnections:\n  - {pre: a, post: b, synapse: " +
                       syn + "}\n"));
        ADD_FAILURE() << "no error for " << syn << " on " << name;
      } catch (const BuildError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("connection 'a -> b': a "), std::string::npos) << what;
        EXPECT_NE(what.find(" cannot run on the chip"), std::string::npos) << what;
        EXPECT_NE(what.find(syn[1] == 't' ? "Triangle(0.01)" : "LinearFilter([1], [0.01, 1])"),
                  std::string::npos)
            << what;
      }
  fails(base +
            "  - {name: a, n_neurons: 10, dimensions: 1}\n  - {name: b, n_neurons: 10, dimensions: "
            "1}\n"
            "connections:\n  - {pre: a.neurons, post: b.neurons, transform: 0.1, synapse: 0.01}\n"
            "  - {pre: a, post: b, synapse: 0.02}\n",
        "one current filter");
  fails(base +
            "  - {name: a, n_neurons: 2, dimensions: 1}\nconnections:\n  - {pre: stim, post: "
            "a.neurons, transform: [[0.1], [0.1]]}\n",
        "a node cannot drive an ensemble's neurons");
  fails(base + "  - {name: a, n_neurons: 2, dimensions: 1, initial_state: {voltage: [0, 0.5]}}\n",
        "loihi: ensemble 'a': initial_state (voltage) cannot be mapped");
  fails(base +
            "  - {name: a, n_neurons: 2, dimensions: 1, neuron: {type: regular_spiking, base: "
            "lif_rate}}\n",
        "ensemble 'a': neuron type 'regular_spiking' cannot run on the chip");
  fails(base + "  - {name: a, n_neurons: 2, dimensions: 1, neuron: izhikevich}\n",
        "ensemble 'a': neuron type 'izhikevich' cannot run on the chip");
}

TEST(LoihiBackend, FlagshipBalancesOnTheChip) {
  const frontend::ModelFile f = nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) +
                                                        "/examples/cartpole_spiking_lqr.yaml");
  const BuiltModel m = frontend::build(f.network, {f.run.dt});
  auto sim = backend("loihi").compile(m);
  sim->run_steps(10000);  // throws if the pole falls
  const ProbeData& state = probe(*sim, "state");
  EXPECT_LT(std::abs(state.at(state.samples() - 1, 2)), 0.02);  // upright at the end
}

TEST(LoihiBackend, MapReportOfTheFlagship) {
  const frontend::ModelFile f = nefsim::load_model_file(std::string(NEFSIM_SOURCE_DIR) +
                                                        "/examples/cartpole_spiking_lqr.yaml");
  const loihi::MapReport r = loihi::map_report(frontend::build(f.network, {f.run.dt}), "");
  // ctrl (100 LIF) and two readouts (ctrl -> plant and the force probe), each on its own core.
  ASSERT_EQ(r.blocks.size(), 3u);
  EXPECT_EQ(r.cores, 3u);
  EXPECT_EQ(r.chips, 1u);
  EXPECT_EQ(r.blocks[0].name, "ctrl");
  EXPECT_EQ(r.blocks[0].compartments, 100u);
  EXPECT_EQ(r.blocks[0].input_axons, 2u);          // the on/off pair of the host input
  EXPECT_EQ(r.blocks[0].output_axons, 200u);       // each neuron drives both readouts
  EXPECT_EQ(r.blocks[0].synapse_bits, 2u * 896u);  // 2 axons x 100 dense 8-bit weights
  EXPECT_EQ(r.blocks[1].object, "ctrl");
  EXPECT_EQ(r.blocks[1].input_axons, 100u);
  EXPECT_EQ(r.blocks[1].synapse_bits, 100u * 64u);
  EXPECT_NEAR(r.area_theoretical_mm2, 104.0 / 2184.0, 1e-12);
  EXPECT_NEAR(r.area_experimental_mm2, 0.41 * 104.0 / 1024.0, 1e-12);
}

TEST(LoihiBackend, CliMapJsonAndRunSummary) {
  const std::string model = std::string(NEFSIM_SOURCE_DIR) + "/examples/cartpole_spiking_lqr.yaml";
  const auto run = [](const std::string& args, std::string& out) {
    const test::CliResult r = test::run_cli(args);
    out = r.output;
    return r.code;
  };
  std::string json;
  ASSERT_EQ(run("map " + model + " --json", json), 0) << json;
  for (const char* key :
       {"\"cores\": 3", "\"chips\": 1", "\"area_theoretical_mm2\"", "\"area_experimental_mm2\"",
        "\"blocks\"", "\"object\": \"ctrl\"", "\"compartments\": 100", "\"input_axons\": 2",
        "\"output_axons\": 200", "\"synapse_bits\": 1792", "\"core\": 0"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;
  const fs::path dir =
      fs::temp_directory_path() / ("nefsim_loihi_run_" + std::to_string(::getpid()));
  std::string out;
  ASSERT_EQ(run("run " + model + " --duration 1 --backend loihi --out " + dir.string(), out), 0)
      << out;
  std::ifstream f(dir / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const char* key :
       {"\"loihi\"", "\"cores\": 3", "\"compartments\": 104", "\"synaptic_ops\"",
        "\"neuron_updates\": 104000", "\"energy_per_inference_uj\"", "\"energy_total_uj\"",
        "\"area_theoretical_mm2\"", "\"area_experimental_mm2\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key << " in\n" << summary;
  fs::remove_all(dir);
  std::string bad;
  EXPECT_NE(run("map " + model + " --chip nosuchchip", bad), 0);
  EXPECT_NE(bad.find("unknown chip profile 'nosuchchip'"), std::string::npos) << bad;
  std::string ref;
  EXPECT_NE(run("run " + model + " --duration 0.01 --chip loihi1", ref), 0);
  EXPECT_NE(ref.find("--chip applies to the loihi backend only"), std::string::npos) << ref;
}

}  // namespace
