// The nefsim command line, run as a user would: exit codes, files written, error lines.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;

using Result = nefsim::test::CliResult;
Result nefsim(const std::string& args) { return nefsim::test::run_cli(args); }
// With one environment variable set for the command, e.g. "NEFSIM_PYTHON=/x".
Result nefsim_with_env(const std::string& assignment, const std::string& args) {
  return nefsim::test::run_cli(args, assignment);
}

using nefsim::test::read_file;

fs::path temp_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("nefsim_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kExample =
    std::string(NEFSIM_SOURCE_DIR) + "/examples/communication_channel.yaml";

TEST(Cli, RunWritesProbesAndSummary) {
  const fs::path out = temp_dir("run");
  const Result r = nefsim("run " + kExample + " --duration 1 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ran 1000 steps"), std::string::npos) << r.output;

  const std::string spikes = read_file(out / "probes" / "a_spikes.csv");
  EXPECT_EQ(spikes.rfind("t,a_spikes[0],a_spikes[1],", 0), 0u);
  EXPECT_NE(spikes.find("a_spikes[99]\n"), std::string::npos);
  EXPECT_EQ(std::count(spikes.begin(), spikes.end(), '\n'), 1001);  // header + one row per step
  // Every spike of 'a' appears in its raster as a 1/dt entry, and nothing else does.
  std::size_t raster_spikes = 0;
  for (std::size_t p = spikes.find('\n'); (p = spikes.find(",1000", p)) != std::string::npos; ++p)
    ++raster_spikes;
  const std::string summary_text = read_file(out / "summary.json");
  const std::size_t at = summary_text.find("\"spikes\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::to_string(raster_spikes),
            summary_text.substr(at + 10, summary_text.find(',', at) - at - 10));
  const std::string b = read_file(out / "probes" / "b.csv");
  EXPECT_EQ(b.rfind("t,b[0]\n0.001,", 0), 0u) << b.substr(0, 40);

  const std::string summary = read_file(out / "summary.json");
  for (const char* key : {"\"build_seconds\"", "\"run_seconds\"", "\"real_time_factor\"",
                          "\"steps\": 1000", "\"peak_rss_mib\"", "\"n_neurons\": 100", "\"spikes\"",
                          "\"spikes_per_neuron\"", "\"status\": \"ok\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key << " missing in\n" << summary;
  for (const auto& entry : fs::directory_iterator(out / "probes"))
    EXPECT_NE(entry.path().extension(), ".tmp");
  fs::remove_all(out);
}

TEST(Cli, SeedFlagChangesTheSpikes) {
  const fs::path o1 = temp_dir("s1"), o2 = temp_dir("s2");
  ASSERT_EQ(nefsim("run " + kExample + " --duration 0.2 --seed 5 --out " + o1.string()).code, 0);
  ASSERT_EQ(nefsim("run " + kExample + " --duration 0.2 --seed 6 --out " + o2.string()).code, 0);
  EXPECT_NE(read_file(o1 / "probes" / "a_spikes.csv"), read_file(o2 / "probes" / "a_spikes.csv"));
  fs::remove_all(o1);
  fs::remove_all(o2);
}

TEST(Cli, BadModelFailsWithOneLocatedLine) {
  const fs::path dir = temp_dir("bad");
  std::ofstream(dir / "bad.yaml") << "ensembles:\n  - {name: a, n_neurons: -5, dimensions: 1}\n";
  const Result r = nefsim("run " + (dir / "bad.yaml").string() + " --duration 1");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("n_neurons"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(Cli, MissingFileAndBadFlagsAreErrors) {
  Result r = nefsim("run /nonexistent/model.yaml");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("/nonexistent/model.yaml"), std::string::npos) << r.output;
  r = nefsim("run " + kExample + " --dt -1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("dt"), std::string::npos) << r.output;
  r = nefsim("run " + kExample + " --duration abc");
  EXPECT_NE(r.code, 0);
  // Runs too long to take, or to record, are refused before they start.
  r = nefsim("run " + kExample + " --duration 1e12 --dt 1e-9");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("more than any run can take"), std::string::npos) << r.output;
  r = nefsim("run " + kExample + " --duration 1e5 --dt 1e-4");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("recording the probes for 1000000000 steps"), std::string::npos)
      << r.output;
  r = nefsim("frobnicate");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("unknown command 'frobnicate'"), std::string::npos) << r.output;
}

TEST(Cli, HelpAndVersion) {
  Result r = nefsim("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("run MODEL.yaml"), std::string::npos);
  r = nefsim("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--duration"), std::string::npos);
  r = nefsim("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.output.rfind("nefsim ", 0), 0u);
}

TEST(Cli, FlagshipBalancesThePoleAndReportsTheSevenMetricsAndTheGains) {
  const fs::path out = temp_dir("flagship");
  const Result r = nefsim("run " + std::string(NEFSIM_SOURCE_DIR) +
                          "/examples/cartpole_spiking_lqr.yaml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("gains plant -> ctrl: ["), std::string::npos) << r.output;
  for (const char* m :
       {"rise time", "overshoot", "settling time", "steady-state error", "IAE", "ITAE", "ISC"})
    EXPECT_NE(r.output.find(m), std::string::npos) << m << "\n" << r.output;
  const std::string summary = read_file(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"plant -> ctrl\": [["), std::string::npos) << summary;
  const std::size_t theta = summary.find("\"theta\": {");
  ASSERT_NE(theta, std::string::npos) << summary;
  for (const char* key : {"rise_time", "overshoot_percent", "settling_time", "steady_state_error",
                          "iae", "itae", "isc"})
    EXPECT_NE(summary.find("\"" + std::string(key) + "\": ", theta), std::string::npos) << key;
  // Balanced: the last recorded angle is within 0.01 rad of upright.
  const std::string state = read_file(out / "probes" / "state.csv");
  const std::string last = state.substr(state.rfind('\n', state.size() - 2) + 1);
  std::stringstream row(last);
  std::string cell;
  std::vector<double> values;
  while (std::getline(row, cell, ',')) values.push_back(std::stod(cell));
  ASSERT_EQ(values.size(), 5u) << last;
  EXPECT_LT(std::abs(values[3]), 0.01) << last;
}

/// DIR/m.yaml: an uncontrolled 1 m pole from 0.1 rad, its state probed, and metric 'theta' on
/// state[index]. The metric entry is on line 7.
fs::path falling_pole(const fs::path& dir, const std::string& duration, int index) {
  fs::path model = dir / "m.yaml";
  std::ofstream(model) << "duration: " << duration
                       << "\nnodes:\n"
                          "  - {name: plant, model: {type: cart_pendulum, links: [{mass: 1, "
                          "length: 1}], initial_angles: [0.1]}}\n"
                          "probes:\n  - {name: state, target: plant}\n"
                          "metrics:\n  - {name: theta, signal: state, index: "
                       << index << "}\n";
  return model;
}

TEST(Cli, AFallingPoleFailsTheRunAndKeepsItsOutputs) {
  const fs::path out = temp_dir("falls");
  const fs::path model = falling_pole(out, "10", 2);
  const Result r = nefsim("run " + model.string() + " --out " + (out / "run").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("node 'plant' at t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("link 1 fell"), std::string::npos) << r.output;
  const std::string summary = read_file(out / "run" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed: node 'plant' at t = "), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"theta\": {"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(out / "run" / "probes" / "state.csv"));
}

TEST(Cli, AMetricIndexOutsideItsProbeIsRefusedBeforeTheRun) {
  const fs::path model = falling_pole(temp_dir("metric_index"), "1", 4);
  const Result r = nefsim("run " + model.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("m.yaml:7:5: metrics[0]: metric 'theta': index 4 is out of range for "
                          "probe 'state', which records 4 values"),
            std::string::npos)
      << r.output;
}

TEST(Cli, TheModelFileDocsListEveryNodeModelTypeAsTheCliPrintsIt) {
  const Result r = nefsim("models");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("### `cart_pendulum`"), std::string::npos);
  const std::string docs = read_file(fs::path(NEFSIM_SOURCE_DIR) / "docs" / "model-files.md");
  const std::string begin = "<!-- nefsim models -->\n", end = "<!-- end nefsim models -->";
  const std::size_t b = docs.find(begin), e = docs.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(docs.substr(b + begin.size(), e - b - begin.size()), r.output)
      << "docs/model-files.md is out of date: paste the output of `nefsim models` between the "
         "markers";
}

TEST(Cli, ModelsNamesEachParametersDefaultAndUpdatesADocsBlock) {
  const Result r = nefsim("models");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("| `cart_mass` | number | `1` | cart mass in kg |"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| `links` | list of mappings | required |"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| `force_limit` | number | none: no limit |"), std::string::npos)
      << r.output;
  const fs::path doc = temp_dir("models_update") / "doc.md";
  std::ofstream(doc)
      << "# prose\n<!-- nefsim models -->\nstale\n<!-- end nefsim models -->\nmore prose\n";
  const Result u = nefsim("models --update " + doc.string());
  ASSERT_EQ(u.code, 0) << u.output;
  EXPECT_EQ(read_file(doc), "# prose\n<!-- nefsim models -->\n" + r.output +
                                "<!-- end nefsim models -->\nmore prose\n");
  std::ofstream(doc) << "no markers\n";
  const Result bad = nefsim("models --update " + doc.string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find(doc.string() + ": no block between"), std::string::npos) << bad.output;
}

// `nefsim plot` hands over to its Python package; what it checks itself, before, is the
// format, the folder argument and that the interpreter exists (the figures' own tests are in
// tests/plot/).
TEST(Cli, PlotChecksItsArgumentsAndInterpreterBeforeHandingOver) {
  Result r = nefsim("plot");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("nefsim: error: plot: missing RUN_OR_SWEEP_DIR"), std::string::npos)
      << r.output;
  r = nefsim("plot some_dir --format gif");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("plot: --format must be png, svg or pdf (got 'gif')"), std::string::npos)
      << r.output;
  r = nefsim_with_env("NEFSIM_PYTHON=/no/such/python", "plot some_dir");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("plot: no Python interpreter at '/no/such/python'"), std::string::npos)
      << r.output;
  r = nefsim("--help");
  EXPECT_NE(r.output.find("  plot DIR "), std::string::npos) << r.output;
}

