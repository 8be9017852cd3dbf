// `nefsim sweep` and `nefsim run --set`, through the command line: spec expansion (grids,
// zipped axes, seeds), key-path overrides and their errors, the same numbers whatever
// --jobs, a failing row recorded without stopping the sweep, the CSV and Markdown tables,
// the CPU figures of a run's summary, and sweeps that survive: resume, --restart, SIGTERM
// and kill -9 keeping the finished rows and leaving no row running, timeouts, the exit status.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "cli_runner.hpp"
#include "nefsim/run/sweep.hpp"
#include "test_files.hpp"

extern char** environ;

namespace nefsim::test {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir()
      : path(fs::temp_directory_path() /
             ("nefsim-sweep-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++))) {
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.push_back(cell), cell.clear();
      else cell += c;
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

const std::string kModel = R"(
seed: 3
dt: 0.001
duration: 1.0
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 0.5}}}
  - {name: sink, size_in: 1}
ensembles:
  - {name: a, n_neurons: 20, dimensions: 1}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: sink}
probes:
  - {name: x, target: sink}
  - {name: s, target: stim}
metrics:
  - {name: x, type: control, signal: x, reference: 1.0}
)";

// Two axes make a grid (the first slowest), a zip group varies its paths together, and every
// point runs once per seed and backend.
TEST(Sweep, ExpandsGridsZipsSeedsAndBackendsInOrder) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  write(dir.path / "spec.yaml", R"(
model: m.yaml
axes:
  ensembles.a.n_neurons: [10, 20]
  connections.1.synapse: [0.005, 0.01, 0.02]
zip:
  - {ensembles.a.radius: [1, 2], nodes.stim.output.sine.amplitude: [0.5, 1.0]}
seeds: [0, 1]
backends: [reference]
)");
  const CliResult r = run_cli("sweep " + (dir.path / "spec.yaml").string() + " --list");
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> lines;
  std::stringstream in(r.output);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 2u * 3u * 2u * 2u);
  EXPECT_EQ(lines[0],
            "0: backend reference, seed 0, ensembles.a.n_neurons=10, connections.1.synapse=0.005, "
            "ensembles.a.radius=1, nodes.stim.output.sine.amplitude=0.5");
  EXPECT_EQ(lines[1],
            "1: backend reference, seed 1, ensembles.a.n_neurons=10, connections.1.synapse=0.005, "
            "ensembles.a.radius=1, nodes.stim.output.sine.amplitude=0.5");
  EXPECT_EQ(lines[2],
            "2: backend reference, seed 0, ensembles.a.n_neurons=10, connections.1.synapse=0.005, "
            "ensembles.a.radius=2, nodes.stim.output.sine.amplitude=1.0");
  EXPECT_EQ(lines[23],
            "23: backend reference, seed 1, ensembles.a.n_neurons=20, connections.1.synapse=0.02, "
            "ensembles.a.radius=2, nodes.stim.output.sine.amplitude=1.0");
}

// A list of model files is an axis of its own, the slowest, in a "model" column.
TEST(Sweep, AListOfModelsIsTheSlowestAxis) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  write(dir.path / "n.yaml", kModel);
  write(dir.path / "spec.yaml",
        "model: [m.yaml, n.yaml]\naxes:\n  ensembles.a.n_neurons: [10, 20]\nbackends: [reference, "
        "loihi]\n");
  const CliResult r = run_cli("sweep " + (dir.path / "spec.yaml").string() + " --list");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(
                "0: model m.yaml, backend reference, seed (model's), ensembles.a.n_neurons=10\n"
                "1: model m.yaml, backend loihi, seed (model's), ensembles.a.n_neurons=10\n"
                "2: model m.yaml, backend reference, seed (model's), ensembles.a.n_neurons=20\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(
      r.output.find("7: model n.yaml, backend loihi, seed (model's), ensembles.a.n_neurons=20"),
      std::string::npos);
}

