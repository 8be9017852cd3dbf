// Ensemble noise (Nengo's Ensemble.noise) as what it is in Nengo: a process whose output is
// added to the neurons' input current, before they step. Here that is a hidden node
// "<ensemble>.noise", seeded by that name as any node is (no user's node name holds a '.'),
// and a connection from it into the neurons with no synapse. Its weights are 1, not the gains a
// connection into `.neurons` is scaled by: Nengo adds the noise to the neurons' input signal as it
// is.

#include "build/steps.hpp"
#include "build/transform.hpp"

namespace nefsim::frontend::builder {

void build_ensemble_noise(BuildContext& ctx) {
  for (std::size_t e = 0; e < ctx.net.ensembles().size(); ++e) {
    const Ensemble& ens = ctx.net.ensembles()[e];
    if (!ens.noise()) continue;
    const std::string name = ens.name() + ".noise", where = ensemble_where(ens) + "noise: ";
    const std::size_t n = ens.n_neurons(), node = ctx.model.nodes.size();
    const NodeModelPtr model = model_for_run(ens.noise(), name, ctx, where);
    ctx.model.nodes.push_back({name, 0, n, model->direct_feedthrough(), model});
    // It reads nothing, so it can run first, before the ensemble it feeds.
    ctx.model.order.insert(ctx.model.order.begin(), {BuiltModel::Unit::Kind::node, node});
    BuiltConnection c;
    c.label = name + " -> " + ens.name() + ".neurons";
    c.kind = NodeConnection{node, iota(n), {}};
    c.sink = SinkKind::neurons;
    c.sink_index = e;
    c.weights.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    c.weights.setIdentity();
    c.synapse = Synapse::none();
    ctx.model.connections.push_back(std::move(c));
    ctx.model.ensembles[e].noise_node = node;
  }
}

}  // namespace nefsim::frontend::builder
