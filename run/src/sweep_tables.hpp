#pragma once
// A sweep's results as tables, a row per finished run: a column per axis key path, seed,
// backend, status, then <metric>.<field>, the CPU figures and <backend>.<figure>. They are
// results.csv, results.md (a Markdown table) and results.json (an array of objects).
//
// The tables grow as rows finish: each finished row is appended to each file in one write, so
// that a killed sweep leaves every row finished before it. A row that brings a column the
// tables lack, and the end of the sweep, rewrite all three in row order, each through a
// temporary file and a rename. A rewrite reads the rows' values back one at a time from where
// they are kept (the sweep's state log), so that neither the sweep's memory nor its time per
// row grows with the rows it has finished.

#include <cstddef>
#include <functional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "nefsim/run/sweep_runner.hpp"
#include "nefsim/run/sweep_spec.hpp"

namespace nefsim::detail {

class SweepTables {
 public:
  /// Row i's result with its fields (only asked for rows that are done).
  using ResultOf = std::function<RowResult(std::size_t)>;

  SweepTables(const SweepSpec& spec, const std::vector<SweepRow>& rows, std::string out_dir,
              ResultOf result_of);
  ~SweepTables();
  SweepTables(const SweepTables&) = delete;
  SweepTables& operator=(const SweepTables&) = delete;

  /// Writes the three tables anew with every row that is done, in row order. With the spec's
  /// columns, only those after the fixed ones (axes, seed, backend, status), in its order;
  /// otherwise every field, in the order the rows first have them.
  void rewrite(const std::vector<RowResult>& results);
  /// Adds row i, just finished with `r` (its fields included), to the end of each table.
  void append(std::size_t i, const RowResult& r, const std::vector<RowResult>& results);
  /// The spec's columns that no row written so far has.
  std::vector<std::string> missing_columns() const;

 private:
  std::vector<std::string> cells(std::size_t i, const RowResult& r) const;
  void index_columns();
  void open_for_append();
  void close_files();

  const SweepSpec& spec_;
  const std::vector<SweepRow>& rows_;
  std::string out_;
  ResultOf result_of_;
  std::size_t fixed_ = 0;  // the columns before the fields
  std::vector<std::string> columns_;
  // a column may be asked for twice
  std::unordered_map<std::string, std::vector<std::size_t>> field_columns_;
  std::unordered_set<std::string> seen_;  // every field a written row has
  int csv_ = -1, md_ = -1, json_ = -1;
  long long json_size_ = 0;  // results.json's bytes; it ends in "]\n"
  bool json_empty_ = true;
};

}  // namespace nefsim::detail
