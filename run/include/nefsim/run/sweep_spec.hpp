#pragma once
// A sweep spec (`nefsim sweep SPEC.yaml`) and its expansion into rows. A spec names a base
// model file (relative to the spec), axes (each a key path into the model and its values,
// numbers or whole sub-documents), zipped axes (key paths varied together), seeds, backends
// and the columns to report:
//   model: cartpole_spiking_lqr.yaml
//   axes:
//     ensembles.ctrl.n_neurons: [2, 16, 128]
//   zip:
//     - {ensembles.ctrl.max_rates: [{uniform: [100, 200]}, {uniform: [200, 400]}],
//        ensembles.ctrl.intercepts: [{uniform: [-1, 1]}, {uniform: [-0.5, 0.5]}]}
//   seeds: [0, 1]
//   backends: [reference, loihi]
//   columns: [theta.iae, wall_seconds]
//   paper_tables: [paper_tables/tab_NengoMetricTable.csv]
//   timeout: 600          # seconds a row may run before it is killed and recorded as failed
//   allow_failures: true  # failed rows do not make `nefsim sweep` exit non-zero
// Rows are the product of the model files (when `model` is a list), the axes (the first
// varies slowest), then each zip group, then the seeds, then the backends, in that order
// whatever the number of jobs.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "nefsim/frontend/overrides.hpp"

namespace nefsim {

struct SweepAxis {
  std::vector<std::string> paths;                // one path, or a zip group's paths
  std::vector<std::vector<std::string>> values;  // per step: one YAML value per path
};

/// A table of published values to overlay on the sweep's figures (`nefsim plot`): a CSV with a
/// key column matching one axis and metric columns named like results.csv's (without the
/// metric's name: `iae` for `theta.iae`).
struct PaperTable {
  std::string file;  // resolved against the spec's folder; must exist
  std::string key;   // the CSV's key column (default: the axis path's last part)
  std::string axis;  // the axis it matches (default: the first axis)
};

struct SweepSpec {
  std::string file;  // the spec's path, for messages
  /// The base model, resolved against the spec's folder; `model: [a.yaml, b.yaml]` makes the
  /// model files an axis of their own, the slowest, in a column "model".
  std::vector<std::string> models;
  std::vector<std::string> model_names;  // as the spec wrote them, for that column
  std::vector<SweepAxis> axes;
  std::vector<std::optional<std::uint64_t>> seeds{std::nullopt};  // none: the model's own seed
  std::vector<std::string> backends{"reference"};
  std::optional<double> duration;
  std::vector<std::string> columns;  // empty: every column
  bool keep_runs = false;
  std::optional<double> tdp_watts;
  std::string chip;
  std::vector<PaperTable> paper_tables;
  std::optional<double> timeout_seconds;  // per row; none: rows run as long as they take
  bool allow_failures = false;            // failed rows are expected (the exit status stays 0)
};

struct SweepRow {
  std::size_t index = 0;
  std::size_t model = 0;                      // into SweepSpec::models
  std::vector<frontend::Override> overrides;  // one per axis path, in column order
  std::optional<std::uint64_t> seed;
  std::string backend;
};

/// The most rows a spec may expand to: more is a mistake (an axis too many), and its rows
/// alone would take gigabytes.
constexpr std::size_t kMaxSweepRows = 10'000'000;

/// Reads and checks a spec; errors name the spec's file, line and field. Key paths are
/// checked against the model when the rows run (each row reports its own failure).
SweepSpec load_sweep_spec(const std::string& path);
/// The number of rows, computed without expanding them; throws nefsim::Error naming the
/// spec's file when it is more than kMaxSweepRows.
std::size_t row_count(const SweepSpec& spec);
/// Row i (< row_count), made alone: `--list` prints any spec's rows without holding them all.
SweepRow row_at(const SweepSpec& spec, std::size_t i);
/// Every row, in order.
std::vector<SweepRow> expand_rows(const SweepSpec& spec);
/// The axis columns: "model" when there are several, then every path of every axis, in order.
std::vector<std::string> axis_columns(const SweepSpec& spec);
/// sweep.json, the sweep's description for its figures: the spec, the axis columns and the
/// paper tables, {"spec", "axes", "paper_tables": [{"file", "key", "axis"}]}.
std::string sweep_json(const SweepSpec& spec);

}  // namespace nefsim
