#pragma once
// YAML model files: a Network plus run settings, read with yaml-cpp. Every error names the
// file, line, column and the field's path ("ensembles[0].n_neurons"). The schema is described
// in docs/model-files.md.

#include <optional>
#include <string>

#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend {

struct RunSettings {
  double dt = 0.001;                // Nengo's default step
  std::optional<double> duration;  // seconds; required by `nefsim run` from file or flag
};

struct ModelFile {
  std::string path;
  Network network;
  RunSettings run;
};

/// Reads and validates a model file. Throws nefsim::ModelFileError (or nefsim::Error when the
/// file cannot be read).
ModelFile load_model_file(const std::string& path);
/// The same from text; `file_name` is used in error messages.
ModelFile parse_model_text(const std::string& text, const std::string& file_name);

}  // namespace nefsim::frontend
