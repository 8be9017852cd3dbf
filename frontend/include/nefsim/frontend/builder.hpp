#pragma once
// The builder: turns a Network (a description) into a BuiltModel (numbers). Per ensemble it
// samples encoders, intercepts, max rates and eval points from seeds derived from the network
// seed and the ensemble's name, computes gain and bias, and solves the decoders of every
// decoded connection and probe; it checks the graph first (see graph.hpp).

#include "nefsim/core/built_model.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend {

struct BuildOptions {
  double dt = 0.001;
};

/// Throws ValidationError or BuildError, with the object's model-file location when it has one.
BuiltModel build(const Network& network, const BuildOptions& options);

}  // namespace nefsim::frontend
