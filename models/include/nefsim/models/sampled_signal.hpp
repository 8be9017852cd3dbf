#pragma once
// A sampled signal: a node that replays a table of values, a row per sample, repeating. A
// recorded stimulus, or a periodic process precomputed once (Nengo's WhiteSignal and
// PresentInput, whose outputs repeat with their period), runs in C++ at the cost of a copy.

#include "nefsim/core/node_model_registry.hpp"

namespace nefsim::models {

/// Outputs row k of `values` (samples x size) at t = (k + 1) dt, and row k mod samples after
/// the table ends. Throws ValidationError unless dt > 0 and the table is non-empty and finite.
NodeModelPtr sampled_signal_node(Eigen::MatrixXd values, double dt);
NodeModelType sampled_signal_node_type();

}  // namespace nefsim::models
