#pragma once
// YAML model files: a Network plus run settings, read with yaml-cpp. Every error names the
// file, line, column and the field's path ("ensembles[0].n_neurons"). The schema is described
// in docs/model-files.md.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/frontend/network.hpp"
#include "nefsim/frontend/overrides.hpp"
#include "nefsim/models/control_metrics.hpp"

namespace nefsim::frontend {

struct RunSettings {
  double dt = 0.001;                // Nengo's default step
  std::optional<double> duration;  // seconds; required by `nefsim run` from file or flag
};

/// A control metric over a probed response (`metrics:` in a model file).
struct MetricSpec {
  std::string name;
  std::string signal;                  // the probe holding the regulated response
  std::size_t index = 0;               // which of its values
  std::optional<std::string> control;  // the probe holding the control signal, for ISC
  std::size_t control_index = 0;
  models::MetricOptions options;
  SourceLocation location;
};

struct ModelFile {
  std::string path;
  Network network;
  RunSettings run;
  /// Feedback gains computed while reading the file (lqr nodes and lqr transforms), by the
  /// node's name or the connection's label, for the run summary.
  std::vector<std::pair<std::string, Eigen::MatrixXd>> gains;
  std::vector<MetricSpec> metrics;
};

/// Reads and validates a model file, with `overrides` applied first (their errors name the
/// override instead of the file). Throws nefsim::ModelFileError (or nefsim::Error when the
/// file cannot be read or an override's path does not exist).
ModelFile load_model_file(const std::string& path, const std::vector<Override>& overrides = {});
/// The same from text; `file_name` is used in error messages.
ModelFile parse_model_text(const std::string& text, const std::string& file_name,
                           const std::vector<Override>& overrides = {});

}  // namespace nefsim::frontend
