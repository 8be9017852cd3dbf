#pragma once
// A time gate: a node that passes its input while open_at <= t < close_at and outputs zeros
// otherwise. It switches a teacher off after training, or a controller on after a delay.

#include <limits>

#include "nefsim/core/node_model_registry.hpp"

namespace nefsim::models {

/// Throws ValidationError unless size >= 1 and open_at < close_at.
NodeModelPtr gate_node(std::size_t size, double open_at,
                       double close_at = std::numeric_limits<double>::infinity());
NodeModelType gate_node_type();

}  // namespace nefsim::models
