#pragma once
// A sweep's results as one table (a row per run: a column per axis key path, seed, backend,
// status, then <metric>.<field>, the CPU figures and <backend>.<figure>) and its writers:
// results.csv, results.md (a Markdown table) and results.json (an array of objects).

#include <string>
#include <vector>

#include "nefsim/run/sweep_runner.hpp"
#include "nefsim/run/sweep_spec.hpp"

namespace nefsim {

struct SweepTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // empty cell: no value
};

/// The table of the rows that are done, in row order; with spec.columns, only those after the
/// fixed ones (axes, seed, backend, status), in the spec's order. `missing` gets each
/// requested column that no row has.
SweepTable make_table(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::vector<RowResult>& results,
                      std::vector<std::string>& missing);

std::string table_csv(const SweepTable& t);
std::string table_markdown(const SweepTable& t);
std::string table_json(const SweepTable& t);

}  // namespace nefsim
