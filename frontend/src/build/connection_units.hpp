#pragma once
// The connection units, one per kind of source (decoded.cpp, direct.cpp), picked from a table
// by the kind of the pre end (connection.cpp), and the learning rules' units (learning.cpp),
// which turn a decoded connection into a learned one. Probes fed by a connection (probe.cpp)
// go through the same units, so filtering, slicing and decoding work as for any connection.
//
// Adding a kind of connection: a unit here and a line in the table; a learning rule: a unit
// in learning.cpp and a line in its table.

#include <cstdint>
#include <string>

#include "build/context.hpp"
#include "build/transform.hpp"

namespace nefsim::frontend::builder {

/// What a unit builds from.
struct ConnectionRequest {
  std::string where;  // "file:line:col: connection 'a -> b': ", for errors
  const ResolvedEnd& pre;
  const ValueFunction& function;  // empty: the identity
  std::size_t mid;                // the values after the pre slice and the function
  const Transform& transform;     // designed ones already designed
  const Sink& sink;
  DistributionPtr eval_points;  // decoded: the connection's own, or null for its pre's
  SolverPtr solver;             // decoded
  std::uint64_t eval_seed = 0;  // decoded with eval points of its own
  const Eigen::MatrixXd* decoders = nullptr;  // decoded: explicit, n_pre x mid (Nengo's NoSolver)
  /// Decoded with full weights: the post ensemble's decoded-value sink (its dimensions), while
  /// `sink` is its neurons' input, which the weights feed.
  const Sink* encoded = nullptr;
};

/// A unit fills the connection's kind and weights.
using ConnectionUnit = void (*)(const ConnectionRequest&, BuildContext&, BuiltConnection&);

/// An ensemble's decoded value: decoders for f(x[pre slice]) over eval points, then the transform.
void build_decoded(const ConnectionRequest& r, BuildContext& ctx, BuiltConnection& bc);
/// An ensemble's neurons (sliced) straight into the transform.
void build_from_neurons(const ConnectionRequest& r, BuildContext& ctx, BuiltConnection& bc);
/// A node's output (sliced, then through the function) into the transform.
void build_from_node(const ConnectionRequest& r, BuildContext& ctx, BuiltConnection& bc);

/// The unit for a pre end of this kind (connection.cpp's table).
ConnectionUnit connection_unit(Endpoint::Kind pre);

/// Makes the decoded connection `bc` learn by its rule (learning.cpp's table).
void add_learning(const Connection& conn, const ConnectionRequest& r, BuildContext& ctx,
                  BuiltConnection& bc);

}  // namespace nefsim::frontend::builder
