#pragma once
// A sweep (`nefsim sweep SPEC.yaml`): the spec's rows run as child processes of a nefsim
// executable, their summaries read back into one table, written as results.csv, results.md,
// results.json and sweep.json in the output folder. For a loop over runs held in memory, call
// nefsim::run in a loop instead (examples/cpp/seed_sweep.cpp).

#include <cstddef>
#include <string>
#include <vector>

#include "nefsim/run/sweep_runner.hpp"
#include "nefsim/run/sweep_spec.hpp"
#include "nefsim/run/sweep_table.hpp"

namespace nefsim {

struct SweepOptions {
  std::string out_dir;     // made if missing
  std::size_t jobs = 1;    // rows at once (each its own process; the numbers do not depend on it)
  bool keep_runs = false;  // keep out_dir/runs/<row>/ (or the spec's keep_runs)
  std::string executable;  // the nefsim executable that runs each row
};

struct SweepResult {
  std::vector<SweepRow> rows;
  std::vector<RowResult> results;  // per row
  SweepTable table;
  std::vector<std::string> missing_columns;  // requested columns no row's summary has
  double wall_seconds = 0;
  std::size_t failed() const;
};

/// Runs every row of `spec` and writes the tables. Throws nefsim::Error when the folder
/// cannot be written or a child cannot be started; a row that fails is a row, not an error.
SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace nefsim
