#include "run_command.hpp"

#include <cmath>
#include <cstdio>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/run_folder.hpp"
#include "nefsim/run/simulation.hpp"

namespace nefsim::cli {
namespace {

std::string count(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

/// Row i of K as "k1, k2, ...".
std::string row_text(const Eigen::MatrixXd& K, Eigen::Index i) {
  std::vector<std::string> values;
  for (Eigen::Index j = 0; j < K.cols(); ++j) values.push_back(format_number(K(i, j)));
  return join(values);
}

void print_summary(const RunReport& r) {
  std::printf("nefsim run %s\n", r.model.c_str());
  std::printf("  built in %.3f s: %s, %s, %s\n", r.build_seconds,
              count(r.ensembles.size(), "ensemble").c_str(), count(r.nodes.size(), "node").c_str(),
              count(r.probe_info.size(), "probe").c_str());
  for (const DecoderReport& d : r.decoders)
    if (!d.into_probe && d.solve.n_eval_points == 0)
      std::printf("  decoders %s: %s\n", d.connection.c_str(), d.solve.solver.c_str());
    else if (!d.into_probe)
      std::printf("  decoders %s: rmse %.4g over %zu eval points (%.3f s)%s%s\n",
                  d.connection.c_str(), d.solve.rmses.size() ? d.solve.rmses.mean() : 0.0,
                  d.solve.n_eval_points, d.solve.seconds,
                  d.by_backend ? ", solved for the backend's tuning curves" : "",
                  d.learning_rule.empty() ? "" : (", then learned by " + d.learning_rule).c_str());
  // Whole factors when large ("1670x"), two digits when small ("0.15x", not "0x").
  std::printf("  ran %zu steps (%.4g s simulated at dt %g) in %.4f s: %.*fx real time\n", r.steps,
              r.simulated_seconds, r.dt, r.run_seconds, r.real_time_factor >= 10 ? 0 : 2,
              r.real_time_factor);
  for (const EnsembleReport& e : r.ensembles)
    std::printf("  ensemble %s: %llu spikes, %.1f Hz per neuron\n", e.name.c_str(),
                static_cast<unsigned long long>(e.spikes),
                r.simulated_seconds > 0 ? e.spikes_per_neuron / r.simulated_seconds : 0.0);
  if (!r.backend_figures.empty()) {
    std::printf("  backend figures:");
    for (std::size_t i = 0; i < r.backend_figures.size(); ++i)
      std::printf("%s %s %.6g", i % 4 == 0 ? "\n   " : ",", r.backend_figures[i].first.c_str(),
                  r.backend_figures[i].second);
    std::printf("\n");
  }
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
  for (const auto& [owner, K] : r.gains) {
    std::string rows;
    for (Eigen::Index i = 0; i < K.rows(); ++i) rows += (i ? "; " : "") + row_text(K, i);
    std::printf("  gains %s: [%s]\n", owner.c_str(), rows.c_str());
  }
  for (const MetricReport& m : r.metrics) std::printf("  %s\n", metric_line(m).c_str());
  const CpuFigures& cpu = r.cpu;
  char allocated[32] = "n/a";
  if (cpu.peak_allocated_mib)
    std::snprintf(allocated, sizeof allocated, "%.1f", *cpu.peak_allocated_mib);
  std::printf(
      "  peak RSS %.1f MiB, peak allocated %s MiB; wall %.3f s, CPU %.3f s (utilization %.1f %%), "
      "CPU energy %.3g J at %g W TDP\n",
      cpu.peak_rss_mib, allocated, cpu.wall_seconds, cpu.cpu_seconds, 100.0 * cpu.utilization,
      cpu.energy_j, cpu.tdp_watts);
}

}  // namespace

frontend::ModelFile load_model(const std::string& path,
                               const std::vector<frontend::Override>& overrides,
                               std::optional<std::uint64_t> seed, std::optional<double> dt_flag) {
  frontend::ModelFile file = nefsim::load_model_file(path, overrides);
  if (seed) file.network.set_seed(*seed);
  const double dt = dt_flag.value_or(file.run.dt);
  if (!(dt > 0) || !std::isfinite(dt))
    throw Error("--dt must be > 0 seconds (got " + format_number(dt) + ")");
  file.run.dt = dt;
  return file;
}

int run_command(const RunArguments& a) {
  const ProcessMark start = ProcessMark::now();
  if (!(a.tdp_watts > 0) || !std::isfinite(a.tdp_watts))
    throw Error("--tdp must be > 0 watts (got " + format_number(a.tdp_watts) + ")");
  // Before anything is built: a long run must not end in "cannot write".
  if (a.out_dir) prepare_output_folder(*a.out_dir);
  const frontend::ModelFile file = load_model(a.model_path, a.overrides, a.seed, a.dt);
  RunOptions o = run_options(file);
  if (a.duration) o.duration = a.duration;
  if (!o.duration)
    throw Error(a.model_path +
                ": no duration; set 'duration:' in the model file or pass --duration");
  o.backend = a.backend;
  o.chip = a.chip;
  o.decoder_cache = a.decoder_cache;
  o.sweep_row = a.sweep_row;
  o.tdp_watts = a.tdp_watts;
  o.measure_from = start;
  const RunReport report = run(file.network, o);

  print_summary(report);
  if (a.out_dir) {
    SummaryOptions summary;
    summary.probe_files = a.probe_files;
    write_run_folder(*a.out_dir, report, summary);
    if (a.probe_files)
      std::printf("  wrote %s/summary.json and %zu probe files in %s/probes\n", a.out_dir->c_str(),
                  report.probes.size(), a.out_dir->c_str());
    else
      std::printf("  wrote %s/summary.json (no probe files: --summary-only)\n", a.out_dir->c_str());
  }
  if (!report.ok())
    throw SimulationError(report.status.substr(report.status.find(": ") + 2) +
                          " (data up to the failure kept)");
  return 0;
}

}  // namespace nefsim::cli
