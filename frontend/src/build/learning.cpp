// Learning rules: a connection whose matrix learns. The connection unit of its pre built it as
// a decoded connection (an ensemble pre) or a neuron one (a pre of neurons); here it becomes a
// LearnedConnection with the matrix L the rule changes: the transform times the decoders, or
// the transform itself (post slice x pre slice). Every rule shares the record; the graph check
// has refused ends a rule cannot learn (BCM and Oja need neurons at both ends). Voja instead
// learns the post ensemble's encoders: the connection keeps its kind and records that.

#include "build/connection_units.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/memory.hpp"

namespace nefsim::frontend::builder {

void add_learning(const Connection& conn, const ConnectionRequest& r, BuildContext& ctx,
                  BuiltConnection& bc) {
  if (!conn.learning_rule()) return;
  if (const Voja* voja = std::get_if<Voja>(&*conn.learning_rule())) {
    // The connection stays as built; its post's encoders learn (one rule per ensemble).
    const std::size_t e = r.sink.index;
    for (const BuiltConnection& other : ctx.model.connections)
      if (other.learned_encoders && other.learned_encoders->ensemble == e)
        throw BuildError(r.where + "ensemble '" + ctx.model.ensembles[e].name +
                         "' already learns its encoders by Voja on connection '" + other.label +
                         "'; one Voja connection per ensemble");
    const BuiltEnsemble& post = ctx.model.ensembles[e];
    bc.learned_encoders = LearnedEncoders{e, *voja, post.gain / post.radius};
    return;
  }
  const std::size_t rows = r.sink.rows.size();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(rows));
  for (std::size_t k = 0; r.sink.gain && k < rows; ++k)
    scale[static_cast<Eigen::Index>(k)] = (*r.sink.gain)[static_cast<Eigen::Index>(r.sink.rows[k])];
  const Eigen::SparseMatrix<double> T = sparse_transform(r.transform, r.mid, iota(rows), rows);
  LearnedConnection learned;
  learned.rule = *conn.learning_rule();
  learned.rows = r.sink.rows;
  learned.row_scale = std::move(scale);
  if (DecodedConnection* decoded = std::get_if<DecodedConnection>(&bc.kind)) {
    learned.initial = T * decoded->decoders;
    learned.columns = iota(static_cast<std::size_t>(decoded->decoders.cols()));
    learned.source = std::move(*decoded);
  } else if (const NeuronConnection* neurons = std::get_if<NeuronConnection>(&bc.kind)) {
    // Dense: every weight learns. Twice, for the model's copy and the simulator's.
    require_memory(16.0 * static_cast<double>(rows) * static_cast<double>(r.mid),
                   r.where + "the learned " + std::to_string(rows) + " x " + std::to_string(r.mid) +
                       " weights");
    learned.initial = Eigen::MatrixXd(T);
    learned.columns = r.pre.indices;
    learned.source = *neurons;
  } else {
    throw InternalError("a learning rule reached a connection that is not from an ensemble");
  }
  bc.kind = std::move(learned);
}

}  // namespace nefsim::frontend::builder
