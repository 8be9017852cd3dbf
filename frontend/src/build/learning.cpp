// Learning rules: a decoded connection whose decoders learn. Each rule is a unit here; the
// connection's rule picks it. PES (Nengo's) learns the decoded matrix L = transform * decoders
// from an error of the post slice's size.

#include "build/connection_units.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::frontend::builder {
namespace {

void build_pes(const Pes& rule, const ConnectionRequest& r, BuiltConnection& bc) {
  DecodedConnection* decoded = std::get_if<DecodedConnection>(&bc.kind);
  if (!decoded) throw InternalError("PES reached a connection that is not decoded");
  const std::size_t rows = r.sink.rows.size();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(rows));
  for (std::size_t k = 0; r.sink.gain && k < rows; ++k)
    scale[static_cast<Eigen::Index>(k)] = (*r.sink.gain)[static_cast<Eigen::Index>(r.sink.rows[k])];
  Eigen::MatrixXd initial =
      sparse_transform(r.transform, r.mid, iota(rows), rows) * decoded->decoders;
  bc.kind = LearnedConnection{std::move(*decoded), rule, r.sink.rows, std::move(scale),
                              std::move(initial)};
}

}  // namespace

void add_learning(const Connection& conn, const ConnectionRequest& r, BuiltConnection& bc) {
  if (const std::optional<Pes>& pes = conn.learning_rule()) build_pes(*pes, r, bc);
}

}  // namespace nefsim::frontend::builder
