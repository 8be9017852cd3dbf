#pragma once
// `nefsim sweep SPEC.yaml [--jobs N] [--out DIR] [--list] [--keep-runs] [--timeout S]
// [--restart] [--allow-failures]`: runs the rows of a sweep spec that DIR does not already hold
// through the library's sweep (nefsim/run/sweep.hpp) and prints what it wrote.

#include <cstddef>
#include <optional>
#include <string>

namespace nefsim::cli {

struct SweepArguments {
  std::string spec_path;
  std::size_t jobs = 1;
  std::optional<std::string> out_dir;     // default: out/<spec name>
  bool list = false;                      // print the rows, run nothing
  bool keep_runs = false;                 // keep DIR/runs/<row> (also the spec's keep_runs)
  std::optional<double> timeout_seconds;  // per row (overrides the spec's timeout)
  bool restart = false;         // run every row, even those an earlier sweep into DIR finished
  bool allow_failures = false;  // exit 0 with failed rows (also the spec's allow_failures)
};

/// The exit status of a sweep with failed rows that are not allowed.
constexpr int kRowsFailedExitStatus = 3;

/// Returns the exit status: 0, or kRowsFailedExitStatus. A sweep ended by SIGTERM, SIGINT or
/// SIGHUP ends this process with that signal once the finished rows are written.
int sweep_command(const SweepArguments& opt);

}  // namespace nefsim::cli
