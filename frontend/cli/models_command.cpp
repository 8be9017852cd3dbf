#include "models_command.hpp"

#include <fstream>
#include <iostream>
#include <sstream>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/node_model_docs.hpp"
#include "nefsim/models/node_model_types.hpp"
#include "nefsim/run/run_folder.hpp"

namespace nefsim::cli {

int models_command(const std::optional<std::string>& update_doc) {
  const NodeModelRegistry& registry = models::shipped_node_models();
  if (!update_doc) {
    std::cout << node_models_markdown(registry);
    return 0;
  }
  std::ifstream in(*update_doc, std::ios::binary);
  if (!in) throw Error("models --update: cannot read '" + *update_doc + "'");
  std::ostringstream doc;
  doc << in.rdbuf();
  write_file_atomically(*update_doc, with_node_models_markdown(doc.str(), *update_doc, registry));
  std::cout << "nefsim models: wrote the node-model types into " << *update_doc << "\n";
  return 0;
}

}  // namespace nefsim::cli
