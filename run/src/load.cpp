#include "nefsim/run/load.hpp"

#include "nefsim/models/node_model_types.hpp"

namespace nefsim {

frontend::ModelFile load_model_file(const std::string& path,
                                    const std::vector<frontend::Override>& overrides) {
  return frontend::load_model_file(path, models::shipped_node_models(), overrides);
}

frontend::ModelFile parse_model_text(const std::string& text, const std::string& file_name,
                                     const std::vector<frontend::Override>& overrides) {
  return frontend::parse_model_text(text, file_name, models::shipped_node_models(), overrides);
}

}  // namespace nefsim