// Every shipped spec (examples/sweep_*.yaml and the paper's studies) reads and expands.
TEST(Sweep, EveryShippedSpecExpands) {
  std::vector<fs::path> specs{fs::path(NEFSIM_SOURCE_DIR) / "examples" /
                              "sweep_ensemble_size.yaml"};
  for (const auto& e : fs::directory_iterator(fs::path(NEFSIM_SOURCE_DIR) / "examples" / "paper"))
    if (e.path().extension() == ".yaml") specs.push_back(e.path());
  ASSERT_GE(specs.size(), 9u);
  for (const auto& spec : specs) {
    const CliResult r = run_cli("sweep " + spec.string() + " --list");
    EXPECT_EQ(r.code, 0) << spec << ": " << r.output;
    EXPECT_NE(r.output.find("0: "), std::string::npos) << spec;
  }
}

TEST(Sweep, SpecErrorsNameTheField) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  const auto error = [&](const std::string& spec) {
    write(dir.path / "spec.yaml", spec);
    return run_cli("sweep " + (dir.path / "spec.yaml").string() + " --list").output;
  };
  EXPECT_NE(error("model: m.yaml\nzip:\n  - {a.b: [1, 2], c.d: [1]}\n")
                .find("zip[0].c.d: has 1 values but 'a.b' has 2"),
            std::string::npos);
  EXPECT_NE(error("model: m.yaml\nbackends: [refrence]\n").find("unknown backend 'refrence'"),
            std::string::npos);
  EXPECT_NE(
      error("model: m.yaml\naxis: {a: [1]}\n").find("spec.yaml:2:1: axis: unknown key 'axis'"),
      std::string::npos);
  EXPECT_NE(error("axes: {a: [1]}\n").find("missing required key 'model'"), std::string::npos);
  EXPECT_NE(error("model: m.yaml\naxes: {a: [1]}\npaper_tables: [none.csv]\n")
                .find("spec.yaml:3:16: paper_tables[0].file: no such file"),
            std::string::npos);
  write(dir.path / "t.csv", "n,iae\n1,0.5\n");
  EXPECT_NE(error("model: m.yaml\naxes: {a: [1]}\npaper_tables: [{file: t.csv, axis: b}]\n")
                .find("paper_tables[0].axis: 'b' is not an axis of this spec (axes: a)"),
            std::string::npos);
  EXPECT_NE(error("model: m.yaml\npaper_tables: [t.csv]\n")
                .find("the spec has no axis for the table to match"),
            std::string::npos);
}

