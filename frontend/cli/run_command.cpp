#include "run_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/builder.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "allocation_meter.hpp"
#include "control_report.hpp"
#include "figure_data.hpp"
#include "outputs.hpp"
#include "resources.hpp"

namespace nefsim::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::size_t step_count(double duration, double dt) {
  if (!(duration > 0) || !std::isfinite(duration))
    throw Error("duration must be > 0 seconds (got " + format_number(duration) + ")");
  const double steps = std::round(duration / dt);
  if (steps > 1e15)
    throw Error("duration " + format_number(duration) + " s at dt " + format_number(dt) + " s is " +
                format_number(steps) + " steps, more than any run can take");
  if (std::abs(steps * dt - duration) > 1e-9 * duration)
    throw Error("duration " + format_number(duration) + " s is not a whole number of steps of dt " +
                format_number(dt) + " s");
  return static_cast<std::size_t>(steps);
}

// The paper's CPU figures, measured once when the run ends: utilization is the process's
// CPU time over wall time and over the machine's cores, so the energy wall x utilization x
// TDP is the process's share of the package's power.
struct CpuFigures {
  double wall_seconds = 0, cpu_seconds = 0;  // the whole command, up to the outputs
  double utilization = 0, energy_j = 0, spikes_per_neuron = 0;
  double peak_rss_mib = 0, peak_allocated_mib = 0;
};

struct RunRecord {
  const frontend::ModelFile* file;
  const BuiltModel* model;
  const Simulator* sim;
  double build_seconds, run_seconds;
  std::string status;
  std::vector<MetricResult> metrics;
  CpuFigures cpu;
};

CpuFigures measure_cpu(const RunOptions& opt, const RunRecord& r, double wall_seconds, double cpu_seconds) {
  CpuFigures f;
  f.wall_seconds = wall_seconds;
  f.cpu_seconds = cpu_seconds;
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  f.utilization = wall_seconds > 0 ? cpu_seconds / (wall_seconds * cores) : 0.0;
  f.energy_j = wall_seconds * f.utilization * opt.tdp_watts;
  double spikes = 0, neurons = 0;
  const auto counts = r.sim->spike_counts();
  for (std::size_t i = 0; i < r.model->ensembles.size(); ++i) {
    spikes += static_cast<double>(counts[i]);
    neurons += static_cast<double>(r.model->ensembles[i].n_neurons);
  }
  f.spikes_per_neuron = neurons > 0 ? spikes / neurons : 0.0;
  f.peak_rss_mib = peak_rss_mib();
  f.peak_allocated_mib = static_cast<double>(peak_heap_bytes()) / (1024.0 * 1024.0);
  return f;
}

// The decoders a connection runs with: the backend's own solve if it made one.
const SolveReport* solve_of(const RunRecord& r, std::size_t connection) {
  if (const auto* solves = r.sim->decoder_solves()) {
    const auto& s = (*solves)[connection];
    return s ? &*s : nullptr;
  }
  const auto& s = r.model->connections[connection].solve;
  return s ? &*s : nullptr;
}

