// Connections: the transform designed, the sink resolved, then the unit of the pre end's kind
// and the learning rule's, if any.

#include <map>

#include "build/connection_units.hpp"
#include "build/random_sparse.hpp"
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

namespace {

// Explicit decoders need a decoded connection; full weights one from an ensemble into an
// ensemble (Nengo's rule for weight solvers) that does not learn.
void check_decoders_and_weights(const Connection& conn, const ResolvedEnd& pre,
                                const ResolvedEnd& post, const std::string& where) {
  const std::string obj = where.substr(0, where.size() - 2);  // without the ": "
  if (conn.decoders() && pre.kind != Endpoint::Kind::ensemble)
    throw ValidationError(obj, "decoders",
                          "only a decoded connection (pre an ensemble) has decoders; pre '" +
                              conn.pre().describe() + "' is not one");
  if (!conn.weights()) return;
  if (pre.kind != Endpoint::Kind::ensemble || post.kind != Endpoint::Kind::ensemble)
    throw ValidationError(obj, "weights",
                          "full weights need an ensemble's decoded value as pre and an "
                          "ensemble as post (got '" +
                              conn.pre().describe() + "' -> '" + conn.post().describe() + "')");
  if (conn.learning_rule())
    throw ValidationError(obj, "weights",
                          "a learning rule learns decoders; full weights cannot learn");
}

}  // namespace

void build_connections(BuildContext& ctx) {
  const Network& net = ctx.net;
  for (std::size_t c = 0; c < net.connections().size(); ++c) {
    const Connection& conn = net.connections()[c];
    const ResolvedEnd& pre = ctx.graph.pre[c];
    const std::string where = conn.location().prefix() + "connection '" + conn.label() + "': ";
    const ResolvedEnd& post = ctx.graph.post[c];
    const Transform transform = sampled_transform(
        designed_transform(conn, where, ctx.model), pre, post,
        derive_seed(net.seed(), "connection/" + conn.label() + "/random_sparse"), where);
    BuiltConnection bc;
    bc.label = conn.label();
    bc.synapse = conn.synapse();
    bc.delay_steps = conn.delay_steps();
    // A delay keeps one slot of the post's input per step in flight.
    require_memory(8.0 * (static_cast<double>(bc.delay_steps) + 1) *
                       static_cast<double>(ctx.graph.post[c].full_size),
                   where + "a delay of " + std::to_string(bc.delay_steps) + " steps");
    check_decoders_and_weights(conn, pre, post, where);
    const Sink decoded_sink = sink_of(post, ctx.model.ensembles);
    // Full weights feed the post's neurons, with its gains already in its scaled encoders.
    const Sink sink =
        conn.weights()
            ? Sink{SinkKind::neurons, post.index, ctx.model.ensembles[post.index].n_neurons,
                   iota(ctx.model.ensembles[post.index].n_neurons), nullptr}
            : decoded_sink;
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
        derive_seed(net.seed(), "connection/" + conn.label() + "/eval_points"),
        conn.decoders() ? &*conn.decoders() : nullptr,
        conn.weights() ? &decoded_sink : nullptr};
    connection_unit(pre.kind)(request, ctx, bc);
    add_learning(conn, request, ctx, bc);
    ctx.model.connections.push_back(std::move(bc));
  }
}

}  // namespace nefsim::frontend::builder