// sweep.json describes the sweep for its figures: the spec, the axis columns and the paper
// tables with the key column and axis each matches (by default the axis path's last part).
TEST(Sweep, WritesItsDescriptionForFigures) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  write(dir.path / "t.csv", "n_neurons,iae\n5,0.5\n");
  write(dir.path / "u.csv", "count,iae\n5,0.4\n");
  write(dir.path / "spec.yaml",
        "model: m.yaml\naxes: {ensembles.a.n_neurons: [5], ensembles.a.radius: [1]}\n"
        "paper_tables: [t.csv, {file: u.csv, key: count, axis: ensembles.a.radius}]\n");
  const CliResult r = run_cli("sweep " + (dir.path / "spec.yaml").string() + " --out " +
                              (dir.path / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const YAML::Node s = YAML::LoadFile((dir.path / "out" / "sweep.json").string());
  EXPECT_EQ(s["spec"].as<std::string>(),
            fs::absolute(dir.path / "spec.yaml").lexically_normal().string());
  ASSERT_EQ(s["axes"].size(), 2u);
  EXPECT_EQ(s["axes"][0].as<std::string>(), "ensembles.a.n_neurons");
  ASSERT_EQ(s["paper_tables"].size(), 2u);
  EXPECT_EQ(s["paper_tables"][0]["file"].as<std::string>(),
            fs::absolute(dir.path / "t.csv").lexically_normal().string());
  EXPECT_EQ(s["paper_tables"][0]["key"].as<std::string>(), "n_neurons");
  EXPECT_EQ(s["paper_tables"][0]["axis"].as<std::string>(), "ensembles.a.n_neurons");
  EXPECT_EQ(s["paper_tables"][1]["key"].as<std::string>(), "count");
  EXPECT_EQ(s["paper_tables"][1]["axis"].as<std::string>(), "ensembles.a.radius");
}

// Same rows, same numbers on 1 and 2 jobs (each row is its own process); a row whose key path
// does not exist, or whose plant falls, is recorded with its reason and the others run.
TEST(Sweep, RowsGiveTheSameNumbersWhateverTheJobsAndFailuresAreRecorded) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  write(dir.path / "spec.yaml", R"(
model: m.yaml
axes:
  ensembles.a.n_neurons: [5, 40]
  ensembles.a.radius: [1, "{uniform: [0, 1]}"]
seeds: [0, 7]
columns: [x.iae, x.itae, spikes_per_neuron, wall_seconds, peak_allocated_mib]
)");
  std::vector<std::vector<std::vector<std::string>>> tables;
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir.path / (std::string("out") + jobs);
    const CliResult r = run_cli("sweep " + (dir.path / "spec.yaml").string() + " --jobs " + jobs +
                                " --out " + out.string());
    ASSERT_EQ(r.code, 3) << r.output;  // rows failed
    EXPECT_NE(r.output.find("8 rows (0 kept from the earlier sweep), 4 failed"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("rows done, 4 failed"), std::string::npos) << r.output;
    tables.push_back(csv_rows(read_file(out / "results.csv")));
    EXPECT_FALSE(fs::exists(out / "runs"));
  }
  const auto& t = tables[0];
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0],
            (std::vector<std::string>{"ensembles.a.n_neurons", "ensembles.a.radius", "seed",
                                      "backend", "status", "x.iae", "x.itae", "spikes_per_neuron",
                                      "wall_seconds", "peak_allocated_mib"}));
  for (std::size_t i = 1; i < t.size(); ++i) {
    SCOPED_TRACE(i);
    const bool bad_radius = t[i][1] != "1";
    if (bad_radius) {
      EXPECT_NE(t[i][4].find("ensembles[0].radius: ensemble 'a': expected a number"),
                std::string::npos)
          << t[i][4];
      EXPECT_EQ(t[i][5], "");
    } else {
      EXPECT_EQ(t[i][4], "ok");
      EXPECT_FALSE(t[i][5].empty());
      EXPECT_GT(std::stod(t[i][9]), 0.0);  // peak allocated MiB, measured in the row's process
    }
    // Everything but the timing is the same on both job counts.
    for (std::size_t c = 0; c < 8; ++c) EXPECT_EQ(t[i][c], tables[1][i][c]) << t[0][c];
  }
  // The seed column and the model's seed: rows differ by seed, not by job.
  EXPECT_EQ(t[1][2], "0");
  EXPECT_EQ(t[2][2], "7");
  EXPECT_NE(t[1][5], t[2][5]);
  const std::string md = read_file(dir.path / "out1" / "results.md");
  EXPECT_EQ(md.substr(0, md.find('\n')),
            "| ensembles.a.n_neurons | ensembles.a.radius | seed | backend | status | x.iae | "
            "x.itae | spikes_per_neuron | "
            "wall_seconds | peak_allocated_mib |");
  const YAML::Node json = YAML::LoadFile((dir.path / "out1" / "results.json").string());
  ASSERT_EQ(json.size(), 8u);
  EXPECT_EQ(json[0]["status"].as<std::string>(), "ok");
  EXPECT_TRUE(json[2]["x.iae"].IsNull());
}

// A row whose pole falls keeps the reason and the metrics of what it ran.
TEST(Sweep, ARowWhosePoleFallsIsRecordedWithItsReason) {
  TempDir dir;
  write(dir.path / "spec.yaml",
        "model: " +
            (fs::path(NEFSIM_SOURCE_DIR) / "examples" / "cartpole_spiking_lqr.yaml").string() +
            "\naxes:\n  ensembles.ctrl.n_neurons: [2, 16]\nseeds: [0]\nduration: 2.0\n"
            "columns: [theta.iae]\n");
  const CliResult r = run_cli("sweep " + (dir.path / "spec.yaml").string() + " --out " +
                              (dir.path / "out").string());
  ASSERT_EQ(r.code, 3) << r.output;
  const auto t = csv_rows(read_file(dir.path / "out" / "results.csv"));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1][3].rfind("failed: node 'plant' at t = ", 0), 0u) << t[1][3];
  EXPECT_NE(t[1][3].find("link 1 fell"), std::string::npos);
  EXPECT_FALSE(t[1][4].empty());  // the metrics of the part it ran
  EXPECT_EQ(t[2][3], "ok");
}

