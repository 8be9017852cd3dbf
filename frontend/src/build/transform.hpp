#pragma once
// A connection's transform as the sparse matrices the build produces: rows scattered into the
// post slice, columns routed to the source entries that feed them, and neuron sinks scaled by
// their gains; a designed transform (LQR gains on a plant) designed first.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "nefsim/core/built_model.hpp"
#include "nefsim/frontend/graph.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend::builder {

/// Where a connection's values go: the sink, its size, the rows its post slice selects, and the
/// gains by which a connection into neurons is scaled (nullptr for any other sink).
struct Sink {
  SinkKind kind;
  std::size_t index, size;
  std::vector<std::size_t> rows;
  const Eigen::VectorXd* gain = nullptr;
};

Sink sink_of(const ResolvedEnd& post, const std::vector<BuiltEnsemble>& ensembles);

/// The connection's transform as a matrix; a designed one is designed here and its gains
/// recorded in the model's gains under the connection's label.
Transform designed_transform(const Connection& conn, const std::string& where, BuiltModel& model);

/// T (post slice x mid) as sparse `rows` x mid, its row r placed at post row post_rows[r].
Eigen::SparseMatrix<double> sparse_transform(const Transform& t, std::size_t mid,
                                             const std::vector<std::size_t>& post_rows,
                                             std::size_t rows);

/// T (post slice x mid) into the sink, its column c fed by source entry columns[c], scaled by
/// the sink's gains: the weights of a connection whose source entries feed the transform.
Eigen::SparseMatrix<double> routed_transform(const Transform& t, std::size_t mid, const Sink& sink,
                                             const std::vector<std::size_t>& columns,
                                             std::size_t source_size);

/// 0, 1, ..., n-1.
std::vector<std::size_t> iota(std::size_t n);

}  // namespace nefsim::frontend::builder
