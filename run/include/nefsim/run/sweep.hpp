#pragma once
// A sweep (`nefsim sweep SPEC.yaml`): the spec's rows run as child processes of a nefsim
// executable, their summaries read back into one table, written as results.csv, results.md,
// results.json and sweep.json in the output folder. For a loop over runs held in memory, call
// nefsim::run in a loop instead (examples/cpp/seed_sweep.cpp).
//
// The tables grow as rows finish (only finished rows are listed; rows running at once are in
// the order they finish until the sweep ends, then in row order), and sweep-state.jsonl in the
// folder records each finished row's identity and result, so a sweep that is killed keeps its
// rows and the same spec run into the same folder resumes: a row is kept when an earlier
// sweep there ran the same row (model file text, --set values, seed, backend, duration, TDP,
// chip) with the same executable, and did not end on a timeout or a signal.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/run/sweep_runner.hpp"
#include "nefsim/run/sweep_spec.hpp"

namespace nefsim {

struct SweepOptions {
  std::string out_dir;     // made if missing
  std::size_t jobs = 1;    // rows at once (each its own process; the numbers do not depend on it)
  bool keep_runs = false;  // keep out_dir/runs/<row>/ (or the spec's keep_runs)
  std::string executable;  // the nefsim executable that runs each row
  std::optional<double> timeout_seconds;  // per row; overrides the spec's timeout
  bool restart = false;                   // forget the earlier sweep in out_dir: every row runs
};

struct SweepResult {
  std::vector<SweepRow> rows;
  /// Per row (not done when the sweep was interrupted first): status and seed. Their fields
  /// are in results.csv/.json, not here, so that a long sweep's memory does not grow with it.
  std::vector<RowResult> results;
  std::vector<std::string> missing_columns;  // requested columns no row's summary has
  double wall_seconds = 0;
  /// The signal (SIGTERM, SIGINT, SIGHUP) that ended the sweep before every row ran; 0: none.
  int interrupted_by = 0;
  std::size_t failed() const;    // rows done and not ok
  std::size_t finished() const;  // rows done, kept ones included
  std::size_t kept() const;      // rows taken from the earlier sweep in the folder
};

/// Runs every row of `spec` that the folder does not already hold and writes the tables.
/// While rows run, SIGTERM, SIGINT and SIGHUP (unless ignored) are held: one ends the rows and
/// the sweep returns with interrupted_by set, its finished rows written. Throws nefsim::Error
/// when the folder cannot be written, another sweep is running into it, or a child cannot be
/// started; a row that fails is a row, not an error.
SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace nefsim
