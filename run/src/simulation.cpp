#include "nefsim/run/simulation.hpp"

#include <cmath>
#include <thread>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/frontend/builder.hpp"
#include "process_figures.hpp"
#include "report_parts.hpp"

namespace nefsim {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ProcessMark ProcessMark::now() {
  return {std::chrono::steady_clock::now(), detail::process_cpu_seconds()};
}

RunOptions run_options(const frontend::ModelFile& file) {
  RunOptions o;
  o.dt = file.run.dt;
  o.duration = file.run.duration;
  o.model = file.path;
  for (const auto& ov : file.overrides) o.overrides.push_back(ov.path + "=" + ov.value);
  return o;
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

struct Simulation::State {
  RunOptions options;
  ProcessMark from;
  BuiltModel model;
  std::unique_ptr<Simulator> sim;
  double build_seconds = 0, run_seconds = 0;
  std::optional<std::string> failure;
  bool released = false;  // take_report moved the probe data out
};

Simulation::Simulation(const frontend::Network& network, RunOptions options)
    : s_(std::make_unique<State>()) {
  s_->from = options.measure_from.value_or(ProcessMark::now());
  if (!(options.tdp_watts > 0) || !std::isfinite(options.tdp_watts))
    throw Error("tdp must be > 0 watts (got " + format_number(options.tdp_watts) + ")");
  if (!(options.dt > 0) || !std::isfinite(options.dt))
    throw Error("dt must be > 0 seconds (got " + format_number(options.dt) + ")");
  s_->model = frontend::build(network, {options.dt, options.decoder_cache});
  s_->sim = backend(options.backend).compile(s_->model, {options.chip});
  s_->build_seconds = seconds_since(s_->from.wall);
  s_->options = std::move(options);
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::run_steps(std::size_t n) {
  if (s_->failure)
    throw SimulationError("the simulation failed earlier and cannot go on: " + *s_->failure);
  if (s_->released)
    throw Error("the simulation's report was taken with its probe data; it cannot run on");
  const auto t0 = std::chrono::steady_clock::now();
  try {
    s_->sim->run_steps(n);
  } catch (const SimulationError& e) {
    s_->failure = e.what();
    s_->run_seconds += seconds_since(t0);
    throw;
  }
  s_->run_seconds += seconds_since(t0);
}

void Simulation::run(double seconds) { run_steps(step_count(seconds, dt())); }

std::size_t Simulation::steps() const { return s_->sim->steps(); }
double Simulation::time() const { return s_->sim->time(); }
double Simulation::dt() const { return s_->model.dt; }
const BuiltModel& Simulation::model() const { return s_->model; }
const Simulator& Simulation::simulator() const { return *s_->sim; }
const std::vector<ProbeData>& Simulation::probe_data() const { return s_->sim->probe_data(); }

RunReport Simulation::report() const { return report_with(s_->sim->probe_data()); }

RunReport Simulation::take_report() {
  s_->released = true;
  return report_with(s_->sim->release_probe_data());
}

RunReport Simulation::report_with(std::vector<ProbeData> probes) const {
  const BuiltModel& m = s_->model;
  const Simulator& sim = *s_->sim;
  RunReport r;
  r.model = s_->options.model;
  r.overrides = s_->options.overrides;
  r.sweep_row = s_->options.sweep_row;
  r.backend = s_->options.backend;
  if (s_->failure) r.status = "failed: " + *s_->failure;
  r.seed = m.seed;
  r.dt = m.dt;
  r.steps = sim.steps();
  r.simulated_seconds = sim.time();
  r.build_seconds = s_->build_seconds;
  r.run_seconds = s_->run_seconds;
  r.real_time_factor = r.run_seconds > 0 ? r.simulated_seconds / r.run_seconds : 0.0;

  for (const BuiltNode& n : m.nodes) r.nodes.push_back(n.name);
  const auto spikes = sim.spike_counts();
  double all_spikes = 0, all_neurons = 0;
  for (std::size_t i = 0; i < m.ensembles.size(); ++i) {
    const BuiltEnsemble& e = m.ensembles[i];
    r.ensembles.push_back({e.name, e.n_neurons, e.dimensions, e.neuron->describe(), spikes[i],
                           static_cast<double>(spikes[i]) / static_cast<double>(e.n_neurons)});
    all_spikes += static_cast<double>(spikes[i]);
    all_neurons += static_cast<double>(e.n_neurons);
  }
  const auto* backend_solves = sim.decoder_solves();
  for (std::size_t i = 0; i < m.connections.size(); ++i) {
    const BuiltConnection& c = m.connections[i];
    const DecodedConnection* decoded = c.decoded();
    const SolveReport* solve = backend_solves
                                   ? ((*backend_solves)[i] ? &*(*backend_solves)[i] : nullptr)
                                   : (decoded ? &decoded->solve : nullptr);
    if (!solve) continue;
    r.decoders.push_back({c.label, *solve, c.sink == SinkKind::probe, backend_solves != nullptr,
                          c.learned()          ? describe(c.learned()->rule)
                          : c.learned_encoders ? c.learned_encoders->rule.describe()
                                               : ""});
  }
  r.gains = m.gains;
  r.probes = std::move(probes);
  r.metrics = detail::control_metrics(m, r.probes);
  r.probe_info = detail::probe_info(m);
  r.plants = detail::plants(m);
  r.warnings = sim.warnings();
  r.tuning = detail::tuning_curves(m, sim);
  r.backend_figures = sim.backend_metrics();

  // Measured last, so that they cover the work above.
  CpuFigures& cpu = r.cpu;
  cpu.wall_seconds = seconds_since(s_->from.wall);
  cpu.cpu_seconds = detail::process_cpu_seconds() - s_->from.cpu_seconds;
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  cpu.utilization = cpu.wall_seconds > 0 ? cpu.cpu_seconds / (cpu.wall_seconds * cores) : 0.0;
  cpu.tdp_watts = s_->options.tdp_watts;
  cpu.energy_j = cpu.wall_seconds * cpu.utilization * cpu.tdp_watts;
  cpu.peak_rss_mib = detail::peak_rss_mib();
  cpu.peak_allocated_mib = detail::peak_heap_mib();
  cpu.peak_allocated_method = detail::heap_meter_method();
  cpu.spikes_per_neuron = all_neurons > 0 ? all_spikes / all_neurons : 0.0;
  return r;
}

RunReport run(const frontend::Network& network, const RunOptions& options) {
  RunOptions o = options;
  if (!o.measure_from) o.measure_from = ProcessMark::now();
  if (!o.duration) throw Error(o.model + ": no duration to run; set RunOptions::duration");
  const std::size_t steps = step_count(*o.duration, o.dt);
  Simulation sim(network, std::move(o));
  try {
    sim.run_steps(steps);
  } catch (const SimulationError&) {
    // Recorded: report() says "failed: ..." and keeps the data up to the failure.
  }
  return sim.take_report();
}

}  // namespace nefsim
