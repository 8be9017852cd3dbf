// The sizes of ensembles and nodes against the memory the process may use, before anything is
// allocated: the graph check alone lists an ensemble's neurons and a node's values, and a size
// such as n_neurons: 1e9 must be refused with what it needs, not end in bad_alloc minutes later.

#include "build/steps.hpp"
#include "nefsim/core/memory.hpp"

namespace nefsim::frontend::builder {

void check_sizes(const Network& net) {
  for (const Ensemble& e : net.ensembles()) {
    const double n = static_cast<double>(e.n_neurons()), d = static_cast<double>(e.dimensions());
    // Encoders, scaled encoders, five per-neuron vectors, the eval points and the targets of
    // one decode of its value, all doubles.
    require_memory(8.0 * (2.0 * n * d + 2.0 * static_cast<double>(e.n_eval_points()) * d + 5.0 * n),
                   ensemble_where(e) + "sampling " + std::to_string(e.n_neurons()) +
                       " neurons in " + std::to_string(e.dimensions()) + " dimensions with " +
                       std::to_string(e.n_eval_points()) + " eval points");
  }
  for (const Node& node : net.nodes())
    // Its input and output, and a connection's buffers of each.
    require_memory(8.0 * 4.0 * static_cast<double>(node.size_in() + node.size_out()),
                   node.location().prefix() + "node '" + node.name() +
                       "': " + std::to_string(node.size_in()) + " inputs and " +
                       std::to_string(node.size_out()) + " outputs");
}

}  // namespace nefsim::frontend::builder
