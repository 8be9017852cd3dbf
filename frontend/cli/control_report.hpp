#pragma once
// The control metrics and feedback gains of a run: computed from the probes after the run,
// printed, and written into summary.json.

#include <optional>
#include <string>
#include <vector>

#include "nefsim/backends/backend.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/models/control_metrics.hpp"

namespace nefsim::cli {

struct MetricResult {
  std::string name;
  std::optional<models::ControlMetrics> metrics;
  std::string error;  // why the metrics could not be computed (e.g. no samples before a failure)
};

/// Fails before a run when a metric's index is outside its probe.
void check_metric_indices(const frontend::ModelFile& file, const BuiltModel& model);
std::vector<MetricResult> compute_metrics(const frontend::ModelFile& file, const std::vector<ProbeData>& probes);

/// {"theta": {"rise_time": ..., ...}, ...}, null for a metric that has no value.
std::string metrics_json(const std::vector<MetricResult>& results);
/// {"lqr": [[k11, k12, ...]], ...}: each K as a list of rows.
std::string gains_json(const frontend::ModelFile& file);
/// "  gains lqr: [k1, k2, ...]" per gain matrix, rows separated by "; ".
void print_gains(const frontend::ModelFile& file);
void print_metrics(const std::vector<MetricResult>& results);

}  // namespace nefsim::cli
