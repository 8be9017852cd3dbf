#include "nefsim/models/node_model_types.hpp"

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/devices/lui_board.hpp"
#include "nefsim/models/gate.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/spike_encoder.hpp"

namespace nefsim::models {

const std::vector<NodeModelType>& node_model_types() {
  // One line per type.
  static const std::vector<NodeModelType> types{
      cart_pendulum_node_type(), lqr_node_type(), pid_node_type(), sliding_mode_node_type(), mpc_node_type(),
      gate_node_type(), spike_encoder_node_type(), lui_board_node_type(),
  };
  return types;
}

const NodeModelType& node_model_type(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& t : node_model_types()) {
    if (t.name == name) return t;
    names.push_back(t.name);
  }
  throw ValidationError("model", "type", "unknown node model type '" + name + "'; known: " + join(names));
}

}  // namespace nefsim::models
