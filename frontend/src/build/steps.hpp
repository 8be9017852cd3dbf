#pragma once
// The build's steps, in the order build() (builder.cpp) runs them, each in its own file.

#include "build/context.hpp"

namespace nefsim::frontend::builder {

/// What every object will cost, checked before anything is allocated (sizes.cpp).
void check_sizes(const Network& net);
/// Encoders, gains, biases and eval points (ensemble.cpp).
void build_ensembles(BuildContext& ctx);
/// Nodes as they are, and the gains of controllers that report theirs (node.cpp).
void build_nodes(BuildContext& ctx);
/// The model a node runs: its for_run copy, seeded by the node's name, or itself (node.cpp).
NodeModelPtr model_for_run(const NodeModelPtr& model, const std::string& name,
                           const BuildContext& ctx, const std::string& where);
/// Every connection, through the unit of its kind (connection.cpp).
void build_connections(BuildContext& ctx);
/// Ensemble noise, as a hidden node and connection into the neurons (noise.cpp).
void build_ensemble_noise(BuildContext& ctx);
/// Every probe, through the unit of its kind (probe.cpp).
void build_probes(BuildContext& ctx);
/// The control metrics, against the probes they read (metric.cpp).
void build_metrics(BuildContext& ctx);

}  // namespace nefsim::frontend::builder
