// Connections whose source entries feed the transform directly: an ensemble's neurons
// (sliced) or a node's output (sliced, then through the connection's function).

#include "build/connection_units.hpp"

namespace nefsim::frontend::builder {

void build_from_neurons(const ConnectionRequest& r, BuildContext&, BuiltConnection& bc) {
  bc.kind = NeuronConnection{r.pre.index};
  bc.weights = routed_transform(r.transform, r.mid, r.sink, r.pre.indices, r.pre.full_size);
}

void build_from_node(const ConnectionRequest& r, BuildContext&, BuiltConnection& bc) {
  bc.kind = NodeConnection{r.pre.index, r.pre.indices, r.function};
  bc.weights = routed_transform(r.transform, r.mid, r.sink, iota(r.mid), r.mid);
}

}  // namespace nefsim::frontend::builder
