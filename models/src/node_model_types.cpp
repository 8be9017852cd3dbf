#include "nefsim/models/node_model_types.hpp"

#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/devices/lui_board.hpp"
#include "nefsim/models/gate.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/sampled_signal.hpp"
#include "nefsim/models/spike_encoder.hpp"

namespace nefsim::models {

void add_shipped_node_models(NodeModelRegistry& registry) {
  // One line per type.
  registry.add(cart_pendulum_node_type())
      .add(lqr_node_type())
      .add(pid_node_type())
      .add(sliding_mode_node_type())
      .add(mpc_node_type())
      .add(gate_node_type())
      .add(sampled_signal_node_type())
      .add(spike_encoder_node_type())
      .add(lui_board_node_type())
      .add(lqr_transform_type());
}

const NodeModelRegistry& shipped_node_models() {
  static const NodeModelRegistry registry = [] {
    NodeModelRegistry r;
    add_shipped_node_models(r);
    return r;
  }();
  return registry;
}

}  // namespace nefsim::models
