#pragma once
// The network as a graph (Boost.Graph): endpoint names resolved to objects, slices and sizes
// checked, and the order in which one step evaluates ensembles and nodes. A connection with
// no synapse and no delay must be computed before its post reads it, so it is an ordering
// edge, unless its post is a node without direct feedthrough; a cycle of ordering edges is an
// algebraic loop and is rejected with the cycle spelled out.

#include <cstddef>
#include <vector>

#include "nefsim/core/built_model.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend {

/// A connection end or probe target resolved against the network.
struct ResolvedEnd {
  Endpoint::Kind kind = Endpoint::Kind::node;
  std::size_t index = 0;             // into network.ensembles() or network.nodes()
  std::size_t full_size = 0;         // d, n_neurons, size_out (pre/probe) or size_in (post)
  std::vector<std::size_t> indices;  // the selected entries, explicit even for "all"
};

struct GraphCheck {
  std::vector<ResolvedEnd> pre, post;  // per connection
  std::vector<std::size_t> mid;        // per connection: values after the pre slice and function
  std::vector<ResolvedEnd> probe;      // per probe
  std::vector<BuiltModel::Unit> order;
};

/// Resolves every endpoint, checks slices, sizes and connection kinds, and orders the units.
/// Throws ValidationError or BuildError prefixed by the object's model-file location.
GraphCheck check_graph(const Network& network);

}  // namespace nefsim::frontend
