#pragma once
// The node-model types' parameters as Markdown, generated from their schemas: `nefsim models`
// prints it, and docs/model-files.md holds it between kNodeModelsBegin and kNodeModelsEnd
// (`nefsim models --update docs/model-files.md` rewrites that block; a test fails when it is
// out of date), so neither can drift from the code.

#include <string>
#include <string_view>

#include "nefsim/core/node_model_registry.hpp"

namespace nefsim {

// The block is the lines after the begin marker's, up to the end marker.
inline constexpr std::string_view kNodeModelsBegin = "<!-- nefsim models -->";
inline constexpr std::string_view kNodeModelsEnd = "<!-- end nefsim models -->";

/// The table of a schema: one row per parameter (records' fields follow as `links[i].mass`)
/// with its kind, "required", its default or what leaving it out means, and its doc.
std::string param_table_markdown(const ParamSchema& schema);

/// A type's section: its heading, doc and parameter table.
std::string node_model_markdown(const NodeModelType& type);

/// Every node-model type's section, in the registry's order.
std::string node_models_markdown(const NodeModelRegistry& registry);

/// `doc` with the block between its markers replaced by node_models_markdown(registry); throws
/// nefsim::Error naming `doc_name` when the markers are missing.
std::string with_node_models_markdown(const std::string& doc, const std::string& doc_name,
                                      const NodeModelRegistry& registry);

}  // namespace nefsim
