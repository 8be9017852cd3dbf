#pragma once
// `nefsim run MODEL.yaml`: load the file, run it through the library's run API
// (nefsim/run/simulation.hpp), print a short summary and write the run folder.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/frontend/model_file.hpp"

namespace nefsim::cli {

struct RunArguments {
  std::string model_path;
  std::optional<double> duration, dt;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> out_dir;
  std::string backend = "reference";
  std::string chip;                           // --chip: the loihi backend's chip profile
  std::vector<frontend::Override> overrides;  // --set KEY.PATH=VALUE, in order
  /// --tdp: the CPU's thermal design power in watts, for the CPU energy estimate. The
  /// default, 65 W, is a desktop processor's; pass your CPU's.
  double tdp_watts = 65.0;
  std::string decoder_cache;  // --decoder-cache DIR: reuse decoders solved by earlier runs
  std::string sweep_row;      // --sweep-row ID (hidden; nefsim sweep passes it): into summary.json
  bool probe_files = true;    // false with --summary-only: DIR gets summary.json and tuning/ only
};

/// The model file at `path` with the overrides and --seed applied, and its step: --dt, else
/// the file's (> 0).
frontend::ModelFile load_model(const std::string& path,
                               const std::vector<frontend::Override>& overrides,
                               std::optional<std::uint64_t> seed, std::optional<double> dt);

/// Runs the model and prints a short summary; returns the process exit code. Throws
/// nefsim::Error for anything the user must fix, and SimulationError (after writing the
/// outputs) when the run failed.
int run_command(const RunArguments& arguments);

}  // namespace nefsim::cli