// --set reaches named list items and nested maps; a path that does not exist, or a value
// that does not validate, names the override.
TEST(Sweep, RunSetOverridesValuesAndNamesBadPaths) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  const std::string m = (dir.path / "m.yaml").string();
  const CliResult ok =
      run_cli("run " + m +
              " --set ensembles.a.n_neurons=7 --set nodes.stim.output.sine.amplitude=0.25 --out " +
              (dir.path / "o").string());
  ASSERT_EQ(ok.code, 0) << ok.output;
  const YAML::Node s = YAML::LoadFile((dir.path / "o" / "summary.json").string());
  EXPECT_EQ(s["ensembles"]["a"]["n_neurons"].as<int>(), 7);
  EXPECT_EQ(s["overrides"][1].as<std::string>(), "nodes.stim.output.sine.amplitude=0.25");
  const CliResult bad = run_cli("run " + m + " --set ensembles.b.n_neurons=7");
  EXPECT_NE(
      bad.output.find(
          "--set ensembles.b.n_neurons=7: 'ensembles' has no item 'b' (names: a, or an index)"),
      std::string::npos)
      << bad.output;
  EXPECT_NE(run_cli("run " + m + " --set ensembles.a.n_neurons=-3")
                .output.find("--set ensembles.a.n_neurons=-3:1:1: ensembles[0].n_neurons: ensemble "
                             "'a': must be >= 1"),
            std::string::npos);
  EXPECT_NE(run_cli("run " + m + " --set ensembles.a.n_neuron=3")
                .output.find("unknown key 'n_neuron' (did you mean 'n_neurons'?)"),
            std::string::npos);
  EXPECT_NE(run_cli("run " + m + " --set =3").output.find("expected KEY.PATH=VALUE"),
            std::string::npos);
}

// The CPU figures of a run: energy = wall x utilization x TDP, utilization = CPU time over
// wall time and cores, spikes per neuron over every ensemble.
TEST(Sweep, RunSummariesCarryTheCpuFigures) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  const CliResult r = run_cli("run " + (dir.path / "m.yaml").string() + " --tdp 10 --out " +
                              (dir.path / "o").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const YAML::Node cpu = YAML::LoadFile((dir.path / "o" / "summary.json").string())["cpu"];
  const double wall = cpu["wall_seconds"].as<double>(), util = cpu["cpu_utilization"].as<double>();
  EXPECT_GT(wall, 0.0);
  EXPECT_GT(util, 0.0);
  EXPECT_LE(util, 1.0);
  EXPECT_DOUBLE_EQ(cpu["tdp_watts"].as<double>(), 10.0);
  EXPECT_NEAR(cpu["cpu_energy_j"].as<double>(), wall * util * 10.0, 1e-9 * wall * 10.0);
  EXPECT_GT(cpu["peak_allocated_mib"].as<double>(), 0.0);
  EXPECT_GT(cpu["peak_rss_mib"].as<double>(), cpu["peak_allocated_mib"].as<double>() * 0.5);
  const YAML::Node ens =
      YAML::LoadFile((dir.path / "o" / "summary.json").string())["ensembles"]["a"];
  EXPECT_DOUBLE_EQ(cpu["spikes_per_neuron"].as<double>(), ens["spikes_per_neuron"].as<double>());
  EXPECT_NE(run_cli("run " + (dir.path / "m.yaml").string() + " --tdp 0")
                .output.find("--tdp must be > 0"),
            std::string::npos);
}

// --- Sweeps that survive and resume.

// kModel with its probe sampled every 10 ms, so that a row of a long duration does not fill
// the memory before it is killed.
const std::string kSampledModel = R"(
seed: 3
dt: 0.001
duration: 1.0
nodes:
  - {name: stim, output: {sine: {frequency: 1.0, amplitude: 0.5}}}
  - {name: sink, size_in: 1}
ensembles:
  - {name: a, n_neurons: 20, dimensions: 1}
connections:
  - {pre: stim, post: a}
  - {pre: a, post: sink}
probes:
  - {name: x, target: sink, sample_every: 0.01}
metrics:
  - {name: x, type: control, signal: x, reference: 1.0}
)";

// A spec over kSampledModel's duration (written to m.yaml): a 0.1 s row runs in a blink, a
// 1e6 s one outlasts any test (it is killed first).
std::string duration_spec(const fs::path& dir, const std::string& durations,
                          const std::string& more = "") {
  write(dir / "m.yaml", kSampledModel);
  return "model: m.yaml\naxes:\n  duration: " + durations + "\nseeds: [0]\ncolumns: [x.iae]\n" +
         more;
}

