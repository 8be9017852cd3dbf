#pragma once
// `nefsim models`: the node-model types a model file can name, with their parameters, as
// Markdown, printed from the registry itself so that it cannot drift from the code.

#include <string>

namespace nefsim::cli {

std::string node_model_types_markdown();

}  // namespace nefsim::cli
