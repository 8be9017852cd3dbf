#pragma once
// YAML model files: a Network plus run settings, read with yaml-cpp. Every error names the
// file, line, column and the field's path ("ensembles[0].n_neurons"). The schema is described
// in docs/model-files.md. The node-model types and computed transforms a file may name come
// from the registry the caller hands over (models::shipped_node_models() for nefsim's own),
// so the frontend knows no plant or controller.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nefsim/core/node_model_registry.hpp"
#include "nefsim/frontend/network.hpp"
#include "nefsim/frontend/overrides.hpp"

namespace nefsim::frontend {

struct RunSettings {
  double dt = 0.001;               // Nengo's default step
  std::optional<double> duration;  // seconds; required by `nefsim run` from file or flag
};

struct ModelFile {
  std::string path;
  Network network;  // with its metrics
  RunSettings run;
  std::vector<Override> overrides;  // applied before reading, in order
};

/// Reads and validates a model file, with `overrides` applied first (their errors name the
/// override instead of the file). Throws nefsim::ModelFileError (or nefsim::Error when the
/// file cannot be read or an override's path does not exist).
ModelFile load_model_file(const std::string& path, const NodeModelRegistry& registry,
                          const std::vector<Override>& overrides = {});
/// The same from text; `file_name` is used in error messages.
ModelFile parse_model_text(const std::string& text, const std::string& file_name,
                           const NodeModelRegistry& registry,
                           const std::vector<Override>& overrides = {});

}  // namespace nefsim::frontend