// The rows of results.csv, without its header.
std::size_t data_rows(const fs::path& csv) {
  const std::size_t n = csv_rows(read_file(csv)).size();
  return n ? n - 1 : 0;
}

// The command line started in the background with its output in `log`, for the tests that
// signal a sweep while it runs.
pid_t start_cli(const std::string& args, const fs::path& log) {
  const std::string command =
      "exec " + std::string(NEFSIM_CLI) + " " + args + " >" + log.string() + " 2>&1";
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

// The processes running a row of the sweep into `out`: their command lines name out/runs/.
// (A zombie's command line is empty: only processes still running count.)
std::vector<pid_t> row_processes(const fs::path& out) {
  const std::string needle = (out / "runs").string() + "/";
  std::vector<pid_t> pids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (read_file(e.path() / "cmdline").find(needle) != std::string::npos)
      pids.push_back(std::stoi(name));
  }
  return pids;
}

template <class Condition>
bool eventually(Condition done, double seconds = 30) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Row folders an earlier sweep left (kept with keep_runs) never lend their summaries to this
// sweep's rows: row 0, once ok, now fails before it writes a summary, and is reported so.
TEST(Sweep, AnEarlierSweepsRowFolderIsNotTakenForThisSweepsRow) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  const fs::path out = dir.path / "out";
  const std::string args = "sweep " + (dir.path / "spec.yaml").string() + " --out " + out.string();
  write(dir.path / "spec.yaml",
        "model: m.yaml\naxes: {ensembles.a.n_neurons: [5]}\nduration: 0.1\nkeep_runs: true\n");
  ASSERT_EQ(run_cli(args).code, 0);
  ASSERT_TRUE(fs::exists(out / "runs" / "0000" / "summary.json"));
  write(dir.path / "spec.yaml",
        "model: m.yaml\naxes: {ensembles.a.n_neurons: [0]}\nduration: 0.1\nkeep_runs: true\n");
  const CliResult r = run_cli(args);
  EXPECT_EQ(r.code, 3) << r.output;
  const auto t = csv_rows(read_file(out / "results.csv"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NE(t[1][3].find("ensemble 'a': must be >= 1 (got 0)"), std::string::npos) << t[1][3];
}

// A summary that was not written for its row (here by a stand-in for nefsim that ignores
// --sweep-row) is refused, and not recorded as finished: the next sweep runs the row again.
TEST(Sweep, ASummaryWrittenForAnotherRowIsRefused) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  write(dir.path / "spec.yaml", "model: m.yaml\naxes: {ensembles.a.n_neurons: [5]}\n");
  const fs::path fake = dir.path / "fake-nefsim";
  write(fake,
        "#!/bin/sh\nwhile [ $# -gt 0 ]; do [ \"$1\" = --out ] && out=$2; shift; done\n"
        "mkdir -p \"$out\" && echo '{\"status\": \"ok\", \"sweep_row\": \"another:0\"}' > "
        "\"$out/summary.json\"\n");
  fs::permissions(fake, fs::perms::owner_all);
  SweepOptions o;
  o.out_dir = (dir.path / "out").string();
  o.executable = fake.string();
  const SweepResult r = run_sweep(load_sweep_spec((dir.path / "spec.yaml").string()), o);
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_NE(r.results[0].status.find("written for sweep row 'another:0', not for this one"),
            std::string::npos)
      << r.results[0].status;
  EXPECT_TRUE(r.results[0].transient);
  EXPECT_EQ(read_file(dir.path / "out" / "sweep-state.jsonl").find("\"row\""), std::string::npos);
}

