// Each (post, pre) pair is connected with probability p, drawn column by column (one pre neuron
// at a time) by geometric skips: the gap to the next connected row is floor(ln(1 - u) /
// ln(1 - p)) for u ~ U[0, 1), since P(gap >= k) = (1 - p)^k. So the draw costs one uniform per
// synapse, not per pair, and no N x M matrix exists at any point. The structure and the weights
// have streams of their own, so changing the weight distribution keeps the same synapses.

#include "build/random_sparse.hpp"

#include <cmath>
#include <vector>

#include <Eigen/SparseCore>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/memory.hpp"
#include "nefsim/core/rng.hpp"

namespace nefsim::frontend::builder {

Transform sampled_transform(const Transform& t, const ResolvedEnd& pre, const ResolvedEnd& post,
                            std::uint64_t default_seed, const std::string& where) {
  if (t.kind != Transform::Kind::random_sparse) return t;
  const RandomSparse& r = *t.random;
  const std::size_t rows = post.indices.size(), cols = pre.indices.size();
  // The sparse matrix and the build's triplets and weights after it: ~40 bytes a synapse.
  const double expected = r.p * static_cast<double>(rows) * static_cast<double>(cols);
  require_memory(40.0 * expected, where + "transform random_sparse with about " +
                                      format_number(expected) + " synapses");
  const std::uint64_t seed = r.seed.value_or(default_seed);
  Rng structure(derive_seed(seed, "structure"));
  const bool same = pre.index == post.index && !r.allow_self;
  const double log_q = std::log1p(-r.p);

  std::vector<int> outer(cols + 1, 0), inner;
  inner.reserve(static_cast<std::size_t>(expected + 4 * std::sqrt(expected) + 16));
  for (std::size_t c = 0; c < cols && r.p > 0; ++c) {
    for (std::size_t row = 0;; ++row) {
      if (r.p < 1) {
        const double gap = std::floor(std::log1p(-structure.uniform()) / log_q);
        if (gap >= static_cast<double>(rows - row)) break;
        row += static_cast<std::size_t>(gap);
      } else if (row == rows) {
        break;
      }
      if (same && post.indices[row] == pre.indices[c]) continue;  // no i -> i synapse
      inner.push_back(static_cast<int>(row));
    }
    outer[c + 1] = static_cast<int>(inner.size());
  }

  const auto n = static_cast<std::size_t>(inner.size());
  Eigen::VectorXd w;
  try {
    Rng weights(derive_seed(seed, "weights"));
    w = n ? Eigen::VectorXd(r.weight->sample(n, 1, weights).col(0)) : Eigen::VectorXd();
  } catch (const Error& e) {
    throw BuildError(where + "transform random_sparse weight " + r.weight->describe() +
                     " for its " + std::to_string(n) + " synapses: " + e.what());
  }
  if (!w.allFinite())
    throw BuildError(where + "transform random_sparse weight " + r.weight->describe() +
                     " drew a value that is not finite");
  const Eigen::Map<const Eigen::SparseMatrix<double>> m(
      static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols),
      static_cast<Eigen::Index>(n), outer.data(), inner.data(), w.data());
  return Transform::sparse_matrix(Eigen::SparseMatrix<double>(m));
}

}  // namespace nefsim::frontend::builder