std::string summary_json(const RunOptions& opt, const RunRecord& r, const std::string& tuning_json) {
  const BuiltModel& m = *r.model;
  const double sim_seconds = r.sim->time();
  JsonObject ensembles;
  const auto spikes = r.sim->spike_counts();
  for (std::size_t i = 0; i < m.ensembles.size(); ++i) {
    const auto& e = m.ensembles[i];
    JsonObject o;
    o.add("n_neurons", static_cast<std::uint64_t>(e.n_neurons))
        .add("dimensions", static_cast<std::uint64_t>(e.dimensions))
        .add("neuron", e.neuron->describe())
        .add("spikes", spikes[i])
        .add("spikes_per_neuron", static_cast<double>(spikes[i]) / static_cast<double>(e.n_neurons));
    ensembles.add_raw(e.name, o.str());
  }
  JsonObject decoders;
  for (std::size_t i = 0; i < m.connections.size(); ++i) {
    const SolveReport* solve = solve_of(r, i);
    if (!solve) continue;
    JsonObject o;
    o.add("solver", solve->solver).add("method", solve->method)
        .add("n_eval_points", static_cast<std::uint64_t>(solve->n_eval_points))
        .add("rmse", solve->rmses.size() ? solve->rmses.mean() : 0.0)
        .add("seconds", solve->seconds);
    // A learning connection's decoders are where learning starts; its weights probe shows the rest.
    if (m.connections[i].learning) o.add("learning_rule", m.connections[i].learning->rule.describe());
    decoders.add_raw(m.connections[i].label, o.str());
  }
  JsonObject probes;
  if (opt.probe_files)
    for (const auto& p : r.sim->probe_data()) probes.add(p.name, "probes/" + p.name + ".csv");
  JsonObject backend_figures;
  for (const auto& [key, value] : r.sim->backend_metrics()) backend_figures.add(key, value);
  std::vector<std::string> warnings;
  for (const auto& w : r.sim->warnings()) warnings.push_back(json_string(w));
  const CpuFigures& cpu = r.cpu;
  JsonObject cpu_json;
  cpu_json.add("wall_seconds", cpu.wall_seconds)
      .add("cpu_seconds", cpu.cpu_seconds)
      .add("cpu_utilization", cpu.utilization)
      .add("tdp_watts", opt.tdp_watts)
      .add("cpu_energy_j", cpu.energy_j)
      .add("peak_rss_mib", cpu.peak_rss_mib)
      .add("peak_allocated_mib", cpu.peak_allocated_mib)
      .add("peak_allocated_method", heap_meter_method())
      .add("spikes_per_neuron", cpu.spikes_per_neuron);
  std::vector<std::string> overrides;
  for (const auto& o : opt.overrides) overrides.push_back(json_string(o.path + "=" + o.value));
  JsonObject s;
  s.add("model", opt.model_path)
      .add("status", r.status)
      .add("backend", opt.backend)
      .add("seed", m.seed)
      .add("dt", m.dt)
      .add("steps", static_cast<std::uint64_t>(r.sim->steps()))
      .add("simulated_seconds", sim_seconds)
      .add("build_seconds", r.build_seconds)
      .add("run_seconds", r.run_seconds)
      .add("real_time_factor", r.run_seconds > 0 ? sim_seconds / r.run_seconds : 0.0)
      .add("peak_rss_mib", cpu.peak_rss_mib)
      .add_raw("cpu", cpu_json.str())
      .add_raw("overrides", json_array(overrides))
      .add_raw("ensembles", ensembles.str())
      .add_raw("decoders", decoders.str())
      .add_raw("gains", gains_json(*r.file))
      .add_raw("metrics", metrics_json(r.metrics))
      .add_raw("probes", probes.str())
      .add_raw("warnings", json_array(warnings))
      // For figures (nefsim plot): what each probe holds, the plants, the metrics' probes and
      // the ensembles' tuning curves.
      .add_raw("probe_info", probe_info_json(m))
      .add_raw("plants", plants_json(m))
      .add_raw("metric_specs", metric_specs_json(*r.file))
      .add_raw("tuning", tuning_json);
  if (!r.sim->backend_metrics().empty()) s.add_raw(opt.backend, backend_figures.str());
  return s.str() + "\n";
}

void write_outputs(const std::string& dir, const RunOptions& opt, const RunRecord& r) {
  if (opt.probe_files) {
    std::error_code ec;
    std::filesystem::create_directories(dir + "/probes", ec);
    if (ec) throw Error("cannot create output folder '" + dir + "/probes': " + ec.message());
    for (const auto& p : r.sim->probe_data()) write_probe_csv(dir + "/probes", p);
  }
  const std::string tuning = write_tuning_curves(dir, *r.model);
  write_file_atomically(dir + "/summary.json", summary_json(opt, r, tuning));
}