// The same spec into the same folder runs nothing again; a changed axis value runs only the
// rows that have it; --restart and another executable run every row.
TEST(Sweep, ASecondSweepIntoTheFolderResumes) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  const fs::path spec = dir.path / "spec.yaml", out = dir.path / "out";
  const std::string args = "sweep " + spec.string() + " --jobs 2 --out " + out.string();
  const auto spec_text = [](const std::string& sizes) {
    return "model: m.yaml\naxes:\n  ensembles.a.n_neurons: " + sizes +
           "\nseeds: [0, 1]\nduration: 0.1\n"
           "columns: [x.iae, wall_seconds]\n";
  };
  write(spec, spec_text("[5, 10]"));
  CliResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 rows (0 kept from the earlier sweep), 0 failed"), std::string::npos)
      << r.output;
  const std::string first = read_file(out / "results.csv");

  r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 of 4 rows kept"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0/0 rows done"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(out / "results.csv"), first);  // the wall times too: nothing ran again

  write(spec, spec_text("[5, 12]"));
  r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 of 4 rows kept"), std::string::npos) << r.output;
  const auto before = csv_rows(first), after = csv_rows(read_file(out / "results.csv"));
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after[1], before[1]);  // n_neurons 5: kept
  EXPECT_EQ(after[2], before[2]);
  EXPECT_EQ(after[3][0], "12");
  EXPECT_EQ(after[3][3], "ok");

  r = run_cli(args + " --restart");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 rows (0 kept from the earlier sweep)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("resuming"), std::string::npos) << r.output;

  // A rebuilt nefsim may give other numbers: a copy of the executable counts as another one.
  const fs::path copy = dir.path / "nefsim-copy";
  fs::copy_file(NEFSIM_CLI, copy);
  SweepOptions o;
  o.out_dir = out.string();
  o.executable = copy.string();
  const SweepResult other = run_sweep(load_sweep_spec(spec.string()), o);
  EXPECT_EQ(other.kept(), 0u);
  EXPECT_EQ(other.finished(), 4u);
  EXPECT_EQ(other.failed(), 0u);
}

// SIGTERM ends the running row with the sweep, which exits on the signal; the table, which
// grows as rows finish, keeps the finished ones. A second sweep into the folder meanwhile is
// refused.
TEST(Sweep, SigtermEndsTheRowsAndKeepsTheFinishedOnes) {
  TempDir dir;
  write(dir.path / "spec.yaml", duration_spec(dir.path, "[0.1, 0.1, 1e6, 1e6]"));
  const fs::path out = dir.path / "out", log = dir.path / "log.txt";
  const std::string args =
      "sweep " + (dir.path / "spec.yaml").string() + " --jobs 1 --out " + out.string();
  const pid_t sweep = start_cli(args, log);
  ASSERT_TRUE(eventually([&] {
    return data_rows(out / "results.csv") == 2 && !row_processes(out).empty();
  })) << read_file(log);
  const CliResult second = run_cli(args);
  EXPECT_EQ(second.code, 1);
  EXPECT_NE(second.output.find("another sweep is running into '" + out.string() + "'"),
            std::string::npos)
      << second.output;

  ASSERT_EQ(::kill(sweep, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(waitpid(sweep, &status, 0), sweep);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_TRUE(row_processes(out).empty());  // ended and waited for before the sweep ended
  EXPECT_NE(read_file(log).find("interrupted by signal 15"), std::string::npos) << read_file(log);
  const auto t = csv_rows(read_file(out / "results.csv"));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1][3], "ok");
  EXPECT_EQ(t[2][3], "ok");
}

// kill -9 of the sweep: its rows die with it (they asked for SIGKILL when their parent dies),
// the table keeps the finished rows, and the same command resumes from them.
TEST(Sweep, KillNineKeepsTheFinishedRowsAndLeavesNoRowRunning) {
  TempDir dir;
  write(dir.path / "spec.yaml", duration_spec(dir.path, "[0.1, 0.1, 1e6]"));
  const fs::path out = dir.path / "out", log = dir.path / "log.txt";
  const std::string args =
      "sweep " + (dir.path / "spec.yaml").string() + " --jobs 1 --out " + out.string();
  const pid_t sweep = start_cli(args, log);
  ASSERT_TRUE(eventually([&] {
    return data_rows(out / "results.csv") == 2 && !row_processes(out).empty();
  })) << read_file(log);
  ASSERT_EQ(::kill(sweep, SIGKILL), 0);
  ASSERT_EQ(waitpid(sweep, nullptr, 0), sweep);
  EXPECT_TRUE(eventually([&] { return row_processes(out).empty(); }, 5));
  EXPECT_EQ(data_rows(out / "results.csv"), 2u);

  // The slow row runs again, this time into a timeout.
  const CliResult r = run_cli(args + " --timeout 0.5");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("2 of 3 rows kept"), std::string::npos) << r.output;
  const auto t = csv_rows(read_file(out / "results.csv"));
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[3][3].rfind("timed out", 0), 0u) << t[3][3];
}

