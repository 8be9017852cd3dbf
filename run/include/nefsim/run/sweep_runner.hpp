#pragma once
// Running a sweep's rows: each row is one `nefsim run` child process (a nefsim executable,
// with --set, --seed and --backend), at most `jobs` at a time. A child per row isolates the
// rows (one that crashes or runs out of memory fails alone), gives each row its own peak
// RSS, CPU time and heap figures, and makes a row's numbers independent of the job count.
// The rows share a decoder cache, so decoders are solved once per distinct problem.
//
// The rows never outlive the sweep: SIGTERM, SIGINT and SIGHUP (those not ignored) are held
// while rows run and end them all, and each child asks the kernel for SIGKILL when the sweep
// dies, so that a kill -9 of the sweep leaves no row running either.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nefsim/run/sweep_spec.hpp"

namespace nefsim {

struct RowResult {
  std::string status = "ok";  // "ok", or why the row failed
  std::string seed;           // the network seed the row ran with (from its summary)
  /// Columns read from the row's summary.json, in its order: <metric>.<field>, the CPU
  /// figures and <backend>.<figure>; values as the summary wrote them (empty: no value).
  std::vector<std::pair<std::string, std::string>> fields;
  bool done = false;  // the row has a result (it ran, or it was kept); false: not run yet
  bool kept = false;  // an earlier sweep's result for the same row, taken on resume
  /// The result belongs to the moment rather than to the row (a timeout, a signal such as the
  /// OOM killer's, a summary the row did not write): a resume runs the row again.
  bool transient = false;
};

struct RowRunOptions {
  std::string out_dir;
  std::size_t jobs = 1;
  bool keep_runs = false;  // the rows write their probes too (their folders are kept)
  std::string executable;  // the nefsim executable that runs each row
  std::optional<double> timeout_seconds;  // a row running longer is killed and fails
  /// Per row, passed to it as `--sweep-row` and required in its summary.json's "sweep_row":
  /// a summary that says otherwise is not this row's and is refused.
  std::vector<std::string> row_ids;
};

/// The arguments after the executable that decide row's result: `run MODEL --backend B`,
/// its --set, --seed, --duration, --tdp and --chip (not the folders it writes to).
std::vector<std::string> row_command(const SweepSpec& spec, const SweepRow& row);

/// Runs every row whose result is not done into out_dir/runs/<row> and reads its summary,
/// calling finished(i) after each, and printing progress (rows done, failed, ETA) to stderr.
/// Returns 0, or the signal that stopped the sweep (SIGTERM, SIGINT, SIGHUP): the rows still
/// running were killed and stay not done. Throws nefsim::Error when a child cannot be started
/// (and whatever `finished` throws), after killing the rows that run.
int run_rows(const SweepSpec& spec, const std::vector<SweepRow>& rows,
             std::vector<RowResult>& results, const RowRunOptions& options,
             const std::function<void(std::size_t)>& finished);

/// The folder of row i under out_dir.
std::string row_dir(const std::string& out_dir, std::size_t i);
/// The decoder cache the rows share (runtime-only axes reuse their decoders): only valid for
/// the executable that filled it.
std::string decoder_cache_dir(const std::string& out_dir);

}  // namespace nefsim
