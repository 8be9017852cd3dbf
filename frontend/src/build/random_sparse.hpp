#pragma once
// Random neuron-to-neuron connectivity (Transform::random_sparse) sampled into a sparse matrix,
// column by column, in memory proportional to the synapses drawn.

#include <cstdint>
#include <string>

#include "nefsim/frontend/graph.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend::builder {

/// The connection's random_sparse transform drawn as a sparse matrix (post slice x pre slice),
/// seeded by its own seed or `default_seed`. Any other transform is returned as it is.
Transform sampled_transform(const Transform& t, const ResolvedEnd& pre, const ResolvedEnd& post,
                            std::uint64_t default_seed, const std::string& where);

}  // namespace nefsim::frontend::builder
