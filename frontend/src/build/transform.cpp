#include "build/transform.hpp"

#include "nefsim/core/errors.hpp"

namespace nefsim::frontend::builder {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Appends T (post_slice x mid) as triplets whose rows go to the post slice and whose columns
// go through `column_of` (the source entry feeding each mid entry), times a row scale.
void transform_triplets(const Transform& t, std::size_t mid,
                        const std::vector<std::size_t>& post_rows,
                        const std::vector<std::size_t>& column_of, const Eigen::VectorXd* row_scale,
                        Triplets& out) {
  auto push = [&](std::size_t r, std::size_t c, double v) {
    if (v == 0.0) return;
    const std::size_t row = post_rows[r];
    out.emplace_back(static_cast<int>(row), static_cast<int>(column_of[c]),
                     row_scale ? v * (*row_scale)[static_cast<Eigen::Index>(row)] : v);
  };
  switch (t.kind) {
    case Transform::Kind::scalar:
      for (std::size_t i = 0; i < mid; ++i) push(i, i, t.scalar);
      break;
    case Transform::Kind::diagonal:
      for (std::size_t i = 0; i < mid; ++i) push(i, i, t.diagonal[static_cast<Eigen::Index>(i)]);
      break;
    case Transform::Kind::dense:
      for (Eigen::Index c = 0; c < t.dense.cols(); ++c)
        for (Eigen::Index r = 0; r < t.dense.rows(); ++r)
          push(static_cast<std::size_t>(r), static_cast<std::size_t>(c), t.dense(r, c));
      break;
    case Transform::Kind::sparse:
      for (int c = 0; c < t.sparse.outerSize(); ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(t.sparse, c); it; ++it)
          push(static_cast<std::size_t>(it.row()), static_cast<std::size_t>(it.col()), it.value());
      break;
    case Transform::Kind::designed:
      throw InternalError("a designed transform reached the build undesigned");
    case Transform::Kind::random_sparse:
      throw InternalError("a random_sparse transform reached the build unsampled");
  }
}

}  // namespace

Sink sink_of(const ResolvedEnd& post, const std::vector<BuiltEnsemble>& ensembles) {
  Sink s{SinkKind::node, post.index, post.full_size, post.indices, nullptr};
  if (post.kind == Endpoint::Kind::ensemble) s.kind = SinkKind::ensemble;
  if (post.kind == Endpoint::Kind::learning_rule) s.kind = SinkKind::learning_rule;
  if (post.kind == Endpoint::Kind::neurons) {
    s.kind = SinkKind::neurons;
    s.gain = &ensembles[post.index].gain;
  }
  return s;
}

Transform designed_transform(const Connection& conn, const std::string& where, BuiltModel& model) {
  const Transform& t = conn.transform();
  if (t.kind != Transform::Kind::designed) return t;
  DesignedTransform d;
  try {
    d = t.design->design();
  } catch (const Error& e) {
    throw BuildError(where + "transform " + t.describe() + ": " + e.what());
  }
  model.gains.emplace_back(conn.label(), std::move(d.gains));
  return Transform::matrix(std::move(d.matrix));
}

std::vector<std::size_t> iota(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

Eigen::SparseMatrix<double> sparse_transform(const Transform& t, std::size_t mid,
                                             const std::vector<std::size_t>& post_rows,
                                             std::size_t rows) {
  Triplets trip;
  transform_triplets(t, mid, post_rows, iota(mid), nullptr, trip);
  Eigen::SparseMatrix<double> T(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(mid));
  T.setFromTriplets(trip.begin(), trip.end());
  return T;
}

Eigen::SparseMatrix<double> routed_transform(const Transform& t, std::size_t mid, const Sink& sink,
                                             const std::vector<std::size_t>& columns,
                                             std::size_t source_size) {
  Triplets trip;
  transform_triplets(t, mid, sink.rows, columns, sink.gain, trip);
  Eigen::SparseMatrix<double> W(static_cast<Eigen::Index>(sink.size),
                                static_cast<Eigen::Index>(source_size));
  W.setFromTriplets(trip.begin(), trip.end());
  return W;
}

}  // namespace nefsim::frontend::builder
