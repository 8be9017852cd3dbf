#pragma once
// The run API that the nefsim command line, C++ programs and Python all call: build a
// Network, compile it on a backend (reference, loihi, loihi_float), run it, and report
// everything the run knows (run_report.hpp). Errors are nefsim::Error exceptions carrying the
// command line's messages. Nothing here is global: runs in one process are independent.
//
//   nefsim::RunOptions options;
//   options.duration = 10;
//   const nefsim::RunReport report = nefsim::run(network, options);
//   std::cout << report.metric("theta").metrics->iae;

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/backends/backend.hpp"
#include "nefsim/core/built_model.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/frontend/network.hpp"
#include "nefsim/run/run_report.hpp"

namespace nefsim {

/// A moment of this process: wall clock and CPU time, to measure a run's figures from.
struct ProcessMark {
  std::chrono::steady_clock::time_point wall;
  double cpu_seconds = 0;
  static ProcessMark now();
};

struct RunOptions {
  double dt = 0.001;
  /// Seconds to simulate, for run(); a whole number of steps of dt.
  std::optional<double> duration;
  std::string backend = "reference";
  std::string chip;  // the loihi backends' chip profile: loihi1 (default) or a profile file
  std::string decoder_cache;  // a folder of decoders solved by earlier builds; empty: none
  /// The CPU's thermal design power in watts, for the CPU energy estimate. 65 W is a desktop
  /// processor's; pass your CPU's.
  double tdp_watts = 65.0;
  /// For the report: what ran (a model file's path, or a name) and the overrides applied.
  std::string model = "network";
  std::vector<std::string> overrides;
  /// The sweep row this run is, for its summary's "sweep_row" (a sweep checks that a row's
  /// summary is its own); empty: not a sweep's row.
  std::string sweep_row;
  /// Wall and CPU time are counted from here; default: when the Simulation is made.
  /// `nefsim run` passes the moment it started, so its figures cover loading the file.
  std::optional<ProcessMark> measure_from;
};

/// The options a model file asks for: its dt and duration, its path and its overrides.
RunOptions run_options(const frontend::ModelFile& file);

/// A network built and compiled on a backend, run in as many pieces as wanted.
class Simulation {
 public:
  /// Builds and compiles; throws ValidationError, BuildError or Error.
  Simulation(const frontend::Network& network, RunOptions options);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// Runs n more steps. Throws SimulationError when the model fails, keeping the data
  /// recorded up to the failure, which report() then gives with status "failed: ...".
  void run_steps(std::size_t n);
  /// Runs `seconds` more (a whole number of steps).
  void run(double seconds);

  std::size_t steps() const;
  double time() const;
  double dt() const;
  const BuiltModel& model() const;
  const Simulator& simulator() const;
  const std::vector<ProbeData>& probe_data() const;
  /// Everything the run knows so far: metrics and tuning curves are computed here.
  RunReport report() const;
  /// The same with the probe data moved into the report instead of copied: for a run that
  /// is over, since the simulation keeps no data and cannot run on.
  RunReport take_report();

 private:
  struct State;
  RunReport report_with(std::vector<ProbeData> probes) const;
  std::unique_ptr<State> s_;
};

/// Builds, runs options.duration and reports. A failure during the run does not throw: the
/// report says "failed: ..." and keeps the data up to it. Errors before the run throw.
RunReport run(const frontend::Network& network, const RunOptions& options);

/// The number of steps of dt in `duration`; throws nefsim::Error unless it is > 0, finite and
/// a whole number of steps.
std::size_t step_count(double duration, double dt);

}  // namespace nefsim
