#pragma once
// The node-model types and computed transforms nefsim ships, as one registry for the
// model-file loader. Adding a plant or controller is its class plus one line in
// models/src/node_model_types.cpp; a program's own types go into a registry of its own beside
// these (add_shipped_node_models).

#include "nefsim/core/node_model_registry.hpp"

namespace nefsim::models {

/// Every shipped type: cart_pendulum, lqr, pid, sliding_mode, mpc, gate, sampled_signal,
/// spike_encoder, lui_board, and the `lqr` transform.
const NodeModelRegistry& shipped_node_models();
/// Adds them to `registry`.
void add_shipped_node_models(NodeModelRegistry& registry);

}  // namespace nefsim::models
