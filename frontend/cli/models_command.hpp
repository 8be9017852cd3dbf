#pragma once
// `nefsim models [--update DOC]`: the node-model types a model file can name, with their
// parameters, as Markdown generated from their schemas (nefsim/core/node_model_docs.hpp), so
// that it cannot drift from the code; --update rewrites DOC's block of them instead
// (docs/model-files.md, which a test keeps equal to the output).

#include <optional>
#include <string>

namespace nefsim::cli {

/// Prints the Markdown, or writes it into `update_doc` between its markers; throws
/// nefsim::Error naming the file when it cannot be read, has no markers or cannot be written.
int models_command(const std::optional<std::string>& update_doc);

}  // namespace nefsim::cli
