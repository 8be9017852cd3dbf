#pragma once
// Model files with the node-model types nefsim ships (models::shipped_node_models()). A
// program with node models of its own passes its registry to frontend::load_model_file.

#include <string>
#include <vector>

#include "nefsim/frontend/model_file.hpp"

namespace nefsim {

frontend::ModelFile load_model_file(const std::string& path,
                                    const std::vector<frontend::Override>& overrides = {});
frontend::ModelFile parse_model_text(const std::string& text, const std::string& file_name,
                                     const std::vector<frontend::Override>& overrides = {});

}  // namespace nefsim