// Issue 23: every shipped model runs with --summary-only into a folder that does not exist yet
// (models without ensembles used to fail after the run: nothing had made the folder).
TEST(Cli, EveryShippedExampleWritesItsSummaryIntoANewFolder) {
  const fs::path root = temp_dir("every_example");
  std::size_t models = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(NEFSIM_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".yaml" ||
        e.path().string().find("/profiles/") != std::string::npos)
      continue;
    const std::string text = read_file(e.path());
    if (text.find("\naxes:") != std::string::npos || text.rfind("model:", 0) == 0 ||
        text.find("\nmodel:") != std::string::npos)
      continue;  // a sweep spec
    const fs::path out = root / std::to_string(models++) / "new" / "folder";
    const Result r = nefsim("run " + e.path().string() + " --summary-only --out " + out.string());
    ASSERT_EQ(r.code, 0) << e.path() << "\n" << r.output;
    EXPECT_TRUE(fs::exists(out / "summary.json")) << e.path();
    EXPECT_FALSE(fs::exists(out / "probes")) << e.path();
  }
  EXPECT_GE(models, 25u);  // the examples at the time of writing
  fs::remove_all(root);
}

TEST(Cli, AnOutputFolderThatCannotBeWrittenIsRefusedBeforeTheRun) {
  const fs::path dir = temp_dir("unwritable");
  std::ofstream(dir / "a_file") << "x";
  Result r = nefsim("run " + kExample + " --out " + (dir / "a_file" / "run").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("nefsim: error: cannot create output folder '" +
                          (dir / "a_file" / "run").string() + "'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("ran "), std::string::npos) << "refused only after simulating:\n"
                                                      << r.output;
  r = nefsim("run " + kExample + " --out ''");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("the output folder is '' (an empty path)"), std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

TEST(Cli, ASweepSpecGivenToRunAndAModelGivenToSweepSayWhichCommandTheyNeed) {
  const std::string spec = std::string(NEFSIM_SOURCE_DIR) + "/examples/sweep_ensemble_size.yaml";
  Result r = nefsim("run " + spec);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(spec + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("this is a sweep spec (it has 'model' and 'axes'), not a model file; run "
                          "it with `nefsim sweep " +
                          spec + "`"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  r = nefsim("sweep " + kExample + " --out " + temp_dir("model_as_spec").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find(kExample + ":"), std::string::npos) << r.output;
  EXPECT_NE(
      r.output.find(
          "this is a model file (it has 'nodes'), not a sweep spec; run it with `nefsim run " +
          kExample + "`"),
      std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

}  // namespace
