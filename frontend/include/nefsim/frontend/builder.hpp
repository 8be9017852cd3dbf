#pragma once
// The builder: turns a Network (a description) into a BuiltModel (numbers). Per ensemble it
// samples encoders, intercepts, max rates and eval points from seeds derived from the network
// seed and the ensemble's name, computes gain and bias, and solves the decoders of every
// decoded connection and probe; it checks the graph first (see graph.hpp).

#include <string>
#include <utility>

#include "nefsim/core/built_model.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend {

struct BuildOptions {
  // Implicit, so that `build(net, {0.001})` reads as the step it is.
  BuildOptions(double step = 0.001, std::string cache = {})  // NOLINT(google-explicit-constructor)
      : dt(step), decoder_cache(std::move(cache)) {}
  double dt;
  /// A folder of decoders solved before (see src/decoder_store.hpp); empty: none.
  std::string decoder_cache;
};

/// Throws ValidationError or BuildError, with the object's model-file location when it has one.
BuiltModel build(const Network& network, const BuildOptions& options);

}  // namespace nefsim::frontend
