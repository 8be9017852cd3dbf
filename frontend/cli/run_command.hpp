#pragma once
// `nefsim run MODEL.yaml`: load, build, simulate, report.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "nefsim/frontend/model_file.hpp"

namespace nefsim::cli {

struct RunOptions {
  std::string model_path;
  std::optional<double> duration, dt;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> out_dir;
  std::string backend = "reference";
  std::string chip;  // --chip: the loihi backend's chip profile
};

/// The model file at `path` with --seed applied, and its step: --dt, else the file's (> 0).
std::pair<frontend::ModelFile, double> load_model(const std::string& path, std::optional<std::uint64_t> seed,
                                                  std::optional<double> dt);

/// Runs the model and prints a short summary; returns the process exit code. Throws
/// nefsim::Error for anything the user must fix.
int run_command(const RunOptions& options);

}  // namespace nefsim::cli
