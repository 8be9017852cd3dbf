// Connections: the transform designed, the sink resolved, then the unit of the pre end's kind
// and the learning rule's, if any.

#include <map>

#include "build/connection_units.hpp"
#include "build/steps.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/memory.hpp"

namespace nefsim::frontend::builder {

ConnectionUnit connection_unit(Endpoint::Kind pre) {
  static const std::map<Endpoint::Kind, ConnectionUnit> units{
      {Endpoint::Kind::ensemble, build_decoded},
      {Endpoint::Kind::neurons, build_from_neurons},
      {Endpoint::Kind::node, build_from_node},
  };
  const auto it = units.find(pre);
  // The graph check refuses every other pre (a learning rule or a connection is no value).
  if (it == units.end()) throw InternalError("no connection unit for this kind of pre end");
  return it->second;
}

void build_connections(BuildContext& ctx) {
  const Network& net = ctx.net;
  for (std::size_t c = 0; c < net.connections().size(); ++c) {
    const Connection& conn = net.connections()[c];
    const ResolvedEnd& pre = ctx.graph.pre[c];
    const std::string where = conn.location().prefix() + "connection '" + conn.label() + "': ";
    const Transform transform = designed_transform(conn, where, ctx.model);
    BuiltConnection bc;
    bc.label = conn.label();
    bc.synapse = conn.synapse();
    bc.delay_steps = conn.delay_steps();
    // A delay keeps one slot of the post's input per step in flight.
    require_memory(8.0 * (static_cast<double>(bc.delay_steps) + 1) *
                       static_cast<double>(ctx.graph.post[c].full_size),
                   where + "a delay of " + std::to_string(bc.delay_steps) + " steps");
    const Sink sink = sink_of(ctx.graph.post[c], ctx.model.ensembles);
    bc.sink = sink.kind;
    bc.sink_index = sink.index;
    const ConnectionRequest request{
        where,
        pre,
        conn.function(),
        ctx.graph.mid[c],
        transform,
        sink,
        conn.eval_points(),
        conn.solver(),
        derive_seed(net.seed(), "connection/" + conn.label() + "/eval_points")};
    connection_unit(pre.kind)(request, ctx, bc);
    add_learning(conn, request, ctx, bc);
    ctx.model.connections.push_back(std::move(bc));
  }
}

}  // namespace nefsim::frontend::builder