// A row past its timeout is killed and recorded as failed; the others run. A timed-out row is
// the moment's result, not the row's, so a resume runs it again; --timeout overrides the spec.
TEST(Sweep, ARowThatRunsTooLongIsKilledAtItsTimeout) {
  TempDir dir;
  // Timeouts well above the short row's run time, which under a sanitizer on a loaded machine
  // can take a second.
  write(dir.path / "spec.yaml", duration_spec(dir.path, "[0.1, 1e6]", "timeout: 5\n"));
  const fs::path out = dir.path / "out";
  const std::string args =
      "sweep " + (dir.path / "spec.yaml").string() + " --jobs 2 --out " + out.string();
  const auto t0 = std::chrono::steady_clock::now();
  CliResult r = run_cli(args);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  EXPECT_EQ(r.code, 3) << r.output;
  auto t = csv_rows(read_file(out / "results.csv"));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1][3], "ok");
  EXPECT_EQ(t[2][3], "timed out: killed after 5 s (raise --timeout or the spec's timeout)");
  EXPECT_TRUE(row_processes(out).empty());

  r = run_cli(args + " --timeout 3");
  EXPECT_NE(r.output.find("1 of 2 rows kept"), std::string::npos) << r.output;
  t = csv_rows(read_file(out / "results.csv"));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[2][3], "timed out: killed after 3 s (raise --timeout or the spec's timeout)");
}

// Failed rows make the exit status 3, unless --allow-failures or the spec's allow_failures.
TEST(Sweep, FailedRowsMakeTheExitStatusThreeUnlessAllowed) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  const std::string spec = "model: m.yaml\naxes: {ensembles.a.n_neurons: [0, 5]}\nduration: 0.1\n";
  write(dir.path / "spec.yaml", spec);
  const std::string args =
      "sweep " + (dir.path / "spec.yaml").string() + " --out " + (dir.path / "out").string();
  CliResult r = run_cli(args);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("exit status 3: 1 row failed"), std::string::npos) << r.output;
  r = run_cli(args + " --allow-failures");
  EXPECT_EQ(r.code, 0) << r.output;
  write(dir.path / "spec.yaml", spec + "allow_failures: true\n");
  r = run_cli(args);
  EXPECT_EQ(r.code, 0) << r.output;
}

// Negative counts are refused, not read as 2^64 - 1.
TEST(Sweep, NegativeJobsAndSeedsAreRefused) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  write(dir.path / "spec.yaml", "model: m.yaml\n");
  const std::string m = (dir.path / "m.yaml").string(), spec = (dir.path / "spec.yaml").string();
  for (const std::string& args : {"sweep " + spec + " --jobs -1", "sweep " + spec + " -j 0"}) {
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("nefsim: error: --jobs must be a whole number >= 1 (got "),
              std::string::npos)
        << r.output;
  }
  for (const std::string& args :
       {"run " + m + " --seed -1", "map " + m + " --seed=-1", "run " + m + " --seed 1.5"}) {
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("nefsim: error: --seed must be a whole number >= 0 (got "),
              std::string::npos)
        << r.output;
  }
  EXPECT_NE(run_cli("sweep " + spec + " --timeout 0")
                .output.find("--timeout must be > 0 seconds (got 0)"),
            std::string::npos);
}

// A spec of 1e10 rows is refused from its row count, before any row is made.
TEST(Sweep, ASpecOfTooManyRowsIsRefusedBeforeItsRowsAreMade) {
  TempDir dir;
  write(dir.path / "m.yaml", kModel);
  std::string spec = "model: m.yaml\naxes:\n";
  for (int a = 0; a < 10; ++a)
    spec += "  nodes.stim.p" + std::to_string(a) + ": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
  write(dir.path / "spec.yaml", spec);
  const CliResult r = run_cli("sweep " + (dir.path / "spec.yaml").string() + " --list");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("spec.yaml: the spec expands to 1e+10 rows (models x axes x seeds x "
                          "backends: 1 x 10 x 10"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("more than the 10000000 a sweep takes"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nefsim::test