void print_summary(const RunOptions& opt, const RunRecord& r, const std::string& model_path) {
  const BuiltModel& m = *r.model;
  std::printf("nefsim run %s\n", model_path.c_str());
  const auto count = [](std::size_t n, const char* what) {
    return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
  };
  std::printf("  built in %.3f s: %s, %s, %s\n", r.build_seconds, count(m.ensembles.size(), "ensemble").c_str(),
              count(m.nodes.size(), "node").c_str(), count(m.probes.size(), "probe").c_str());
  for (std::size_t i = 0; i < m.connections.size(); ++i) {
    const SolveReport* solve = solve_of(r, i);
    if (solve && m.connections[i].sink != SinkKind::probe)
      std::printf("  decoders %s: rmse %.4g over %zu eval points (%.3f s)%s%s\n", m.connections[i].label.c_str(),
                  solve->rmses.size() ? solve->rmses.mean() : 0.0, solve->n_eval_points, solve->seconds,
                  r.sim->decoder_solves() ? ", solved for the backend's tuning curves" : "",
                  m.connections[i].learning ? (", then learned by " + m.connections[i].learning->rule.describe()).c_str() : "");
  }
  const double sim_seconds = r.sim->time();
  std::printf("  ran %zu steps (%.4g s simulated at dt %g) in %.4f s: %.0fx real time\n", r.sim->steps(),
              sim_seconds, m.dt, r.run_seconds, r.run_seconds > 0 ? sim_seconds / r.run_seconds : 0.0);
  const auto spikes = r.sim->spike_counts();
  for (std::size_t i = 0; i < m.ensembles.size(); ++i)
    std::printf("  ensemble %s: %llu spikes, %.1f Hz per neuron\n", m.ensembles[i].name.c_str(),
                static_cast<unsigned long long>(spikes[i]),
                sim_seconds > 0 ? static_cast<double>(spikes[i]) / static_cast<double>(m.ensembles[i].n_neurons) / sim_seconds : 0.0);
  const auto figures = r.sim->backend_metrics();
  if (!figures.empty()) {
    std::printf("  backend figures:");
    for (std::size_t i = 0; i < figures.size(); ++i)
      std::printf("%s %s %.6g", i % 4 == 0 ? "\n   " : ",", figures[i].first.c_str(), figures[i].second);
    std::printf("\n");
  }
  for (const auto& w : r.sim->warnings()) std::printf("  warning: %s\n", w.c_str());
  print_gains(*r.file);
  print_metrics(r.metrics);
  const CpuFigures& cpu = r.cpu;
  std::printf("  peak RSS %.1f MiB, peak allocated %.1f MiB; wall %.3f s, CPU %.3f s (utilization %.1f %%), "
              "CPU energy %.3g J at %g W TDP\n",
              cpu.peak_rss_mib, cpu.peak_allocated_mib, cpu.wall_seconds, cpu.cpu_seconds, 100.0 * cpu.utilization,
              cpu.energy_j, opt.tdp_watts);
}

}  // namespace

std::pair<frontend::ModelFile, double> load_model(const std::string& path, const std::vector<frontend::Override>& overrides,
                                                  std::optional<std::uint64_t> seed, std::optional<double> dt_flag) {
  frontend::ModelFile file = frontend::load_model_file(path, overrides);
  if (seed) file.network.set_seed(*seed);
  const double dt = dt_flag.value_or(file.run.dt);
  if (!(dt > 0) || !std::isfinite(dt)) throw Error("--dt must be > 0 seconds (got " + format_number(dt) + ")");
  return {std::move(file), dt};
}

int run_command(const RunOptions& opt) {
  if (!(opt.tdp_watts > 0) || !std::isfinite(opt.tdp_watts))
    throw Error("--tdp must be > 0 watts (got " + format_number(opt.tdp_watts) + ")");
  const auto t_build = Clock::now();
  const double cpu_start = process_cpu_seconds();
  const auto [file, dt] = load_model(opt.model_path, opt.overrides, opt.seed, opt.dt);
  const std::optional<double> duration = opt.duration ? opt.duration : file.run.duration;
  if (!duration)
    throw Error(opt.model_path + ": no duration; set 'duration:' in the model file or pass --duration");
  const std::size_t steps = step_count(*duration, dt);
  const BuiltModel model = frontend::build(file.network, {dt, opt.decoder_cache});
  check_metric_indices(file, model);
  const auto sim = backend(opt.backend).compile(model, {opt.chip});
  const double build_seconds = seconds_since(t_build);

  RunRecord record{&file, &model, sim.get(), build_seconds, 0.0, "ok", {}, {}};
  const auto t_run = Clock::now();
  std::optional<std::string> failure;
  try {
    sim->run_steps(steps);
  } catch (const SimulationError& e) {
    failure = e.what();
  }
  record.run_seconds = seconds_since(t_run);
  if (failure) record.status = "failed: " + *failure;
  record.metrics = compute_metrics(file, sim->probe_data());
  record.cpu = measure_cpu(opt, record, seconds_since(t_build), process_cpu_seconds() - cpu_start);

  print_summary(opt, record, opt.model_path);
  if (opt.out_dir) {
    write_outputs(*opt.out_dir, opt, record);
    if (opt.probe_files)
      std::printf("  wrote %s/summary.json and %zu probe files in %s/probes\n", opt.out_dir->c_str(),
                  sim->probe_data().size(), opt.out_dir->c_str());
    else
      std::printf("  wrote %s/summary.json (no probe files: --summary-only)\n", opt.out_dir->c_str());
  }
  if (failure) throw SimulationError(*failure + " (data up to the failure kept)");
  return 0;
}

}  // namespace nefsim::cli
