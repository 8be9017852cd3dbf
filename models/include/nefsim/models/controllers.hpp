#pragma once
// The classical controllers besides LQR, as node models: PID on one state, sliding-mode
// control and linear MPC. Each has a node-model type for model files.

#include "nefsim/core/node_model_registry.hpp"

namespace nefsim::models {

NodeModelType pid_node_type();
NodeModelType sliding_mode_node_type();
NodeModelType mpc_node_type();

}  // namespace nefsim::models
